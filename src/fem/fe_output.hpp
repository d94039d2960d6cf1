// FE snapshots for ParaView: one HDF5 file per snapshot (mesh, nodal displacement, element Sxx
// and von Mises, ids, groups, active flags, ranks), written collectively, and one temporal XDMF
// file listing them. Nodes are written in PETSc's vertex numbering (each rank's owned nodes in
// turn), so connectivity indexes rows of the file; node_id / cell_id give the mesh ids, which do
// not depend on the number of ranks.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fem/fe_model.hpp"

namespace fedem {

class FeOutput {
 public:
  // Files are <dir>/<name>_<step>.h5 and <dir>/<name>.xdmf.
  FeOutput(std::string dir, std::string name = "fe") : dir_(std::move(dir)), name_(std::move(name)) {}
  // Collective.
  void write(const FeModel &model, double time, std::int64_t step);
  // Collective, for a run resumed at `step` into the same directory: the snapshots the interrupted
  // run wrote up to that step stay in the XDMF series.
  void resume(MPI_Comm comm, std::int64_t step);

 private:
  struct Entry {
    std::string file;
    double time;
    std::int64_t nodes, cells;
  };
  std::string dir_, name_;
  std::vector<Entry> written_;
};

}  // namespace fedem
