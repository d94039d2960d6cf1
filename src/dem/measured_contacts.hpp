// The contacts of the current state with their geometry, as the measurements need them (fabric,
// Love-Weber stress, the force network): pure data, each contact on exactly one rank.
//
// State: the positions after the last step (ghosts refreshed), the normal force kn*overlap at
// those positions and the tangential force of the last step's history, as DemSystem::contacts()
// reports them.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

// A particle-particle contact; A is the lower id, d = xb - xa.
struct PairContact {
  std::int64_t id_a = 0, id_b = 0;
  Vec3 xa, xb;  // centres, m
  double ra = 0, rb = 0;
  double fn = 0;  // normal force magnitude, N (compressive)
  Vec3 ft;        // tangential force on B, N

  Vec3 branch() const { return xb - xa; }
  Vec3 normal() const { return (1.0 / norm(xb - xa)) * (xb - xa); }  // unit, A to B
  Vec3 force_on_b() const { return fn * normal() + ft; }
  // The middle of the overlap on the line of centres, ra - dn/2 from A (as the contact law).
  Vec3 point() const {
    const double dist = norm(xb - xa);
    const double dn = ra + rb - dist;
    return xa + ((ra - 0.5 * dn) / dist) * (xb - xa);
  }
};

// A particle against something that is not a particle (a wall, a rigid body's face, an interface
// facet): the force acts at `point`.
struct BoundaryContact {
  std::int64_t id = 0;  // the particle
  Vec3 centre;          // particle centre, m
  Vec3 point;           // contact point, m
  Vec3 force;           // on the particle, N
  int wall = -1;        // the face (DemSystem::walls()) it touches; -1: an interface facet
};

struct ContactSet {
  std::vector<PairContact> pairs;         // the pairs whose A this rank owns
  std::vector<BoundaryContact> boundary;  // the contacts of this rank's owned particles
};

// Collective (it may refresh the ghosts): this rank's share of the contacts.
ContactSet measured_contacts(DemSystem &dem);

}  // namespace fedem
