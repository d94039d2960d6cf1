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
// -fe_damping_mode adaptive resumes bitwise too.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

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

// The section's content held as data (a HeldState's): the cycle's and the relaxation's scalars,
// and per FE node one row of kCoupledRowWidth doubles: id (raw bits), u, v, the interval's start
// positions and velocity, the facet distribution positions, the reaction sums (6 int64 words, raw
// bits), the relaxation's previous internal force, averaged load and internal force. A capture
// holds this rank's owned nodes, a read all of them; either by ascending node id.
constexpr int kCoupledRowWidth = 31;
struct CoupledState {
  std::int64_t fe_steps = 0, steps_in_interval = 0, nodes = 0;
  bool held = false;
  double mass_scale = 0;
  Vec3 last_interval_force;
  DynamicRelaxation::State dr;
  std::vector<double> rows;
};
// Collective: the run's state now (changes nothing: the run goes on bitwise as if it had not).
CoupledState capture_coupled_state(FeModel &model, const DynamicRelaxation &dr, Coupling &coupling);
// Collective: into group `group` (its parents made already); returns the log note.
std::string write_coupled_state(CheckpointWriter &w, const CoupledState &s, const std::string &group);
// Collective: group `group` of a checkpoint, checked against this run's mesh and mass scale.
CoupledState read_coupled_state(const CheckpointReader &r, const std::string &group, const FeModel &model);
// Collective: the FE state and the cycle back, attached to the DEM as it is (after its
// restore_state(); the coupling detached from it before that, as a restart's is).
void apply_coupled_state(const CoupledState &s, FeModel &model, DynamicRelaxation &dr, Coupling &coupling);

}  // namespace fedem
