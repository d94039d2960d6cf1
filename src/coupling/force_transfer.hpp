// Force transfer from a facet contact to the FE nodes (docs/model.md section 3.3, Eq. 12): the force on
// the facet is distributed by the linear shape functions of the triangle at the contact point (its
// barycentric coordinates w_a, w_b, w_c); the centre node has no dofs, so its share w_c is split
// equally among the quad's four corners (the transpose of Eq. 11's averaging, which keeps the
// total force and is the work-consistent split for x_O = mean of the corners).
//
// Contributions are (FE node id, force) pairs keyed by FeMesh::node_id, so that a later parallel
// step can sum them into the owning FE nodes whichever rank computed them; sum_by_node orders them
// by node id first, which makes the sums independent of the order the contacts were found in.
#pragma once
#include <cstdint>
#include <vector>

#include "coupling/interface_facets.hpp"

namespace fedem {

class FeModel;

struct NodalForce {
  std::int64_t node;   // FE node id (FeMesh::node_id)
  std::uint32_t slot;  // the node's slot in the InterfaceFacets that produced it
  Vec3 force;          // N
};

// Appends the four corner contributions of a force on facet f applied at barycentric point w.
inline void transfer_to_nodes(const InterfaceFacets &facets, std::size_t f, const double w[3], Vec3 force,
                              std::vector<NodalForce> &out) {
  const std::size_t q = f / 4;
  const int k = static_cast<int>(f % 4);
  const double centre_share = 0.25 * w[2];
  for (int j = 0; j < 4; ++j) {
    double s = centre_share;
    if (j == k) s += w[0];
    if (j == (k + 1) % 4) s += w[1];
    const std::uint32_t slot = facets.corner(q, j);
    out.push_back({facets.node_id(slot), slot, s * force});
  }
}

// Sums contributions of the same node (sorted by node id, then summed in input order within a
// node: deterministic for a given input order).
std::vector<NodalForce> sum_by_node(const std::vector<NodalForce> &contributions);

// Serial and same-rank path: adds the contributions of nodes this rank's FeModel has to its
// external force (Eq. 1's P). Collective (FeModel::add_external_force_local is). A contribution
// for a node the facets do not know is an error; one for a node of the facets that this FeModel
// does not have (a ghost facet) is an error too until the PetscSF reduction exists.
void add_nodal_forces(FeModel &model, const InterfaceFacets &facets,
                      const std::vector<NodalForce> &contributions);

}  // namespace fedem
