#include "coupling/interface_facets.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "fem/fe_model.hpp"
#include "mpi/error.hpp"

namespace fedem {

InterfaceFacets::InterfaceFacets(std::vector<std::int64_t> quad_ids,
                                 std::vector<std::array<std::uint32_t, 4>> corners,
                                 std::vector<std::int64_t> node_ids, std::vector<PetscInt> node_petsc_index,
                                 std::vector<PetscInt> node_fe_local, std::vector<Vec3> node_positions)
    : quad_id_(std::move(quad_ids)),
      corners_(std::move(corners)),
      centre_(quad_id_.size()),
      node_id_(std::move(node_ids)),
      node_petsc_(std::move(node_petsc_index)),
      node_fe_local_(std::move(node_fe_local)),
      x_(std::move(node_positions)) {
  const std::size_t nn = node_id_.size();
  if (corners_.size() != quad_id_.size() || node_petsc_.size() != nn || node_fe_local_.size() != nn ||
      x_.size() != nn)
    throw Error("InterfaceFacets: inconsistent table sizes");
  for (const auto &c : corners_)
    for (std::uint32_t s : c)
      if (s >= nn)
        throw Error("InterfaceFacets: corner slot " + std::to_string(s) + " beyond the node table");
  update_centres();
  by_id_.resize(quad_id_.size());
  for (std::size_t q = 0; q < quad_id_.size(); ++q) by_id_[q] = static_cast<std::uint32_t>(q);
  std::sort(by_id_.begin(), by_id_.end(),
            [this](std::uint32_t a, std::uint32_t b) { return quad_id_[a] < quad_id_[b]; });
}

InterfaceFacets InterfaceFacets::from_fe_model(const FeModel &model) {
  const FeMesh &mesh = model.mesh();
  const std::vector<SurfaceFace> &faces = model.surface_faces();
  // Slot of each local FE node on the surface; nodes appear in first-use order.
  std::vector<std::int64_t> slot_of(static_cast<std::size_t>(mesh.num_nodes()), -1);
  std::vector<std::int64_t> quad_ids, node_ids;
  std::vector<std::array<std::uint32_t, 4>> corners;
  std::vector<PetscInt> petsc, local;
  quad_ids.reserve(faces.size());
  corners.reserve(faces.size());
  for (const SurfaceFace &s : faces) {
    quad_ids.push_back(6 * mesh.cell_id(s.cell) + s.face);
    std::array<std::uint32_t, 4> c{};
    for (int k = 0; k < 4; ++k) {
      const PetscInt v = s.nodes[k];
      if (slot_of[v] < 0) {
        slot_of[v] = static_cast<std::int64_t>(node_ids.size());
        node_ids.push_back(mesh.node_id(v));
        petsc.push_back(mesh.node_global_index(v));
        local.push_back(v);
      }
      c[k] = static_cast<std::uint32_t>(slot_of[v]);
    }
    corners.push_back(c);
  }
  std::vector<Vec3> x(node_ids.size());
  InterfaceFacets f(std::move(quad_ids), std::move(corners), std::move(node_ids), std::move(petsc),
                    std::move(local), std::move(x));
  f.update_positions(model);
  return f;
}

void InterfaceFacets::update_positions(const FeModel &model) {
  std::vector<double> xs;
  model.current_positions(xs);
  for (std::size_t s = 0; s < node_id_.size(); ++s) {
    const PetscInt v = node_fe_local_[s];
    if (v >= 0) x_[s] = {xs[3 * v], xs[3 * v + 1], xs[3 * v + 2]};
  }
  update_centres();
}

void InterfaceFacets::set_node_positions(const std::vector<Vec3> &x) {
  if (x.size() != x_.size()) throw Error("InterfaceFacets::set_node_positions: wrong number of nodes");
  x_ = x;
  update_centres();
}

void InterfaceFacets::set_node_velocities(const std::vector<Vec3> &v) {
  if (!v.empty() && v.size() != x_.size())
    throw Error("InterfaceFacets::set_node_velocities: wrong number of nodes");
  v_ = v;
}

Vec3 InterfaceFacets::velocity_at(std::size_t f, const double w[3]) const {
  if (v_.empty()) return Vec3{};
  const auto &c = corners_[f / 4];
  const Vec3 centre = 0.25 * (((v_[c[0]] + v_[c[1]]) + v_[c[2]]) + v_[c[3]]);
  return (w[0] * v_[facet_corner_a(f)] + w[1] * v_[facet_corner_b(f)]) + w[2] * centre;
}

std::int64_t InterfaceFacets::find_facet(std::int64_t facet_id) const {
  if (facet_id < 0) return -1;
  const std::int64_t quad = facet_id / 4;
  const auto it = std::lower_bound(by_id_.begin(), by_id_.end(), quad,
                                   [this](std::uint32_t q, std::int64_t id) { return quad_id_[q] < id; });
  if (it == by_id_.end() || quad_id_[*it] != quad) return -1;
  return 4 * static_cast<std::int64_t>(*it) + facet_id % 4;
}

void InterfaceFacets::update_centres() {
  centre_.resize(quad_id_.size());
  for (std::size_t q = 0; q < quad_id_.size(); ++q) {
    const auto &c = corners_[q];
    centre_[q] = 0.25 * (((x_[c[0]] + x_[c[1]]) + x_[c[2]]) + x_[c[3]]);  // Eq. 11
  }
}

void InterfaceFacets::bounds(Vec3 &lo, Vec3 &hi) const {
  const double big = std::numeric_limits<double>::max();
  lo = {big, big, big};
  hi = {-big, -big, -big};
  // The centres lie inside their quads' corner hull: the corners bound every facet.
  for (const auto &c : corners_)
    for (std::uint32_t s : c) {
      const Vec3 p = x_[s];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
}

}  // namespace fedem
