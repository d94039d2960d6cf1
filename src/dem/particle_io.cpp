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

enum Column { kId, kX, kY, kZ, kR, kMat, kVx, kVy, kVz, kColumns };
const char *column_names[kColumns] = {"id", "x", "y", "z", "r", "mat", "vx", "vy", "vz"};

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

std::string parse_file(const std::string &path, std::int64_t max_count, std::vector<ParticleInit> &out) {
  std::ifstream in(path);
  if (!in)
    return "cannot open particle file '" + path + "': " + std::strerror(errno) + " (-dem_particles_file)";
  std::vector<int> cols;
  std::string line;
  std::int64_t lineno = 0;
  std::unordered_set<std::int64_t> ids;
  while ((max_count < 0 || static_cast<std::int64_t>(out.size()) < max_count) && std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) {
      std::string comment = line.substr(hash + 1);
      std::istringstream cs(comment);
      std::string word;
      if (cs >> word && word == "columns:") {
        cols.clear();
        while (cs >> word) {
          if (word == "radius") word = "r";
          int c = -1;
          for (int k = 0; k < kColumns; ++k)
            if (word == column_names[k]) c = k;
          if (c < 0)
            return path + ":" + std::to_string(lineno) + ": unknown column '" + word +
                   "' (known: id x y z r mat vx vy vz)";
          cols.push_back(c);
        }
        for (int need : {kX, kY, kZ, kR})
          if (std::find(cols.begin(), cols.end(), need) == cols.end())
            return path + ":" + std::to_string(lineno) + ": the columns header lacks '" + column_names[need] +
                   "'";
      }
      line.resize(hash);
    }
    std::vector<double> vals;
    const char *s = line.c_str();
    char *end = nullptr;
    while (true) {
      while (*s == ' ' || *s == '\t' || *s == '\r' || *s == ',') ++s;
      if (!*s) break;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (end == s || errno == ERANGE || !std::isfinite(v))
        return path + ":" + std::to_string(lineno) + ": '" + std::string(s).substr(0, 20) +
               "' is not a number";
      vals.push_back(v);
      s = end;
    }
    if (vals.empty()) continue;
    const std::vector<int> use = cols.empty() ? default_columns(vals.size()) : cols;
    if (use.empty() || use.size() != vals.size())
      return path + ":" + std::to_string(lineno) + ": " + std::to_string(vals.size()) +
             " numbers, expected " +
             (cols.empty() ? std::string("4 (x y z r), 5 (x y z r mat) or 8 (id x y z r vx vy vz)")
                           : std::to_string(cols.size()) + " as in the columns header");
    ParticleInit p;
    p.gid = static_cast<std::int64_t>(out.size()) + 1;
    for (std::size_t k = 0; k < use.size(); ++k) {
      const double v = vals[k];
      switch (use[k]) {
        case kId:
          if (v != std::floor(v) || v < 0 || v > 9e15)
            return path + ":" + std::to_string(lineno) + ": id " + std::to_string(v) +
                   " is not a non-negative integer";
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
        case kMat:
          if (v != std::floor(v) || v < 0)
            return path + ":" + std::to_string(lineno) + ": material " + std::to_string(v) +
                   " is not a non-negative integer";
          p.mat = static_cast<int>(v);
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
      }
    }
    if (!(p.r > 0))
      return path + ":" + std::to_string(lineno) + ": radius " + std::to_string(p.r) + " must be positive";
    if (!ids.insert(p.gid).second)
      return path + ":" + std::to_string(lineno) + ": particle id " + std::to_string(p.gid) +
             " appears twice";
    out.push_back(p);
  }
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
