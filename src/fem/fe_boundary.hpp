// Boundary conditions and loads on an FeModel, by geometry or by node set (docs/model.md section 2):
// fixed nodes (a box, a list of node ids, or every node of a group: a rigid, non-deformable
// body), prescribed nodal loads and surface tractions. Element deactivation is
// FeModel::deactivate_group. Every function is collective; each rank selects among its local
// nodes and the owners combine the selections, so the result does not depend on the partition:
// tractions and loaded areas are exact sums (FeModel's assembly), a box load is split by a global
// node count, a prescribed value is taken exactly as given.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "fem/fe_model.hpp"

namespace fedem {

// An axis-aligned box that selects FE nodes (supports, loads).
struct NodeBox {
  std::array<double, 3> lo{}, hi{};  // m
  // Closed box, with a tolerance of 1e-9 of its largest extent (so that nodes on a face count).
  bool contains(const double x[3]) const;
};

std::vector<PetscInt> nodes_in_box(const FeMesh &mesh, const NodeBox &box);
// Local nodes whose ids (HexMesh node indices) are in `ids`.
std::vector<PetscInt> nodes_with_ids(const FeMesh &mesh, std::vector<std::int64_t> ids);
std::vector<PetscInt> nodes_of_group(const FeMesh &mesh, int group);

using Components = std::array<bool, 3>;
inline constexpr Components kAllComponents{true, true, true};

void fix_box(FeModel &model, const NodeBox &box, Components comps = kAllComponents,
             std::array<double, 3> value = {});
void fix_node_set(FeModel &model, const std::vector<std::int64_t> &ids, Components comps = kAllComponents,
                  std::array<double, 3> value = {});
// All nodes of the group fixed where they are (zero displacement): a rigid formation.
void make_rigid(FeModel &model, int group);

// A total force (N) shared equally by the nodes in the box; returns how many nodes share it.
std::int64_t add_load_box(FeModel &model, const NodeBox &box, const std::array<double, 3> &total);
// A uniform traction (Pa) on the exposed faces whose centroid is in the box, as consistent nodal
// loads (2x2 Gauss on the bilinear face, summed exactly); returns the loaded area (m^2, an exact
// sum too).
double add_traction_box(FeModel &model, const NodeBox &box, const std::array<double, 3> &traction);

}  // namespace fedem
