#include "app/summary.hpp"

#include <petscsys.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

#include "fedem_version.hpp"
#include "mpi/error.hpp"

namespace fedem {

std::size_t peak_rss_bytes() {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

std::size_t current_rss_bytes() {
  long pages = 0, resident = 0;
  FILE *fp = std::fopen("/proc/self/statm", "r");
  if (fp) {
    if (std::fscanf(fp, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(fp);
  }
  return static_cast<std::size_t>(resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

RunSummary::RunSummary(MPI_Comm comm, std::string out_dir) : comm_(comm), dir_(std::move(out_dir)) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  start_ = MPI_Wtime();
}

void RunSummary::phase(const std::string &name, double seconds, bool engine) {
  double mx = seconds;
  MPI_Allreduce(&seconds, &mx, 1, MPI_DOUBLE, MPI_MAX, comm_);
  (engine ? engine_ : phases_).set(name, mx);
}

void RunSummary::set_memory(std::size_t tracked_local, std::size_t rss_growth, std::int64_t particles) {
  const double grown = static_cast<double>(rss_growth);
  double local[3] = {static_cast<double>(tracked_local), grown, static_cast<double>(peak_rss_bytes())}, g[3];
  MPI_Allreduce(local, g, 3, MPI_DOUBLE, MPI_SUM, comm_);
  const double n = particles > 0 ? static_cast<double>(particles) : 1.0;
  fields_.set("memory_tracked_bytes_per_particle", g[0] / n);
  fields_.set("memory_resident_growth_bytes_per_particle", g[1] / n);
  fields_.set("memory_peak_rss_bytes_total", g[2]);
}

void RunSummary::write() {
  char *all = nullptr;
  FEDEM_PETSC(PetscOptionsGetAll(nullptr, &all));
  const std::string options = all ? all : "";
  FEDEM_PETSC(PetscFree(all));
  phase("total", MPI_Wtime() - start_);
  if (rank_ != 0) return;
  JsonObject root;
  root.set("fedem_version", kVersion);
  root.set("ranks", size_);
  root.set("options", options);
  root.set("wall_seconds", phases_);
  root.set("stepping_split_seconds", engine_);
  root.set("results", fields_);
  write_file_atomic(dir_ + "/summary.json", root.str() + "\n");
}

}  // namespace fedem
