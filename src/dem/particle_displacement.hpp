// Displacement and rotation of every particle between two stages: the reference positions x_ref
// (which the particle snapshots report their displacement against, and which travel with the
// particles between ranks and into checkpoints) are set at the end of the first stage
// (DemSystem::reset_reference_positions, which also zeroes the rotations); at the end of a later
// one every particle's displacement is x - x_ref and its rotation rot (ParticleStore).
#pragma once
#include <cstdint>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

// This rank's run of all particles sorted by id (rank r holds a contiguous run after the lower
// ranks' runs), so that a file written in rank order lists them in id order at any np.
struct ParticleRows {
  std::vector<std::int64_t> id;
  std::vector<double> radius;  // m
  std::vector<Vec3> x, x_ref;  // m
  std::vector<Vec3> rot;       // rad
  std::size_t size() const { return id.size(); }
};

// Collective.
ParticleRows particle_rows_by_id(const DemSystem &dem);

}  // namespace fedem
