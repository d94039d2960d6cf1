// The DEM section of a checkpoint file (app/checkpointing.hpp writes the file, each module its
// own section).
#pragma once
#include <string>

#include "dem/dem_system.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

// The DEM section, group "dem" (collective):
//   attributes step, time, dt, skin, max_radius, rebuilds, last_rebuild_step, need_rebuild,
//              max_imbalance, ranks, particles (N), records (M)
//   slab_bounds (ranks + 1)
//   bodies (B x 29): each body's displacement, velocity, displacement at the last rebuild, motion
//              law (kind, velocity, amplitude, frequency, axis, target, area, gain, max step), its
//              start time and displacement, active flag; the faces are the study's
//   id, material, radius (N); x, v, w, x_ref, rot, x_build (N x 3)   sorted by id (rot is
//              optional on reading: zero when absent)
//   record_count (N); record_partner (M), record_history (M x 6: ft, roll)   each particle's
//              records in turn, sorted by partner (contact_records.hpp: ids, walls, external keys)
// so the file does not depend on the rank count.
std::string write_dem_checkpoint(CheckpointWriter &w, const DemSystem &dem);
// Collective: the same section for a state held as data (each rank its share, any split: a
// HeldState's), into group `group` (its parent groups made already).
std::string write_dem_state(CheckpointWriter &w, DemState s, const std::string &group);
// Collective: each rank reads an even share of the particles and restore_state() sends them to
// their owners. `dem` is constructed with the run's options and has no particles yet.
void read_dem_checkpoint(const CheckpointReader &r, DemSystem &dem);
// Collective: this rank's even share of the state in group `group` of the file (what
// read_dem_checkpoint restores from "dem").
DemState read_dem_state(const CheckpointReader &r, const std::string &group = "dem");

}  // namespace fedem
