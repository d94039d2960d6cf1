// Particle-facet contacts of one rank, serial: candidates from the FacetGrid at a neighbour
// rebuild; every step the touching facets of each particle, the one-contact rule
// (particle_facet.hpp), the interface contact law and the force transfer to the FE nodes (Eq. 12).
//
// Contact history (the tangential spring of Eq. 4b) is kept per (particle id, facet id) pair, both
// global ids, so it survives particle reordering and, later, migration. When a particle slides
// from one facet onto a neighbour (the kept contact moves to a facet sharing a vertex with the old
// one), the new contact inherits the old one's spring, once: a sliding particle keeps its friction
// force across facet edges instead of rebuilding it from zero at every edge.
//
// The candidates are local facet indices: call rebuild() again whenever the InterfaceFacets are
// rebuilt (element deactivation) and, as for the particle Verlet list, before any particle or facet
// node has moved more than half the skin since the last rebuild.
//
// The surface velocity at a contact point is the facets' (InterfaceFacets::velocity_at): zero for
// facets at rest, the last FE velocity while the coupling moves them between FE steps.
#pragma once
#include <cstdint>
#include <vector>

#include "coupling/facet_grid.hpp"
#include "coupling/force_transfer.hpp"
#include "coupling/interface_facets.hpp"
#include "coupling/particle_facet.hpp"

namespace fedem {

// Structure-of-arrays view of the particles; [0, n) are evaluated (the owned ones).
struct ParticleSpan {
  std::size_t n = 0;
  const std::int64_t *id = nullptr;  // global particle ids
  const Vec3 *x = nullptr;           // centres, m
  const Vec3 *v = nullptr;           // velocities, m/s
  const Vec3 *w = nullptr;           // spins, rad/s
  const double *radius = nullptr;    // m
  const int *material = nullptr;     // index into FacetContactParams::material
};

struct FacetContactParams {
  // Pair parameters by particle material: the interface material as given (material.hpp).
  std::vector<PairMaterial> material;
  // Facets sharing a vertex whose normals differ by less than this are one smooth patch (rad).
  double smoothing_angle = 0.5235987755982988;  // 30 deg
};

// A kept contact of the last step.
struct FacetContactRecord {
  std::int64_t particle;      // global particle id
  std::uint32_t index;        // the particle's index in the span of that step
  std::int64_t facet;         // global facet id
  std::uint32_t local_facet;  // index in the InterfaceFacets of that step
  FacetFeature feature;       // where the contact point lies on the facet
  Vec3 point;                 // contact point on the facet, m
  double w[3];                // its barycentric coordinates
  Vec3 force;                 // on the particle, N (the facet gets -force)
  double fn;                  // normal force, N
  Vec3 ft;                    // tangential spring (history), N
  FacetVertexIds vertices;    // of the facet: to hand the spring over to a neighbour
};

class FacetContacts {
 public:
  explicit FacetContacts(FacetContactParams p);

  // At a neighbour rebuild: candidate facets of particles [0, n) from the grid (built with a
  // margin >= largest radius + reach), kept when the particle could touch them before the next
  // rebuild: the centre closer than r + reach to the triangle and not more than `reach` behind its
  // plane. reach (m) bounds how far particle and facet may move towards each other in between
  // (skin/2 each in the coupled cycle); reach = infinity keeps every candidate of the grid.
  void rebuild(const FacetGrid &grid, const InterfaceFacets &facets, const ParticleSpan &particles,
               double reach);

  // One step: adds the facet forces and torques on the particles into force[i], torque[i] (N, N m)
  // and appends the facets' reactions to `nodal` (Eq. 12). Particle i of the span must be the
  // particle i of the last rebuild.
  void compute(const InterfaceFacets &facets, const ParticleSpan &particles, double dt, Vec3 *force,
               Vec3 *torque, std::vector<NodalForce> &nodal);

  // Contact histories carried from elsewhere (a rebuild, a migration, a restart) replace the kept
  // contacts: (particle id, facet id, spring). A facet `facets` does not hold is dropped (its
  // particle cannot touch it). The next compute() continues them.
  struct Carried {
    std::int64_t particle, facet;
    Vec3 ft;
  };
  void set_histories(const InterfaceFacets &facets, const std::vector<Carried> &carried);

  const std::vector<FacetContactRecord> &contacts() const { return kept_; }  // sorted by (particle, facet)
  std::int64_t candidate_pairs() const { return static_cast<std::int64_t>(cand_facet_.size()); }
  std::int64_t touching_pairs() const { return touching_; }

 private:
  FacetContactParams p_;
  double cos_smooth_;
  std::size_t n_particles_ = 0;
  std::vector<std::uint64_t> cand_start_;
  std::vector<std::uint32_t> cand_facet_;
  std::vector<std::uint32_t> cand_particles_;  // the particles with candidates, in index order
  std::vector<FacetContactRecord> kept_, previous_;
  std::int64_t touching_ = 0;
  // Scratch of one particle (the few facets it touches), reused across particles.
  std::vector<FacetTouch> touch_;
  std::vector<FacetVertexIds> ids_;
  std::vector<std::int64_t> gid_;
  std::vector<char> keep_;
  std::vector<int> order_;
  std::vector<char> used_, has_spring_;
};

}  // namespace fedem
