#include "app/checkpointing.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "mpi/error.hpp"

namespace fedem {

namespace {

std::string bcast_string(MPI_Comm comm, std::string s) {
  int n = static_cast<int>(s.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), n, MPI_CHAR, 0, comm);
  return s;
}

}  // namespace

Checkpointing::Checkpointing(MPI_Comm comm, CheckpointOptions options, std::string out_dir,
                             std::int64_t last_step)
    : comm_(comm), o_(std::move(options)), dir_(out_dir + "/checkpoints"), last_step_(last_step) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (!o_.restart.empty()) open_restart();
  last_write_time_ = MPI_Wtime();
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

void Checkpointing::after_step(std::int64_t step, double time, const CheckpointSections &sections,
                               bool between_stages) {
  const bool scheduled = o_.every > 0 && (step % o_.every == 0 || step == last_step_);
  if (between_stages) {
    deferred_ = deferred_ || scheduled;
    return;
  }
  if (scheduled || deferred_) {
    write(step, time, sections);
    deferred_ = false;
  }
  if (step % kPollSteps != 0) return;
  // One reduction: [a signal arrived on some rank, rank 0's clock says a checkpoint is due].
  int local[2] = {StopSignals::received(),
                  rank_ == 0 && o_.minutes > 0 && MPI_Wtime() - last_write_time_ >= 60.0 * o_.minutes};
  int any[2] = {0, 0};
  MPI_Allreduce(local, any, 2, MPI_INT, MPI_MAX, comm_);
  if ((any[0] != 0 || any[1] != 0) && last_written_step_ != step) write(step, time, sections);
  if (any[0] == 0) return;
  const char *name = StopSignals::name(any[0]);
  const std::string file = dir_ + "/" + checkpoint_file_name(step);
  if (rank_ == 0) {
    // A study that runs until its own criteria stop it has no last step to name.
    const std::string of = last_step_ == std::numeric_limits<std::int64_t>::max()
                               ? std::string()
                               : " of " + std::to_string(last_step_);
    std::printf("[checkpoint] %s: stopped after step %lld%s (t = %.6e s); checkpoint %s\n", name,
                static_cast<long long>(step), of.c_str(), time, file.c_str());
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

}  // namespace fedem
