// summary.json of a run: options in force, timings per phase (max over ranks), counts, memory.
// Written by rank 0, atomically, at the end of a run.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/json.hpp"

namespace fedem {

class RunSummary {
 public:
  RunSummary(MPI_Comm comm, std::string out_dir);
  int rank() const { return rank_; }
  // Wall seconds of a phase (collective: the maximum over ranks is kept). `engine` phases are the
  // per-event split of the stepping loop.
  void phase(const std::string &name, double seconds, bool engine = false);
  template <class T>
  void set(const std::string &key, const T &v) {
    fields_.set(key, v);
  }
  // Memory per particle (collective): the engine's tracked arrays, `rss_growth` (this rank's
  // resident-set growth from before the particles were read to the end of the stepping loop, so
  // that the program's baseline of libraries and MPI buffers is excluded), and the peak resident
  // set of the whole run.
  void set_memory(std::size_t tracked_bytes_local, std::size_t rss_growth, std::int64_t particles);
  void write();  // collective

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::string dir_;
  double start_;
  JsonObject fields_, phases_, engine_;
};

// Peak and current resident set size of this process, bytes.
std::size_t peak_rss_bytes();
std::size_t current_rss_bytes();

}  // namespace fedem
