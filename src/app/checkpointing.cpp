#include "app/checkpointing.hpp"

#include <dirent.h>
#include <petscsys.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>

#include "mpi/all_to_all.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "mpi/sort_owners.hpp"

namespace fedem {

// ---- options -------------------------------------------------------------------------------

namespace {

PetscErrorCode read_all(MPI_Comm comm, CheckpointOptions &o, long long &every, long long &keep) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "fedem checkpoint and restart options", "");
  PetscCall(opt_int(PetscOptionsObject, "-checkpoint_every",
                    "DE steps between checkpoints into <out_dir>/checkpoints, the run's last step included "
                    "(0: none)",
                    &every));
  PetscCall(opt_real(PetscOptionsObject, "-checkpoint_minutes",
                     "Wall-clock minutes between checkpoints (0: none)", &o.minutes));
  PetscCall(
      opt_int(PetscOptionsObject, "-checkpoint_keep", "Keep only the newest K checkpoints (0: all)", &keep));
  PetscCall(opt_string(PetscOptionsObject, "-restart",
                       "Resume from this checkpoint file, or from the newest checkpoint in this directory",
                       &o.restart));
  PetscCall(opt_bool(PetscOptionsObject, "-restart_allow_changes",
                     "With -restart: options that change the physics may differ from the checkpoint's "
                     "(listed as warnings)",
                     &o.allow_changes));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

CheckpointOptions read_checkpoint_options(MPI_Comm comm) {
  CheckpointOptions o;
  long long every = o.every, keep = o.keep;
  FEDEM_PETSC_ALL(read_all(comm, o, every, keep));
  OptionErrors e;
  e.require(every >= 0, "-checkpoint_every must be >= 0 (DE steps)");
  e.require(o.minutes >= 0, "-checkpoint_minutes must be >= 0");
  e.require(keep >= 0, "-checkpoint_keep must be >= 0 (0 keeps all)");
  e.throw_if_any();
  o.every = every;
  o.keep = keep;
  return o;
}

// ---- command line and signals --------------------------------------------------------------

namespace {

std::vector<std::string> &command_line() {
  static std::vector<std::string> args;
  return args;
}

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int s) {
  if (g_signal != 0) {  // a second signal: stop now
    std::signal(s, SIG_DFL);
    std::raise(s);
    return;
  }
  g_signal = s;
}

struct sigaction g_previous[2];
constexpr int kSignals[2] = {SIGTERM, SIGINT};

std::string shell_quote(const std::string &a) {
  if (!a.empty() &&
      a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=/.,:@%") ==
          std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The command that resumes the run from `checkpoint`: the same command line with -restart set.
std::string resume_command(int ranks, const std::string &checkpoint) {
  std::string cmd = "mpirun -np " + std::to_string(ranks);
  const auto &args = command_line();
  bool replaced = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    cmd += " " + shell_quote(args[k]);
    if (args[k] == "-restart" && k + 1 < args.size()) {
      cmd += " " + shell_quote(checkpoint);
      ++k;
      replaced = true;
    }
  }
  if (!replaced) cmd += " -restart " + shell_quote(checkpoint);
  return cmd;
}

// ---- options in force ----------------------------------------------------------------------

std::string options_text() {
  char *all = nullptr;
  FEDEM_PETSC(PetscOptionsGetAll(nullptr, &all));
  const std::string text = all ? all : "";
  FEDEM_PETSC(PetscFree(all));
  return text;
}

// "-a 1 -b -c x,y" -> {a: "1", b: "", c: "x,y"}. A token is a name if it starts with '-' and is
// not a number (PETSc's own rule), so "-dem_gravity 0,0,-9.81" and "-x -1" parse as meant.
std::map<std::string, std::string> parse_options(const std::string &text) {
  std::map<std::string, std::string> out;
  std::string name;
  std::size_t p = 0;
  while (p < text.size()) {
    while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    const std::size_t q = text.find_first_of(" \t\n", p);
    const std::string tok = text.substr(p, q == std::string::npos ? std::string::npos : q - p);
    p = q == std::string::npos ? text.size() : q;
    if (tok.empty()) continue;
    const bool is_name =
        tok.size() > 1 && tok[0] == '-' && !std::isdigit(static_cast<unsigned char>(tok[1])) && tok[1] != '.';
    if (is_name) {
      name = tok.substr(1);
      out[name];
    } else if (!name.empty()) {
      std::string &v = out[name];
      v += (v.empty() ? "" : " ") + tok;
    }
  }
  return out;
}

// Options that only steer output and the run, not its results: they may change at a restart.
// The slab balancing is among them because results do not depend on the decomposition.
bool run_control_option(const std::string &name) {
  static const char *const exact[] = {"out_dir",
                                      "dem_steps",
                                      "dem_output_every",
                                      "dem_export_file",
                                      "restart",
                                      "restart_allow_changes",
                                      "help",
                                      "dem_balance_every",
                                      "dem_balance_tol",
                                      "fe_output",
                                      "memory_view",
                                      "version"};
  static const char *const prefixes[] = {"checkpoint_", "log",       "info",   "options_",
                                         "malloc",      "progress_", "history"};
  for (const char *e : exact)
    if (name == e) return true;
  for (const char *p : prefixes)
    if (name.compare(0, std::strlen(p), p) == 0) return true;
  return false;
}

// Equal as written, or as lists of numbers ("38e6" and "3.8e7").
bool same_value(const std::string &a, const std::string &b) {
  if (a == b) return true;
  auto numbers = [](const std::string &s, std::vector<double> &v) {
    std::size_t p = 0;
    while (p <= s.size()) {
      const std::size_t q = std::min(s.find(',', p), s.size());
      const std::string item = s.substr(p, q - p);
      char *end = nullptr;
      const double x = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size()) return false;
      v.push_back(x);
      p = q + 1;
    }
    return true;
  };
  std::vector<double> x, y;
  return numbers(a, x) && numbers(b, y) && x == y;
}

// The physics options that differ between the checkpoint's run and this one, one entry each:
// "-dem_friction: 0.5 now, 0.68 in the checkpoint".
std::vector<std::string> option_differences(const std::string &then_text, const std::string &now_text) {
  const auto then = parse_options(then_text), now = parse_options(now_text);
  std::vector<std::string> diffs;
  auto shown = [](const std::map<std::string, std::string> &m, const std::string &name) {
    const auto it = m.find(name);
    return it == m.end() ? std::string("not set") : it->second.empty() ? std::string("set") : it->second;
  };
  auto add = [&](const std::string &name) {
    diffs.push_back("-" + name + ": " + shown(now, name) + " now, " + shown(then, name) +
                    " in the checkpoint");
  };
  for (const auto &[name, value] : now) {
    if (run_control_option(name)) continue;
    const auto it = then.find(name);
    if (it == then.end() || !same_value(it->second, value)) add(name);
  }
  for (const auto &[name, value] : then)
    if (!run_control_option(name) && now.find(name) == now.end()) add(name);
  std::sort(diffs.begin(), diffs.end());
  return diffs;
}

std::string bcast_string(MPI_Comm comm, std::string s) {
  int n = static_cast<int>(s.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), n, MPI_CHAR, 0, comm);
  return s;
}

}  // namespace

void set_command_line(int argc, char **argv) {
  command_line().assign(argv, argv + argc);
}

// ---- the checkpoint schedule ---------------------------------------------------------------

Checkpointing::Checkpointing(MPI_Comm comm, CheckpointOptions options, std::string out_dir,
                             std::int64_t last_step)
    : comm_(comm), o_(std::move(options)), dir_(out_dir + "/checkpoints"), last_step_(last_step) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  g_signal = 0;
  for (int k = 0; k < 2; ++k) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(kSignals[k], &sa, &g_previous[k]);
  }
  if (!o_.restart.empty()) open_restart();
  last_write_time_ = MPI_Wtime();
}

Checkpointing::~Checkpointing() {
  for (int k = 0; k < 2; ++k) sigaction(kSignals[k], &g_previous[k], nullptr);
}

void Checkpointing::open_restart() {
  // A directory stands for its newest checkpoint (by step: the name, not the file time).
  std::string path = o_.restart, err;
  if (rank_ == 0) {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      const auto found = list_checkpoints(path);
      if (found.empty())
        err = "no checkpoint (ckpt_<step>.h5) in directory '" + path + "' (-restart)";
      else
        path = found.back().second;
    }
  }
  check_collective(comm_, err);
  restart_path_ = bcast_string(comm_, path);
  restart_ = std::make_unique<CheckpointReader>(comm_, restart_path_);
  const CheckpointReader &r = *restart_;
  restart_step_ = r.step();
  if (restart_step_ > last_step_)
    throw Error("checkpoint '" + restart_path_ + "' is at step " + std::to_string(restart_step_) +
                    ", beyond the run's last step " + std::to_string(last_step_) + " (-dem_steps)",
                true);
  // Options: the physics must be the checkpoint's unless the user says otherwise.
  const auto diffs = option_differences(r.read_text("options"), options_text());
  if (!diffs.empty() && !o_.allow_changes) {
    std::string list;
    for (const auto &d : diffs) list += (list.empty() ? "" : "; ") + d;
    throw Error("options differ from checkpoint '" + restart_path_ + "': " + list +
                    " (give -restart_allow_changes to run with them)",
                true);
  }
  if (rank_ == 0) {
    for (const auto &d : diffs)
      std::printf("[checkpoint] warning: option %s '%s' (-restart_allow_changes)\n", d.c_str(),
                  restart_path_.c_str());
    // Checkpoints beyond the restart step come from a run that went further: a later -restart of
    // the directory would pick them rather than this run's.
    int ahead = 0;
    for (const auto &c : list_checkpoints(dir_)) ahead += c.first > restart_step_;
    if (ahead > 0)
      std::printf("[checkpoint] warning: %s holds %d checkpoint(s) beyond step %lld from an earlier run\n",
                  dir_.c_str(), ahead, static_cast<long long>(restart_step_));
    std::fflush(stdout);
  }
}

void Checkpointing::after_step(std::int64_t step, double time, const CheckpointSections &sections) {
  if (o_.every > 0 && (step % o_.every == 0 || step == last_step_)) write(step, time, sections);
  if (step % kPollSteps != 0) return;
  // One reduction: [a signal arrived on some rank, rank 0's clock says a checkpoint is due].
  int local[2] = {static_cast<int>(g_signal),
                  rank_ == 0 && o_.minutes > 0 && MPI_Wtime() - last_write_time_ >= 60.0 * o_.minutes};
  int any[2] = {0, 0};
  MPI_Allreduce(local, any, 2, MPI_INT, MPI_MAX, comm_);
  if ((any[0] != 0 || any[1] != 0) && last_written_step_ != step) write(step, time, sections);
  if (any[0] == 0) return;
  const char *name = any[0] == SIGINT ? "SIGINT" : "SIGTERM";
  const std::string file = dir_ + "/" + checkpoint_file_name(step);
  if (rank_ == 0) {
    std::printf("[checkpoint] %s: stopped after step %lld of %lld (t = %.6e s); checkpoint %s\n", name,
                static_cast<long long>(step), static_cast<long long>(last_step_), time, file.c_str());
    std::printf("[checkpoint] resume with: %s\n", resume_command(size_, file).c_str());
    std::fflush(stdout);
  }
  throw Error(
      std::string("stopped by ") + name + " after step " + std::to_string(step) + "; resume from " + file,
      true);
}

void Checkpointing::write(std::int64_t step, double time, const CheckpointSections &sections) {
  const double t0 = MPI_Wtime();
  std::string err;
  if (rank_ == 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_))
      err = "cannot create checkpoint directory '" + dir_ + "': " + (ec ? ec.message() : "not a directory");
  }
  check_collective(comm_, err);
  const std::string path = dir_ + "/" + checkpoint_file_name(step);
  std::uint64_t bytes = 0;
  std::string note;
  {
    CheckpointWriter w(comm_, path, step, time);
    w.write_text("options", options_text());
    note = sections(w);
    bytes = w.commit();
  }
  prune(step);
  const double dt = MPI_Wtime() - t0;
  ++count_;
  bytes_ += bytes;
  seconds_ += dt;
  last_written_step_ = step;
  last_write_time_ = MPI_Wtime();
  if (rank_ == 0) {
    std::printf("[checkpoint] step %lld: %s, %.2f MB in %.3f s; %s\n", static_cast<long long>(step),
                path.c_str(), bytes / 1e6, dt, note.c_str());
    std::fflush(stdout);
  }
}

void Checkpointing::prune(std::int64_t step) const {
  if (rank_ != 0) return;
  // Left-overs of a checkpoint killed while it was written: never complete, never read.
  if (DIR *d = ::opendir(dir_.c_str())) {
    std::vector<std::string> stale;
    while (const dirent *e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.compare(0, 5, "ckpt_") == 0 && n.size() > 7 && n.compare(n.size() - 7, 7, ".h5.tmp") == 0)
        stale.push_back(dir_ + "/" + n);
    }
    ::closedir(d);
    for (const auto &s : stale) std::remove(s.c_str());
  }
  if (o_.keep <= 0) return;
  // The newest K up to this step stay; checkpoints beyond it (an earlier, longer run) are not ours.
  std::vector<std::pair<std::int64_t, std::string>> ours;
  for (auto &c : list_checkpoints(dir_))
    if (c.first <= step) ours.push_back(std::move(c));
  for (std::size_t k = 0; k + static_cast<std::size_t>(o_.keep) < ours.size(); ++k)
    std::remove(ours[k].second.c_str());
}

void Checkpointing::summarize(RunSummary &summary) const {
  summary.phase("checkpoint", seconds_);
  summary.set("checkpoints", static_cast<std::int64_t>(count_));
  summary.set("checkpoint_bytes", static_cast<std::int64_t>(bytes_));
  summary.set("checkpoint_seconds", seconds_);
  if (!restart_path_.empty()) {
    summary.set("restarted_from", restart_path_);
    summary.set("restart_step", restart_step_);
  }
}

// ---- the DEM section -----------------------------------------------------------------------

std::string write_dem_checkpoint(CheckpointWriter &w, const DemSystem &dem) {
  MPI_Comm comm = w.comm();
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  DemState s;
  dem.export_state(s);
  std::int64_t local[2] = {static_cast<std::int64_t>(s.size()),
                           static_cast<std::int64_t>(s.records.partner.size())},
               total[2] = {0, 0};
  MPI_Allreduce(local, total, 2, MPI_INT64_T, MPI_SUM, comm);
  w.group("dem");
  w.attribute("dem", "step", s.step);
  w.attribute("dem", "time", s.time);
  w.attribute("dem", "dt", s.dt);
  w.attribute("dem", "skin", s.skin);
  w.attribute("dem", "max_radius", s.max_radius);
  w.attribute("dem", "rebuilds", s.rebuilds);
  w.attribute("dem", "last_rebuild_step", s.last_rebuild_step);
  w.attribute("dem", "need_rebuild", static_cast<std::int64_t>(s.need_rebuild));
  w.attribute("dem", "max_imbalance", s.max_imbalance);
  w.attribute("dem", "ranks", static_cast<std::int64_t>(size));
  w.attribute("dem", "particles", total[0]);
  w.attribute("dem", "records", total[1]);
  w.write("dem/slab_bounds", rank == 0 ? s.slab_bounds : std::vector<double>());
  const std::string note = "dem: " + std::to_string(total[0]) + " particles, " + std::to_string(total[1]) +
                           " contact records, lists of step " + std::to_string(s.last_rebuild_step) +
                           ", rebuild pending: " + (s.need_rebuild ? "yes" : "no");

  // Rows in id order whatever the rank count: every particle goes to the rank that holds its id
  // in a sort by id, then each rank writes its run in order.
  if (size > 1) {
    const std::vector<int> dest = key_owners(comm, s.id);
    std::vector<int> counts(size, 0), at(size, 0);
    for (std::size_t k = 0; k < s.size(); ++k) counts[dest[k]] += static_cast<int>(s.packed_size(k));
    for (int r = 1; r < size; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<double> send(static_cast<std::size_t>(at[size - 1] + counts[size - 1]));
    for (std::size_t k = 0; k < s.size(); ++k) {
      s.pack(k, &send[at[dest[k]]]);
      at[dest[k]] += static_cast<int>(s.packed_size(k));
    }
    s = DemState{};  // its memory back before the receive buffer takes as much
    const std::vector<double> in = exchange_all(comm, send, counts);
    send = std::vector<double>();
    for (const double *p = in.data(), *end = p + in.size(); p < end;) p = s.unpack(p);
  }
  const std::size_t n = s.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });

  // Column by column through the order, in one reused buffer of doubles.
  std::vector<double> col;
  auto scalars = [&](const std::vector<double> &from) -> const std::vector<double> & {
    col.resize(n);
    for (std::size_t k = 0; k < n; ++k) col[k] = from[order[k]];
    return col;
  };
  auto vectors = [&](const std::vector<Vec3> &from) -> const std::vector<double> & {
    col.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 &a = from[order[k]];
      col[3 * k] = a.x, col[3 * k + 1] = a.y, col[3 * k + 2] = a.z;
    }
    return col;
  };
  std::vector<std::int64_t> ids(n), partner;
  std::vector<int> mat(n), nrec(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = s.id[order[k]];
    mat[k] = s.mat[order[k]];
  }
  w.write("dem/id", ids);
  w.write("dem/material", mat);
  w.write("dem/radius", scalars(s.r));
  w.write("dem/x", vectors(s.x), 3);
  w.write("dem/v", vectors(s.v), 3);
  w.write("dem/w", vectors(s.w), 3);
  w.write("dem/x_ref", vectors(s.x_ref), 3);
  w.write("dem/x_build", vectors(s.x_build), 3);
  // Each particle's records by partner: their order in memory follows the rank's list.
  partner.reserve(s.records.partner.size());
  col.clear();
  col.reserve(6 * s.records.partner.size());
  std::vector<std::size_t> rec;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    rec.clear();
    for (std::size_t q = s.records.offset[i]; q < s.records.offset[i + 1]; ++q) rec.push_back(q);
    std::sort(rec.begin(), rec.end(),
              [&](std::size_t a, std::size_t b) { return s.records.partner[a] < s.records.partner[b]; });
    nrec[k] = static_cast<int>(rec.size());
    for (std::size_t q : rec) {
      const ContactHistory &h = s.records.hist[q];
      partner.push_back(s.records.partner[q]);
      col.insert(col.end(), {h.ft.x, h.ft.y, h.ft.z, h.roll.x, h.roll.y, h.roll.z});
    }
  }
  w.write("dem/record_count", nrec);
  w.write("dem/record_partner", partner);
  w.write("dem/record_history", col, 6);
  return note;
}

void read_dem_checkpoint(const CheckpointReader &r, DemSystem &dem) {
  MPI_Comm comm = r.comm();
  DemState s;
  s.step = r.int_attribute("dem", "step");
  s.time = r.real_attribute("dem", "time");
  s.dt = r.real_attribute("dem", "dt");
  s.skin = r.real_attribute("dem", "skin");
  s.max_radius = r.real_attribute("dem", "max_radius");
  s.rebuilds = r.int_attribute("dem", "rebuilds");
  s.last_rebuild_step = r.int_attribute("dem", "last_rebuild_step");
  s.need_rebuild = r.int_attribute("dem", "need_rebuild") != 0;
  s.max_imbalance = r.real_attribute("dem", "max_imbalance");
  const std::int64_t particles = r.int_attribute("dem", "particles");
  const std::int64_t records = r.int_attribute("dem", "records");
  r.read("dem/slab_bounds", 0, r.rows("dem/slab_bounds", 1), 1, s.slab_bounds);
  r.check(r.rows("dem/id", 1) != particles || r.rows("dem/record_partner", 1) != records
              ? "is corrupt: its 'dem' datasets disagree with its particle and record counts"
              : "");

  std::int64_t first = 0, count = 0;
  even_rows(comm, particles, &first, &count);
  // Straight into the state's arrays: a Vec3 is three doubles, a ContactHistory six.
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(ContactHistory) == 6 * sizeof(double),
                "Vec3 and ContactHistory are plain doubles");
  const auto n = static_cast<std::size_t>(count);
  std::vector<int> nrec;
  r.read("dem/id", first, count, 1, s.id);
  r.read("dem/material", first, count, 1, s.mat);
  r.read("dem/radius", first, count, 1, s.r);
  for (auto [name, col] : {std::pair{"dem/x", &s.x},
                           {"dem/v", &s.v},
                           {"dem/w", &s.w},
                           {"dem/x_ref", &s.x_ref},
                           {"dem/x_build", &s.x_build}}) {
    col->resize(n);
    r.read(name, first, count, 3, reinterpret_cast<double *>(col->data()));
  }
  r.read("dem/record_count", first, count, 1, nrec);
  // This rank's records follow those of the particles before its share.
  std::int64_t mine = 0, before = 0, total = 0;
  std::string bad;
  for (int c : nrec) {
    if (c < 0) bad = "is corrupt: a negative record count";
    mine += c;
  }
  MPI_Exscan(&mine, &before, 1, MPI_INT64_T, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) before = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm);
  r.check(!bad.empty() ? bad : (total != records ? "is corrupt: its record counts do not add up" : ""));
  r.read("dem/record_partner", before, mine, 1, s.records.partner);
  s.records.hist.resize(static_cast<std::size_t>(mine));
  r.read("dem/record_history", before, mine, 6, reinterpret_cast<double *>(s.records.hist.data()));
  s.records.offset.assign(1, 0);
  s.records.offset.reserve(n + 1);
  for (int c : nrec) s.records.offset.push_back(s.records.offset.back() + static_cast<std::size_t>(c));
  dem.restore_state(s);
}

}  // namespace fedem
