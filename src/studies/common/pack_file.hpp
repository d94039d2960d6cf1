// A saved packing (the pack study's result; -pack_file): one HDF5 file in the checkpoint format
// (io/checkpoint.hpp: written atomically, checksummed, independent of the rank count) holding
//   /options   the options that made it
//   /dem       the DEM state (app/dem_checkpoint.hpp's section): particles, contact records,
//              bodies
//   /pack      attributes base_z, top_z, porosity, porosity_interior, coordination_number,
//              particles, sheets, seed; datasets sheet_levels (mid-planes of the geogrid sheets,
//              lowest first), fabric (3 x 3, Eq. 13, over the contacts of the interior) and
//              fabric_eigenvalues (3, descending)
// so that several loading runs (at any rank count) start from one packing.
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

class DemSystem;
class Packing;
class RunSummary;
class StudyRun;

// Collective: whether the file exists (rank 0 looks; every rank gets the answer).
bool pack_file_exists(MPI_Comm comm, const std::string &path);

struct PackFileInfo {
  std::int64_t particles = 0;
  double base_z = 0, top_z = 0;
  double porosity = 0;             // of the sample between base_z and top_z (exact sphere volumes)
  double porosity_interior = 0;    // the same one largest diameter away from the walls, base, top
  double coordination_number = 0;  // particle contacts per particle, 2 Nc / Np
  std::vector<double> sheet_levels;
  std::array<double, 9> fabric{};
  std::array<double, 3> fabric_eigenvalues{};
  std::int64_t seed = 0;
};

// Collective, when the packing's last stage has ended: measures the sample (porosity of the box
// between the base and the top, coordination number, fabric tensor), prints it, writes the
// packing file and the results into the summary.
PackFileInfo finish_packing(StudyRun &run, Packing &packing, const std::string &path, RunSummary &summary);

// Collective: the particles of a packing file into `dem` (constructed with the run's options and
// bodies, without particles). The clock starts again at step 0, t = 0.
PackFileInfo read_pack_file(MPI_Comm comm, const std::string &path, DemSystem &dem);

}  // namespace fedem
