#include "dem/particle_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "mpi/error.hpp"

namespace fedem {

namespace {

// What a column holds. kIgnored: a LAMMPS dump column fedem does not use (forces, masses, ...).
enum Column { kId, kX, kY, kZ, kR, kDiameter, kMat, kType, kVx, kVy, kVz, kWx, kWy, kWz, kIgnored };

// The names of a "# columns:" header (fedem's own files).
int header_column(const std::string &word) {
  static const std::pair<const char *, Column> names[] = {
      {"id", kId}, {"x", kX},   {"y", kY},   {"z", kZ},   {"r", kR},   {"radius", kR}, {"mat", kMat},
      {"vx", kVx}, {"vy", kVy}, {"vz", kVz}, {"wx", kWx}, {"wy", kWy}, {"wz", kWz}};
  for (const auto &[name, c] : names)
    if (word == name) return c;
  return -1;
}
constexpr const char *kHeaderNames = "id x y z r mat vx vy vz wx wy wz";

// The names of an "ITEM: ATOMS" line of a LAMMPS or LIGGGHTS `dump custom` file: unwrapped
// coordinates read as positions; any other name is ignored; scaled coordinates are refused.
int dump_column(const std::string &word) {
  static const std::pair<const char *, Column> names[] = {
      {"id", kId},     {"type", kType}, {"x", kX},   {"y", kY},       {"z", kZ},
      {"xu", kX},      {"yu", kY},      {"zu", kZ},  {"radius", kR},  {"diameter", kDiameter},
      {"vx", kVx},     {"vy", kVy},     {"vz", kVz}, {"omegax", kWx}, {"omegay", kWy},
      {"omegaz", kWz}, {"wx", kWx},     {"wy", kWy}, {"wz", kWz}};
  for (const auto &[name, c] : names)
    if (word == name) return c;
  if (word == "xs" || word == "ys" || word == "zs" || word == "xsu" || word == "ysu" || word == "zsu")
    return -1;
  return kIgnored;
}

std::vector<int> default_columns(std::size_t n) {
  switch (n) {
    case 4:
      return {kX, kY, kZ, kR};
    case 5:
      return {kX, kY, kZ, kR, kMat};
    case 8:
      return {kId, kX, kY, kZ, kR, kVx, kVy, kVz};
    default:
      return {};
  }
}

bool has(const std::vector<int> &cols, int c) {
  return std::find(cols.begin(), cols.end(), c) != cols.end();
}

// The numbers of `line` (blank, tab, CR or comma separated); "" or the problem.
std::string parse_numbers(const std::string &line, std::vector<double> &vals) {
  vals.clear();
  const char *s = line.c_str();
  char *end = nullptr;
  while (true) {
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == ',') ++s;
    if (!*s) return "";
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || errno == ERANGE || !std::isfinite(v))
      return "'" + std::string(s).substr(0, 20) + "' is not a number";
    vals.push_back(v);
    s = end;
  }
}

// One particle from the values of a row under `cols`; "" or the problem. `p.gid` holds the
// default id on entry.
std::string particle_from(const std::vector<double> &vals, const std::vector<int> &cols, ParticleInit &p) {
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const double v = vals[k];
    switch (cols[k]) {
      case kId:
        if (v != std::floor(v) || v < 0 || v > 9e15)
          return "id " + std::to_string(v) + " is not a non-negative integer";
        p.gid = static_cast<std::int64_t>(v);
        break;
      case kX:
        p.x.x = v;
        break;
      case kY:
        p.x.y = v;
        break;
      case kZ:
        p.x.z = v;
        break;
      case kR:
        p.r = v;
        break;
      case kDiameter:
        p.r = 0.5 * v;
        break;
      case kMat:
        if (v != std::floor(v) || v < 0 || v > 1e6)
          return "material " + std::to_string(v) + " is not a non-negative integer";
        p.mat = static_cast<int>(v);
        break;
      case kType:  // LAMMPS atom types count from 1: type t is material t - 1
        if (v != std::floor(v) || v < 1 || v > 1e6)
          return "atom type " + std::to_string(v) + " is not a positive integer";
        p.mat = static_cast<int>(v) - 1;
        break;
      case kVx:
        p.v.x = v;
        break;
      case kVy:
        p.v.y = v;
        break;
      case kVz:
        p.v.z = v;
        break;
      case kWx:
        p.w.x = v;
        break;
      case kWy:
        p.w.y = v;
        break;
      case kWz:
        p.w.z = v;
        break;
      default:
        break;
    }
  }
  if (!(p.r > 0)) return "radius " + std::to_string(p.r) + " must be positive";
  return "";
}

// fedem's plain text: one particle per line, '#' comments, an optional "# columns:" header.
std::string parse_plain(std::istream &in, const std::string &path, std::int64_t max_count,
                        std::vector<ParticleInit> &out) {
  std::vector<int> cols;
  std::vector<double> vals;
  std::string line;
  std::int64_t lineno = 0;
  std::unordered_set<std::int64_t> ids;
  auto at = [&](const std::string &what) { return path + ":" + std::to_string(lineno) + ": " + what; };
  while ((max_count < 0 || static_cast<std::int64_t>(out.size()) < max_count) && std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) {
      std::istringstream cs(line.substr(hash + 1));
      std::string word;
      if (cs >> word && word == "columns:") {
        cols.clear();
        while (cs >> word) {
          const int c = header_column(word);
          if (c < 0) return at("unknown column '" + word + "' (known: " + kHeaderNames + ")");
          cols.push_back(c);
        }
        for (const char *need : {"x", "y", "z", "r"})
          if (!has(cols, header_column(need)))
            return at("the columns header lacks '" + std::string(need) + "'");
      }
      line.resize(hash);
    }
    const std::string bad = parse_numbers(line, vals);
    if (!bad.empty()) return at(bad);
    if (vals.empty()) continue;
    const std::vector<int> use = cols.empty() ? default_columns(vals.size()) : cols;
    if (use.empty() || use.size() != vals.size())
      return at(std::to_string(vals.size()) + " numbers, expected " +
                (cols.empty() ? std::string("4 (x y z r), 5 (x y z r mat) or 8 (id x y z r vx vy vz)")
                              : std::to_string(cols.size()) + " as in the columns header"));
    ParticleInit p;
    p.gid = static_cast<std::int64_t>(out.size()) + 1;
    const std::string wrong = particle_from(vals, use, p);
    if (!wrong.empty()) return at(wrong);
    if (!ids.insert(p.gid).second) return at("particle id " + std::to_string(p.gid) + " appears twice");
    out.push_back(p);
  }
  return "";
}

// A LAMMPS or LIGGGHTS `dump custom` text file, as they write it: frames of
//   ITEM: TIMESTEP / step / ITEM: NUMBER OF ATOMS / n / ITEM: BOX BOUNDS ... / 3 lines /
//   ITEM: ATOMS id type x y z radius ... / n rows
// The last frame is read (the others are checked as they pass); columns by their names.
std::string parse_dump(std::istream &in, const std::string &path, std::vector<ParticleInit> &out) {
  std::vector<int> cols;
  std::vector<double> vals;
  std::string line, item;
  std::int64_t lineno = 0, declared = -1, step = -1, rows_left = 0;
  std::unordered_set<std::int64_t> ids;
  auto at = [&](const std::string &what) { return path + ":" + std::to_string(lineno) + ": " + what; };
  auto frame_complete = [&]() -> std::string {
    if (rows_left > 0)
      return "the frame of timestep " + std::to_string(step) + " holds " +
             std::to_string(declared - rows_left) + " of its " + std::to_string(declared) +
             " atoms (a truncated dump?)";
    return "";
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("ITEM:", 0) == 0) {
      if (rows_left > 0) return at(frame_complete());
      item = line.substr(5);
      item.erase(0, item.find_first_not_of(' '));
      if (item == "TIMESTEP") {
        out.clear();
        ids.clear();
        cols.clear();
        declared = -1;
      } else if (item.rfind("ATOMS", 0) == 0) {
        std::istringstream cs(item.substr(5));
        std::string word;
        while (cs >> word) {
          const int c = dump_column(word);
          if (c < 0)
            return at("scaled coordinates ('" + word + "') are not read: dump x y z (or xu yu zu) instead");
          cols.push_back(c);
        }
        if (!has(cols, kX) || !has(cols, kY) || !has(cols, kZ) || !(has(cols, kR) || has(cols, kDiameter)))
          return at("the ATOMS line lacks x y z and radius (or diameter)");
        if (declared < 0) return at("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
        rows_left = declared;
      }
      continue;
    }
    const std::string bad = parse_numbers(line, vals);
    if (!bad.empty()) return at(bad);
    if (vals.empty()) continue;
    if (item == "TIMESTEP") {
      step = static_cast<std::int64_t>(vals[0]);
    } else if (item == "NUMBER OF ATOMS") {
      if (vals[0] < 0 || vals[0] != std::floor(vals[0])) return at("the number of atoms is not a count");
      declared = static_cast<std::int64_t>(vals[0]);
    } else if (item.rfind("ATOMS", 0) == 0) {
      if (rows_left == 0)
        return at("more atoms than the frame's NUMBER OF ATOMS (" + std::to_string(declared) + ")");
      if (vals.size() != cols.size())
        return at(std::to_string(vals.size()) + " numbers, expected " + std::to_string(cols.size()) +
                  " as in the ITEM: ATOMS line");
      ParticleInit p;
      p.gid = static_cast<std::int64_t>(out.size()) + 1;
      const std::string wrong = particle_from(vals, cols, p);
      if (!wrong.empty()) return at(wrong);
      if (!ids.insert(p.gid).second) return at("particle id " + std::to_string(p.gid) + " appears twice");
      out.push_back(p);
      --rows_left;
    }
  }
  if (rows_left > 0) return path + ": " + frame_complete();
  if (step >= 0 && declared < 0)
    return path + ": the last frame (timestep " + std::to_string(step) + ") has no atoms";
  // A dump lists atoms in no particular order: sort by id so that the result does not depend on it.
  std::sort(out.begin(), out.end(),
            [](const ParticleInit &a, const ParticleInit &b) { return a.gid < b.gid; });
  return "";
}

std::string parse_file(const std::string &path, std::int64_t max_count, std::vector<ParticleInit> &out) {
  std::ifstream in(path);
  if (!in)
    return "cannot open particle file '" + path + "': " + std::strerror(errno) + " (-dem_particles_file)";
  // A dump starts with "ITEM:" (after blank lines, if any).
  std::string first;
  while (in.peek() == '\n' || in.peek() == '\r' || in.peek() == ' ') in.get();
  const bool dump = in.peek() == 'I' && std::getline(in, first) && first.rfind("ITEM:", 0) == 0;
  in.clear();
  in.seekg(0);
  std::string err = dump ? parse_dump(in, path, out) : parse_plain(in, path, max_count, out);
  if (!err.empty()) return err;
  if (dump && max_count >= 0 && static_cast<std::int64_t>(out.size()) > max_count)
    out.resize(static_cast<std::size_t>(max_count));  // the first N ids of the last frame
  if (max_count > 0 && static_cast<std::int64_t>(out.size()) < max_count)
    return "particle file '" + path + "' has only " + std::to_string(out.size()) + " particles, " +
           std::to_string(max_count) + " requested (-dem_particles_max)";
  if (out.empty()) return "particle file '" + path + "' holds no particles";
  return "";
}

}  // namespace

std::vector<ParticleInit> read_particles_text(MPI_Comm comm, const std::string &path,
                                              std::int64_t max_count) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<ParticleInit> out;
  std::string err;
  if (rank == 0) err = parse_file(path, max_count, out);
  check_collective(comm, err);
  return out;
}

std::vector<ParticleRow> gather_particles(const DemSystem &dem) {
  const ParticleStore &ps = dem.particles();
  MPI_Comm comm = dem.comm();
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  static_assert(sizeof(ParticleRow) == 8 * sizeof(double), "ParticleRow is 8 words");
  std::vector<ParticleRow> mine(ps.n_owned);
  for (std::size_t i = 0; i < ps.n_owned; ++i)
    mine[i] = {ps.gid[i], ps.x[i].x, ps.x[i].y, ps.x[i].z, ps.r[i], ps.v[i].x, ps.v[i].y, ps.v[i].z};
  int n = static_cast<int>(mine.size()) * 8;
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  int total = 0;
  for (int k = 0; k < size; ++k) {
    displs[k] = total;
    total += counts[k];
  }
  std::vector<ParticleRow> all(rank == 0 ? total / 8 : 0);
  // Rows are sent as raw 8-byte words (the id's bits travel unchanged).
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm);
  std::sort(all.begin(), all.end(), [](const ParticleRow &a, const ParticleRow &b) { return a.id < b.id; });
  return all;
}

void export_particles_text(const DemSystem &dem, const std::string &path) {
  const auto rows = gather_particles(dem);
  int rank = 0;
  MPI_Comm_rank(dem.comm(), &rank);
  std::string err;
  if (rank == 0) {
    const std::string tmp = path + ".tmp";
    FILE *fp = std::fopen(tmp.c_str(), "w");
    if (!fp) {
      err = "cannot write '" + tmp + "': " + std::strerror(errno) + " (-dem_export_file)";
    } else {
      std::fprintf(fp, "# fedem particles at step %lld, t = %.17g s\n# columns: id x y z r vx vy vz\n",
                   static_cast<long long>(dem.step_count()), dem.time());
      for (const auto &p : rows)
        std::fprintf(fp, "%lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id),
                     p.x, p.y, p.z, p.r, p.vx, p.vy, p.vz);
      const bool ok = std::fflush(fp) == 0 && !std::ferror(fp);
      if (std::fclose(fp) != 0 || !ok)
        err = "writing '" + tmp + "' failed (disk full?)";
      else if (std::rename(tmp.c_str(), path.c_str()) != 0)
        err = "cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno);
    }
  }
  check_collective(dem.comm(), err);
}

}  // namespace fedem
