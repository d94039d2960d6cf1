// The FE and coupling sections of a coupled run's checkpoint (issue 5), beside the DEM's.
//
// Group "coupled": attributes fe_steps, steps_in_interval, held, mass_scale, nodes (N), and
// last_interval_force (3); dataset state (N x 22 doubles, ascending node id): node id (raw bits),
// u, v (FE displacement and velocity), the interval's start positions and velocity, the facet
// distribution positions (3 each), and the interval's exact reaction sums (6 int64 words, raw
// bits). Rank 0 writes all rows (the FE mesh is small next to the particles), so the file does not
// depend on the rank count; every rank reads them all and takes its own nodes.
//
// The facet contact springs are not here: they are DEM contact records (dem section). The FE's
// dynamic-relaxation scalars come from its setup, which is repeated identically; with
// -fe_damping adaptive the damping estimate restarts from the setup's (not bitwise).
#pragma once
#include <string>

#include "coupling/coupling.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

// Collective.
std::string write_coupled_checkpoint(CheckpointWriter &w, FeModel &model, Coupling &coupling);
// Collective: restores the FE state and the cycle, then attaches the coupling to the restored DEM
// (call after read_dem_checkpoint, on a Coupling constructed with attach = false).
void read_coupled_checkpoint(const CheckpointReader &r, FeModel &model, Coupling &coupling);

}  // namespace fedem
