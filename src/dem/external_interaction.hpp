// Forces on the particles from bodies the DEM does not know (the FE interface facets of the
// coupling module), plugged into DemSystem's step without the DEM depending on them.
//
// DemSystem calls the interaction
//   - at the start of every neighbour rebuild, before migration: save_histories() hands over the
//     contact histories of the owned particles, which then travel with their particles (to a new
//     owner, across a re-sort) exactly like the particle-particle and wall histories;
//   - at the end of every rebuild (particles migrated, re-sorted, ghosts exchanged, lists built):
//     rebuilt() gets the carried histories back, with the particles' new owned indices;
//   - every step, after the pair and wall forces and before the integration: add_forces() adds its
//     forces and torques to the owned particles.
// Histories are keyed by a non-negative 64-bit key of the interaction's choosing (a global facet
// id): one record per (particle, key), 56 bytes like any other contact record.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

class DemSystem;

struct ExternalHistory {
  std::uint32_t particle;  // owned index in DemSystem's storage at the time of the call
  std::int64_t key;        // >= 0
  Vec3 ft;                 // tangential spring, N
};

class ExternalInteraction {
 public:
  virtual ~ExternalInteraction() = default;
  // Not collective. Appends the histories to carry (any order; keys unique per particle).
  virtual void save_histories(std::vector<ExternalHistory> &out) const = 0;
  // Collective (every rank rebuilds together). `carried` is sorted by (particle, key).
  virtual void rebuilt(const DemSystem &dem, const std::vector<ExternalHistory> &carried) = 0;
  // Not collective. f and t are the owned particles' force and torque sums (N, N m).
  virtual void add_forces(const DemSystem &dem, Vec3 *f, Vec3 *t) = 0;
  // Not collective. Appends the normal-force magnitudes of the last step's contacts (N), for the
  // unbalanced-force ratio.
  virtual void normal_forces(std::vector<double> &fn) const = 0;
  // Not collective. Appends the last step's contacts of the owned particles for the measurements
  // (Love-Weber stress, docs/model.md section 4): the particle, the contact point, the force on the
  // particle.
  struct Contact {
    std::int64_t particle;  // global id
    Vec3 point;             // m
    Vec3 force;             // on the particle, N
  };
  virtual void contacts(std::vector<Contact> &out) const {}
};

}  // namespace fedem
