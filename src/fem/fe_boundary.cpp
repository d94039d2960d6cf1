#include "fem/fe_boundary.hpp"

#include <algorithm>
#include <cmath>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

bool NodeBox::contains(const double x[3]) const {
  const double ext = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
  const double tol = 1e-9 * std::max(ext, 1e-12);
  for (int i = 0; i < 3; ++i)
    if (x[i] < lo[i] - tol || x[i] > hi[i] + tol) return false;
  return true;
}

std::vector<PetscInt> nodes_in_box(const FeMesh &mesh, const NodeBox &box) {
  std::vector<PetscInt> out;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (box.contains(mesh.reference_position(v))) out.push_back(v);
  return out;
}

std::vector<PetscInt> nodes_with_ids(const FeMesh &mesh, std::vector<std::int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  std::vector<PetscInt> out;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (std::binary_search(ids.begin(), ids.end(), mesh.node_id(v))) out.push_back(v);
  return out;
}

std::vector<PetscInt> nodes_of_group(const FeMesh &mesh, int group) {
  std::vector<char> mark(static_cast<std::size_t>(mesh.num_nodes()), 0);
  for (PetscInt c = 0; c < mesh.num_cells(); ++c)
    if (mesh.cell_group(c) == group)
      for (int a = 0; a < 8; ++a) mark[mesh.cell_nodes(c)[a]] = 1;
  std::vector<PetscInt> out;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mark[v]) out.push_back(v);
  return out;
}

void fix_box(FeModel &model, const NodeBox &box, Components comps, std::array<double, 3> value) {
  model.constrain_local_nodes(nodes_in_box(model.mesh(), box), comps, value);
}

void fix_node_set(FeModel &model, const std::vector<std::int64_t> &ids, Components comps,
                  std::array<double, 3> value) {
  model.constrain_local_nodes(nodes_with_ids(model.mesh(), ids), comps, value);
}

void make_rigid(FeModel &model, int group) {
  std::string bad;
  if (group < 0 || group >= static_cast<int>(model.mesh().group_names().size()))
    bad = "FE: no element group " + std::to_string(group) + " to make rigid";
  check_collective(model.comm(), bad);
  model.constrain_local_nodes(nodes_of_group(model.mesh(), group), kAllComponents, {0, 0, 0});
}

std::int64_t add_load_box(FeModel &model, const NodeBox &box, const std::array<double, 3> &total) {
  const FeMesh &mesh = model.mesh();
  std::vector<PetscInt> mine;
  for (PetscInt v : nodes_in_box(mesh, box))
    if (mesh.owned(v)) mine.push_back(v);
  const std::int64_t count = global_sum(model.comm(), static_cast<std::int64_t>(mine.size()));
  if (count == 0) return 0;
  PetscScalar *f;
  FEDEM_PETSC(VecGetArray(model.external_force(), &f));
  for (PetscInt v : mine)
    for (int i = 0; i < 3; ++i) f[mesh.owned_dof(v) + i] += total[i] / static_cast<double>(count);
  FEDEM_PETSC(VecRestoreArray(model.external_force(), &f));
  return count;
}

double add_traction_box(FeModel &model, const NodeBox &box, const std::array<double, 3> &traction) {
  // The nodal loads of a face, and the areas, go into exact sums: the same bits whatever order
  // this rank's faces come in and however the faces are split over the ranks. Areas (m^2) are
  // small numbers, summed in a unit from the largest face (a global max) times the face count.
  const FeMesh &mesh = model.mesh();
  std::vector<ExactSum> f(3 * static_cast<std::size_t>(mesh.num_nodes()));
  const double q = 1 / std::sqrt(3.0);
  const double gp[4][2] = {{-q, -q}, {q, -q}, {q, q}, {-q, q}};
  std::vector<double> face_area;
  bool in_range = true;
  for (const SurfaceFace &s : model.surface_faces()) {
    double x[4][3], mid[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) {
        x[a][i] = mesh.reference_position(s.nodes[a])[i];
        mid[i] += 0.25 * x[a][i];
      }
    if (!box.contains(mid)) continue;
    double area = 0;
    for (const auto &g : gp) {
      const double r = g[0], t = g[1];
      const double N[4] = {0.25 * (1 - r) * (1 - t), 0.25 * (1 + r) * (1 - t), 0.25 * (1 + r) * (1 + t),
                           0.25 * (1 - r) * (1 + t)};
      const double dr[4] = {-0.25 * (1 - t), 0.25 * (1 - t), 0.25 * (1 + t), -0.25 * (1 + t)};
      const double dt[4] = {-0.25 * (1 - r), -0.25 * (1 + r), 0.25 * (1 + r), 0.25 * (1 - r)};
      double a1[3] = {0, 0, 0}, a2[3] = {0, 0, 0};
      for (int a = 0; a < 4; ++a)
        for (int i = 0; i < 3; ++i) {
          a1[i] += dr[a] * x[a][i];
          a2[i] += dt[a] * x[a][i];
        }
      const double n[3] = {a1[1] * a2[2] - a1[2] * a2[1], a1[2] * a2[0] - a1[0] * a2[2],
                           a1[0] * a2[1] - a1[1] * a2[0]};
      const double dA = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      area += dA;
      for (int a = 0; a < 4; ++a)
        for (int i = 0; i < 3; ++i) {
          const double load = N[a] * dA * traction[i];
          in_range = in_range && exact_sum_accepts(load);
          f[3 * s.nodes[a] + i].add(load);
        }
    }
    face_area.push_back(area);
  }
  check_collective(model.comm(), in_range ? "" : "FE traction: a nodal load is not finite or beyond 4e12 N");
  model.add_external_force_local(f);
  // Each face belongs to one cell on one rank, so the local areas add up.
  double top = 0;
  for (double a : face_area) top = std::fmax(top, a);
  const double faces =
      static_cast<double>(global_sum(model.comm(), static_cast<std::int64_t>(face_area.size())));
  const double unit = exact_unit(global_max(model.comm(), top) * faces);
  ExactSum total;
  for (double a : face_area) total.add(a * unit);
  sum_over_ranks(model.comm(), &total, 1);
  return to_double(total) / unit;
}

}  // namespace fedem
