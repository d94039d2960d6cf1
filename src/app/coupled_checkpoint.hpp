// The FE and coupling sections of a coupled run's checkpoint, beside the DEM's.
//
// Group "coupled": attributes fe_steps, steps_in_interval, held, mass_scale, nodes (N), the
// dynamic relaxation's dr_steps, dr_damping, dr_last_ratio, dr_have_previous, and
// last_interval_force (3); dataset state (N x 25 doubles, ascending node id): node id (raw bits),
// u, v (FE displacement and velocity), the interval's start positions and velocity, the facet
// distribution positions (3 each), the interval's exact reaction sums (6 int64 words, raw bits),
// and the internal force the next damping update compares with (3). Rank 0 writes all rows (the FE mesh is
// small next to the particles), so the file does not depend on the rank count; every rank reads them all and
// takes its own nodes.
//
// The facet contact springs are not here: they are DEM contact records (dem section). The FE's dt
// and mass scale come from its setup, which is repeated identically (the mass scale is checked);
// the adaptive damping estimate and the check schedule come from the file, so a run with
// -fe_damping adaptive resumes bitwise too.
#pragma once
#include <string>

#include "coupling/coupling.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

// Collective.
std::string write_coupled_checkpoint(CheckpointWriter &w, FeModel &model, const DynamicRelaxation &dr,
                                     Coupling &coupling);
// Collective: restores the FE state and the cycle, then attaches the coupling to the restored DEM
// (call after read_dem_checkpoint, on a Coupling constructed with attach = false).
void read_coupled_checkpoint(const CheckpointReader &r, FeModel &model, DynamicRelaxation &dr,
                             Coupling &coupling);

}  // namespace fedem
