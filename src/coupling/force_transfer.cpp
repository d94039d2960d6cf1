#include "coupling/force_transfer.hpp"

#include <algorithm>
#include <string>

#include "fem/fe_model.hpp"
#include "mpi/error.hpp"

namespace fedem {

std::vector<NodalForce> sum_by_node(const std::vector<NodalForce> &contributions) {
  std::vector<NodalForce> sorted = contributions;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const NodalForce &a, const NodalForce &b) { return a.node < b.node; });
  std::vector<NodalForce> out;
  for (const NodalForce &c : sorted) {
    if (out.empty() || out.back().node != c.node)
      out.push_back(c);
    else
      out.back().force += c.force;
  }
  return out;
}

void add_nodal_forces(FeModel &model, const InterfaceFacets &facets,
                      const std::vector<NodalForce> &contributions) {
  // Node id -> slot, sorted once per call: the facet node table is small next to the particles.
  std::vector<std::pair<std::int64_t, std::uint32_t>> slot_of(facets.num_nodes());
  for (std::uint32_t s = 0; s < facets.num_nodes(); ++s) slot_of[s] = {facets.node_id(s), s};
  std::sort(slot_of.begin(), slot_of.end());
  std::string problem;
  struct OwnedVec {  // destroyed on every exit path, before PetscFinalize
    Vec v;
    ~OwnedVec() { VecDestroy(&v); }
  } f_local{model.create_local_vec()};
  PetscScalar *f = nullptr;
  FEDEM_PETSC(VecGetArray(f_local.v, &f));
  for (const NodalForce &c : sum_by_node(contributions)) {
    const auto it =
        std::lower_bound(slot_of.begin(), slot_of.end(), std::make_pair(c.node, std::uint32_t{0}));
    if (it == slot_of.end() || it->first != c.node) {
      problem = "add_nodal_forces: node " + std::to_string(c.node) + " is not on the interface";
      break;
    }
    const PetscInt v = facets.node_fe_local(it->second);
    if (v < 0) {
      problem = "add_nodal_forces: node " + std::to_string(c.node) + " is not on this rank's FE part";
      break;
    }
    f[3 * v] += c.force.x;
    f[3 * v + 1] += c.force.y;
    f[3 * v + 2] += c.force.z;
  }
  FEDEM_PETSC(VecRestoreArray(f_local.v, &f));
  // Every rank reaches the collective below whatever it found, then all throw together.
  check_collective(model.comm(), problem);
  model.add_external_force_local(f_local.v);
}

}  // namespace fedem
