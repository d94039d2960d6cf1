// Particle and contact snapshots: one HDF5 file per snapshot written collectively, plus an XDMF
// side file (a temporal collection of all snapshots so far) that ParaView opens directly.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

class ParticleSnapshots {
 public:
  explicit ParticleSnapshots(std::string out_dir) : dir_(std::move(out_dir)) {}
  // Collective: writes <dir>/particles_<step>.h5 and rewrites <dir>/particles.xdmf.
  void write(DemSystem &dem);
  // Collective, for a run resumed at `step` into the same directory: the snapshots the
  // interrupted run wrote up to that step stay in the XDMF series (later ones are rewritten by
  // the resumed run). Unreadable files are left out.
  void resume(MPI_Comm comm, std::int64_t step);

 private:
  struct Entry {
    std::string file;
    double time;
    long long particles, contacts;
  };
  std::string dir_;
  std::vector<Entry> written_;
};

}  // namespace fedem
