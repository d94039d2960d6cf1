// The DEM module's options (-dem_*), read in one place with their help text and units.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

struct DemOptions {
  DemParams params;
  std::vector<Material> materials{Material{}};  // particle materials, index = "mat" column
  std::vector<Material> wall_materials;
  std::vector<Wall> walls;
  std::string particles_file;
  std::int64_t particles_max = -1;
  std::int64_t steps = 1000;
  std::int64_t output_every = 0;  // DE steps between snapshots; 0 = the final state only
  std::string export_file;
  std::string balance_weight = "count";  // -dem_balance_weight; sets params.balance_by_time
};

// Reads every -dem_ option (printing its help under -help). Range errors are collective.
DemOptions read_dem_options(MPI_Comm comm);

}  // namespace fedem
