// Interface facets (docs/model.md section 3.1, Eq. 11): every exposed quadrilateral face of the FE mesh
// is covered by four triangles around its centre node x_O = (x1 + x2 + x3 + x4)/4. The centre node
// carries no degrees of freedom: it is recomputed from the four corners whenever the corners move.
//
// Layout: quad q has corners corner(q, 0..3) (slots into the node table, counter-clockwise seen
// from outside, as FeModel::surface_faces() gives them); facet f = 4 q + k is the triangle
// (corner k, corner k+1 mod 4, centre of q), so its vertices are ordered counter-clockwise seen
// from outside and cross(b - a, c - a) is the outward normal.
//
// Ids, the same at any rank count so that a facet held by several ranks (ghosted near a slab face,
// in a later step) is one facet everywhere:
//   quad id   = 6 * FE cell id + face (kHexFaceNodes index), facet id = 4 * quad id + k;
//   node id   = FeMesh::node_id (the HexMesh index), the key of every nodal force contribution;
//   vertex id = node id for a corner, -(quad id + 1) for a centre node (negative, so the two kinds
//               never collide); contact selection compares facets' vertices by these ids.
// The node table also keeps PETSc's global vertex number (the root layout a PetscSF reduction to
// the FE owners needs) and the local FE vertex when this rank's FeModel has the node (-1 otherwise).
#pragma once
#include <petscsys.h>

#include <array>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

class FeModel;

struct Triangle {
  Vec3 a, b, c;  // m, counter-clockwise seen from outside
};

struct FacetVertexIds {
  std::int64_t v[3];  // vertex ids of a, b, c (see the header comment)
};

class InterfaceFacets {
 public:
  // Facets of the active surface of this rank's FE cells, at the FE model's current positions.
  // Not collective. Rebuild after FeModel::deactivate_group (the surface changes).
  static InterfaceFacets from_fe_model(const FeModel &model);

  // Facets from plain data (quads given by 4 node slots each): what a facet holder that is not the
  // FE owner builds from received quads.
  InterfaceFacets(std::vector<std::int64_t> quad_ids, std::vector<std::array<std::uint32_t, 4>> corners,
                  std::vector<std::int64_t> node_ids, std::vector<PetscInt> node_petsc_index,
                  std::vector<PetscInt> node_fe_local, std::vector<Vec3> node_positions);
  InterfaceFacets() = default;

  // Copies the current FE positions (X + u) of the nodes this rank's FeModel has and recomputes
  // the centre nodes. Not collective (uses FeModel's local displacement: call it after the FE
  // step, which refreshes it).
  void update_positions(const FeModel &model);
  // Sets node positions (3 per node slot, m) and recomputes the centre nodes.
  void set_node_positions(const std::vector<Vec3> &x);
  // Node velocities per slot (m/s); empty (the default): the surface is at rest.
  void set_node_velocities(const std::vector<Vec3> &v);
  // Velocity of facet f's surface at barycentric point w (the centre node moves with the mean of
  // its corners, Eq. 11).
  Vec3 velocity_at(std::size_t f, const double w[3]) const;
  // Local index of the facet with global id `facet_id`, or -1 if this table does not hold it.
  std::int64_t find_facet(std::int64_t facet_id) const;

  std::size_t num_quads() const { return quad_id_.size(); }
  std::size_t num_facets() const { return 4 * quad_id_.size(); }
  std::size_t num_nodes() const { return node_id_.size(); }

  std::int64_t quad_id(std::size_t q) const { return quad_id_[q]; }
  std::int64_t facet_id(std::size_t f) const {
    return 4 * quad_id_[f / 4] + static_cast<std::int64_t>(f % 4);
  }
  std::uint32_t corner(std::size_t q, int k) const { return corners_[q][k]; }
  Vec3 centre(std::size_t q) const { return centre_[q]; }

  std::int64_t node_id(std::uint32_t slot) const { return node_id_[slot]; }
  PetscInt node_petsc_index(std::uint32_t slot) const { return node_petsc_[slot]; }
  PetscInt node_fe_local(std::uint32_t slot) const { return node_fe_local_[slot]; }
  Vec3 node_position(std::uint32_t slot) const { return x_[slot]; }

  // Corner slots of facet f: its a and b vertices (c is the centre of quad f/4).
  std::uint32_t facet_corner_a(std::size_t f) const { return corners_[f / 4][f % 4]; }
  std::uint32_t facet_corner_b(std::size_t f) const { return corners_[f / 4][(f + 1) % 4]; }
  Triangle triangle(std::size_t f) const {
    return {x_[facet_corner_a(f)], x_[facet_corner_b(f)], centre_[f / 4]};
  }
  FacetVertexIds vertex_ids(std::size_t f) const {
    return {{node_id_[facet_corner_a(f)], node_id_[facet_corner_b(f)], -(quad_id_[f / 4] + 1)}};
  }

  // Axis-aligned box of all facets (m); empty (lo > hi) when there is none.
  void bounds(Vec3 &lo, Vec3 &hi) const;

 private:
  void update_centres();

  std::vector<std::int64_t> quad_id_;
  std::vector<std::array<std::uint32_t, 4>> corners_;
  std::vector<Vec3> centre_;
  std::vector<std::int64_t> node_id_;
  std::vector<PetscInt> node_petsc_, node_fe_local_;
  std::vector<Vec3> x_, v_;
  std::vector<std::uint32_t> by_id_;  // quads in ascending quad id
};

}  // namespace fedem
