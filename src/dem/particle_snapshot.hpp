// Particle and contact snapshots: one HDF5 file per snapshot written collectively, plus an XDMF
// side file (a temporal collection of all snapshots so far) that ParaView opens directly.
#pragma once
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

class ParticleSnapshots {
 public:
  explicit ParticleSnapshots(std::string out_dir) : dir_(std::move(out_dir)) {}
  // Collective: writes <dir>/particles_<step>.h5 and rewrites <dir>/particles.xdmf.
  void write(DemSystem &dem);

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
