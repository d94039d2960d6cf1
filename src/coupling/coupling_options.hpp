// The interface options (-iface_*), read in one place with their help text and units, as the DEM
// and FE modules read theirs: every coupled study reads them here. Range errors are collective
// (every rank reads the same database).
#pragma once
#include <mpi.h>

#include <cstdint>

#include "coupling/coupling.hpp"

namespace fedem {

struct CouplingOptions {
  // Interface material, facet motion and smoothing angle. The DE steps per FE step are an FE
  // option (-fe_interval, FeOptions::substeps): the study sets params.substeps from it.
  CouplingParams params;
  std::int64_t hold_steps = 0;  // DE steps during which the FE bodies are held rigid, then released
};

// Reads every -iface_ option (printing its help under -help).
CouplingOptions read_coupling_options(MPI_Comm comm);

}  // namespace fedem
