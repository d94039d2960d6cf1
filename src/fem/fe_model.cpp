#include "fem/fe_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

FeModel::FeModel(FeMesh &mesh, const std::vector<hex8::Material> &group_materials,
                 hex8::Kinematics kinematics, hex8::ElementType element)
    : mesh_(mesh), assembly_(mesh), kinematics_(kinematics), element_(element), materials_(group_materials) {
  std::string bad;
  if (element_ == hex8::ElementType::hex8_im && kinematics_ != hex8::Kinematics::small_strain)
    bad =
        "-fe_element hex8_im is small-strain only: use -fe_kinematics small_strain, or -fe_element hex8 "
        "for total_lagrangian";
  else if (materials_.size() != mesh_.group_names().size())
    bad = "FE model: " + std::to_string(materials_.size()) + " materials for " +
          std::to_string(mesh_.group_names().size()) + " element groups";
  check_collective(comm(), bad);
  for (const auto &m : materials_) lame_.push_back(hex8::Lame::of(m));
  group_active_.assign(materials_.size(), 1);

  geometry_.resize(static_cast<std::size_t>(mesh_.num_cells()));
  for (PetscInt c = 0; c < mesh_.num_cells() && bad.empty(); ++c) {
    double x[8][3];
    const PetscInt *n = mesh_.cell_nodes(c);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) x[a][i] = mesh_.reference_position(n[a])[i];
    if (!hex8::compute_geometry(x, geometry_[c]))
      bad = "FE mesh: element " + std::to_string(mesh_.cell_id(c)) +
            " is inverted or degenerate (non-positive Jacobian; check the node order)";
    else if (element_ == hex8::ElementType::hex8_im) {
      if (modes_.empty()) modes_.resize(geometry_.size());
      if (!hex8::compute_incompatible_modes(x, geometry_[c], lame_[mesh_.cell_group(c)], modes_[c]))
        bad = "FE mesh: element " + std::to_string(mesh_.cell_id(c)) +
              " is degenerate for hex8_im (centre Jacobian or mode stiffness not positive)";
    }
  }
  check_collective(comm(), bad);
  if (!modes_.empty()) {
    kc_.resize(geometry_.size() * 576);
    for (std::size_t c = 0; c < geometry_.size(); ++c) {
      double K[24][24];
      hex8::stiffness_im(geometry_[c], modes_[c], lame_[mesh_.cell_group(static_cast<PetscInt>(c))], K);
      std::copy(&K[0][0], &K[0][0] + 576, &kc_[576 * c]);
    }
  }

  DM dm = mesh_.dm();
  FEDEM_PETSC(DMCreateGlobalVector(dm, &u_));
  for (Vec *w : {&v_, &m_, &m_phys_, &f_ext_, &f_int_}) FEDEM_PETSC(VecDuplicate(u_, w));
  FEDEM_PETSC(DMCreateLocalVector(dm, &u_local_));
  for (Vec w : {u_, v_, f_ext_, f_int_, u_local_}) FEDEM_PETSC(VecZeroEntries(w));
  const std::size_t nd = static_cast<std::size_t>(owned_dofs());
  fixed_.assign(nd, 0);
  frozen_.assign(nd, 0);
  fixed_value_.assign(nd, 0.0);
  prescribed_.assign(nd, 0.0);
  compute_mass();
  rebuild_surface();
  rebuild_constrained();
}

FeModel::~FeModel() {
  for (Vec *w : {&u_, &v_, &m_, &m_phys_, &f_ext_, &f_int_, &u_local_}) VecDestroy(w);
}

Vec FeModel::create_local_vec() const {
  Vec w;
  FEDEM_PETSC(DMCreateLocalVector(mesh_.dm(), &w));
  FEDEM_PETSC(VecZeroEntries(w));
  return w;
}

Vec FeModel::create_global_vec() const {
  Vec w;
  FEDEM_PETSC(DMCreateGlobalVector(mesh_.dm(), &w));
  FEDEM_PETSC(VecZeroEntries(w));
  return w;
}

void FeModel::refresh_local() {
  FEDEM_PETSC(DMGlobalToLocalBegin(mesh_.dm(), u_, INSERT_VALUES, u_local_));
  FEDEM_PETSC(DMGlobalToLocalEnd(mesh_.dm(), u_, INSERT_VALUES, u_local_));
}

void FeModel::finish_assembly(Vec g, InsertMode mode, double inv_unit) {
  PetscScalar *a;
  FEDEM_PETSC(VecGetArray(g, &a));
  assembly_.finish(a, mode == ADD_VALUES, inv_unit);
  FEDEM_PETSC(VecRestoreArray(g, &a));
}

void FeModel::compute_internal_force() {
  PhaseScope scope(force_timer_);
  std::vector<ExactSum> &acc = assembly_.begin();
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(u_local_, &u));
  const PetscInt nc = mesh_.num_cells();
  for (PetscInt c = 0; c < nc; ++c) {
    if (!group_active_[mesh_.cell_group(c)]) continue;
    const PetscInt *n = mesh_.cell_nodes(c);
    double ue[8][3], fe[8][3];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) ue[a][i] = PetscRealPart(u[3 * n[a] + i]);
    if (modes_.empty()) {
      hex8::internal_force(geometry_[c], lame_[mesh_.cell_group(c)], kinematics_, ue, fe);
    } else {
      // K_c u by columns (K_c is symmetric): 24 vector updates of 24 entries. Against the
      // Gauss-point evaluation with the modes' solve (hex8::internal_force_im, the same forces to
      // rounding): 2.6 times faster per FE step at the paper's mesh, 1.9 at a 10x finer one
      // (tools/bench_fe.sh).
      const double *__restrict K = &kc_[576 * static_cast<std::size_t>(c)];
      const double *uv = &ue[0][0];
      double *__restrict fv = &fe[0][0];
      for (int r = 0; r < 24; ++r) fv[r] = 0;
      for (int q = 0; q < 24; ++q)
        for (int r = 0; r < 24; ++r) fv[r] += K[24 * q + r] * uv[q];
    }
    double size = 0;
    for (int a = 0; a < 8; ++a) {
      ExactSum *s = &acc[assembly_.slot(n[a])];
      for (int i = 0; i < 3; ++i) {
        s[i].add(fe[a][i]);
        size += std::fabs(fe[a][i]);
      }
    }
    if (!(size <= ExactSum::kMaxTerm) && (bad_cell_ < 0 || mesh_.cell_id(c) < bad_cell_))  // true for NaN
      bad_cell_ = mesh_.cell_id(c);
  }
  FEDEM_PETSC(VecRestoreArrayRead(u_local_, &u));
  finish_assembly(f_int_, INSERT_VALUES);
}

void FeModel::add_external_force_local(Vec f_local) {
  std::vector<ExactSum> &acc = assembly_.begin();
  const PetscScalar *f;
  FEDEM_PETSC(VecGetArrayRead(f_local, &f));
  for (PetscInt v = 0; v < mesh_.num_nodes(); ++v)
    for (int i = 0; i < 3; ++i) {
      const double x = PetscRealPart(f[3 * v + i]);
      acc[assembly_.slot(v) + i].add(x);
      if (!exact_sum_accepts(x) && (bad_node_ < 0 || mesh_.node_id(v) < bad_node_))
        bad_node_ = mesh_.node_id(v);
    }
  FEDEM_PETSC(VecRestoreArrayRead(f_local, &f));
  finish_assembly(f_ext_, ADD_VALUES);
}

void FeModel::add_external_force_local(const std::vector<ExactSum> &f_local) {
  if (f_local.size() != 3 * static_cast<std::size_t>(mesh_.num_nodes()))
    throw Error("add_external_force_local: " + std::to_string(f_local.size()) + " sums for " +
                std::to_string(mesh_.num_nodes()) + " local nodes (3 per node)");
  std::vector<ExactSum> &acc = assembly_.begin();
  for (PetscInt v = 0; v < mesh_.num_nodes(); ++v)
    for (int i = 0; i < 3; ++i) acc[assembly_.slot(v) + i] = f_local[3 * v + i];
  finish_assembly(f_ext_, ADD_VALUES);
}

void FeModel::constrain_local_nodes(const std::vector<PetscInt> &local_nodes, std::array<bool, 3> components,
                                    std::array<double, 3> value) {
  constrain_local_nodes(local_nodes, components,
                        std::vector<std::array<double, 3>>(local_nodes.size(), value));
}

void FeModel::constrain_local_nodes(const std::vector<PetscInt> &local_nodes, std::array<bool, 3> components,
                                    const std::vector<std::array<double, 3>> &values) {
  std::string bad;
  if (values.size() != local_nodes.size())
    bad = "FE constraints: " + std::to_string(values.size()) + " values for " +
          std::to_string(local_nodes.size()) + " nodes";
  check_collective(comm(), bad);
  // Each rank marks the nodes it names with (value, -value); the owner takes the max of both over
  // the ranks that name a node (MPI_MAX, so order independent): a node named by several ranks is
  // fixed once, at exactly the value they give when they agree. A sum and a count (a mean) would
  // divide k v by k for the k ranks that have the node and could miss v by an ulp, differently
  // at different rank counts.
  std::vector<double> w(2 * static_cast<std::size_t>(assembly_.slots()), -HUGE_VAL);
  for (std::size_t k = 0; k < local_nodes.size(); ++k)
    for (int i = 0; i < 3; ++i)
      if (components[i]) {
        const std::size_t s = static_cast<std::size_t>(assembly_.slot(local_nodes[k]) + i);
        w[2 * s] = values[k][i];
        w[2 * s + 1] = -values[k][i];
      }
  assembly_.reduce_max(w);
  for (std::size_t d = 0; d < fixed_.size(); ++d)
    if (w[2 * d] > -HUGE_VAL) {
      const double hi = w[2 * d], lo = -w[2 * d + 1];
      fixed_[d] = 1;
      fixed_value_[d] = hi == lo ? hi : 0.5 * (hi + lo);
    }
  rebuild_constrained();
}

void FeModel::clear_constraints() {
  fixed_.assign(fixed_.size(), 0);
  rebuild_constrained();
}

void FeModel::rebuild_constrained() {
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(u_, &u));
  constrained_.assign(fixed_.size(), 0);
  // A frozen node stays where it was when its last element was switched off.
  for (std::size_t d = 0; d < fixed_.size(); ++d) {
    constrained_[d] = fixed_[d] || frozen_[d];
    prescribed_[d] = fixed_[d] ? fixed_value_[d] : (frozen_[d] ? PetscRealPart(u[d]) : 0.0);
  }
  FEDEM_PETSC(VecRestoreArrayRead(u_, &u));
}

void FeModel::apply_constraints() {
  PetscScalar *u, *v;
  FEDEM_PETSC(VecGetArray(u_, &u));
  FEDEM_PETSC(VecGetArray(v_, &v));
  for (std::size_t d = 0; d < constrained_.size(); ++d)
    if (constrained_[d]) {
      u[d] = prescribed_[d];
      v[d] = 0;
    }
  FEDEM_PETSC(VecRestoreArray(v_, &v));
  FEDEM_PETSC(VecRestoreArray(u_, &u));
  refresh_local();
}

void FeModel::compute_mass() {
  // Element masses are small numbers in kg (1e-5 kg per node on the SS-0 sheet), so they are
  // summed in a unit 2^k from the largest element term (a global max: the same k at any rank
  // count), which leaves room for 2^20 terms per node at a resolution of 2^-80 of that term.
  double top = 0;
  for (PetscInt c = 0; c < mesh_.num_cells(); ++c) {
    const int g = mesh_.cell_group(c);
    if (!group_active_[g]) continue;
    double me[8];
    hex8::lumped_mass(geometry_[c], materials_[g].density, me);
    for (int a = 0; a < 8; ++a) top = std::fmax(top, me[a]);
  }
  const double unit = exact_unit(global_max(comm(), top) * 0x1p20);
  std::vector<ExactSum> &acc = assembly_.begin();
  bool in_range = true;
  for (PetscInt c = 0; c < mesh_.num_cells(); ++c) {
    const int g = mesh_.cell_group(c);
    if (!group_active_[g]) continue;
    double me[8];
    hex8::lumped_mass(geometry_[c], materials_[g].density, me);
    const PetscInt *n = mesh_.cell_nodes(c);
    for (int a = 0; a < 8; ++a) {
      in_range = in_range && exact_sum_accepts(me[a] * unit);
      for (int i = 0; i < 3; ++i) acc[assembly_.slot(n[a]) + i].add(me[a] * unit);
    }
  }
  check_collective(comm(), in_range ? "" : "FE mass: an element mass is not finite (check the densities)");
  finish_assembly(m_phys_, INSERT_VALUES, 1 / unit);
  const PetscScalar *mp;
  FEDEM_PETSC(VecGetArrayRead(m_phys_, &mp));
  for (std::size_t d = 0; d < frozen_.size(); ++d) frozen_[d] = frozen_[d] || !(PetscRealPart(mp[d]) > 0);
  FEDEM_PETSC(VecRestoreArrayRead(m_phys_, &mp));
  set_mass_scale(mass_scale_);
}

void FeModel::set_mass_scale(double s) {
  mass_scale_ = s;
  FEDEM_PETSC(VecCopy(m_phys_, m_));
  FEDEM_PETSC(VecScale(m_, s));
  // A frozen node never moves; a unit mass keeps M^-1 finite in the eigenvalue estimates.
  PetscScalar *m;
  FEDEM_PETSC(VecGetArray(m_, &m));
  for (std::size_t d = 0; d < frozen_.size(); ++d)
    if (frozen_[d]) m[d] = 1;
  FEDEM_PETSC(VecRestoreArray(m_, &m));
}

double FeModel::total_physical_mass() const {
  // Each node's mass sits on its 3 dofs: the first one counts. Exact sum in a unit from the
  // largest node mass times the node count, a bound of the total.
  const PetscScalar *m;
  FEDEM_PETSC(VecGetArrayRead(m_phys_, &m));
  double top = 0;
  for (PetscInt d = 0; d < owned_dofs(); d += 3) top = std::fmax(top, PetscRealPart(m[d]));
  const double unit = exact_unit(global_max(comm(), top) * static_cast<double>(mesh_.global_nodes()));
  ExactSum total;
  for (PetscInt d = 0; d < owned_dofs(); d += 3) total.add(PetscRealPart(m[d]) * unit);
  FEDEM_PETSC(VecRestoreArrayRead(m_phys_, &m));
  sum_over_ranks(comm(), &total, 1);
  return to_double(total) / unit;
}

void FeModel::deactivate_group(int g) {
  std::string bad;
  if (g < 0 || g >= static_cast<int>(group_active_.size()))
    bad = "FE model: no element group " + std::to_string(g);
  check_collective(comm(), bad);
  group_active_[g] = 0;
  compute_mass();
  rebuild_constrained();
  apply_constraints();
  rebuild_surface();
}

void FeModel::rebuild_surface() {
  surface_.clear();
  for (PetscInt c = 0; c < mesh_.num_cells(); ++c) {
    if (!cell_active(c)) continue;
    const PetscInt *n = mesh_.cell_nodes(c);
    for (int f = 0; f < 6; ++f) {
      const int ng = mesh_.face_neighbour_group(c, f);
      if (ng >= 0 && group_active_[ng]) continue;
      SurfaceFace s{
          c,
          f,
          {n[kHexFaceNodes[f][0]], n[kHexFaceNodes[f][1]], n[kHexFaceNodes[f][2]], n[kHexFaceNodes[f][3]]}};
      surface_.push_back(s);
    }
  }
}

std::array<double, 2> FeModel::displacement_extremes(int i) const {
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(u_, &u));
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (PetscInt d = i; d < owned_dofs(); d += 3) {
    lo = std::fmin(lo, PetscRealPart(u[d]));
    hi = std::fmax(hi, PetscRealPart(u[d]));
  }
  FEDEM_PETSC(VecRestoreArrayRead(u_, &u));
  return {global_min(comm(), lo), global_max(comm(), hi)};
}

void FeModel::current_positions(std::vector<double> &x) const {
  const PetscInt nn = mesh_.num_nodes();
  x.resize(3 * static_cast<std::size_t>(nn));
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(u_local_, &u));
  for (PetscInt v = 0; v < nn; ++v)
    for (int i = 0; i < 3; ++i) x[3 * v + i] = mesh_.reference_position(v)[i] + PetscRealPart(u[3 * v + i]);
  FEDEM_PETSC(VecRestoreArrayRead(u_local_, &u));
}

std::vector<hex8::Stress> FeModel::element_stress() const {
  std::vector<hex8::Stress> s(static_cast<std::size_t>(mesh_.num_cells()));
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(u_local_, &u));
  for (PetscInt c = 0; c < mesh_.num_cells(); ++c) {
    if (!cell_active(c)) continue;
    const PetscInt *n = mesh_.cell_nodes(c);
    double ue[8][3];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) ue[a][i] = PetscRealPart(u[3 * n[a] + i]);
    s[c] = modes_.empty() ? hex8::stress(geometry_[c], lame(c), kinematics_, ue)
                          : hex8::stress_im(geometry_[c], modes_[c], lame(c), ue);
  }
  FEDEM_PETSC(VecRestoreArrayRead(u_local_, &u));
  return s;
}

void FeModel::element_stiffness(PetscInt c, double K[24][24]) const {
  if (modes_.empty())
    hex8::stiffness(geometry_[c], lame(c), K);
  else
    hex8::stiffness_im(geometry_[c], modes_[c], lame(c), K);
}

double FeModel::element_stiffness_max_entry(PetscInt c) const {
  return modes_.empty() ? hex8::stiffness_max_entry(geometry_[c], lame(c))
                        : hex8::stiffness_max_entry_im(geometry_[c], modes_[c], lame(c));
}

void FeModel::add_body_force(const std::array<double, 3> &g) {
  // Row-sum lumping is exact for a uniform body force: integral of rho N_a g = m_a g.
  const PetscScalar *m;
  PetscScalar *f;
  FEDEM_PETSC(VecGetArrayRead(m_phys_, &m));
  FEDEM_PETSC(VecGetArray(f_ext_, &f));
  for (PetscInt d = 0; d < owned_dofs(); ++d) f[d] += m[d] * g[d % 3];
  FEDEM_PETSC(VecRestoreArray(f_ext_, &f));
  FEDEM_PETSC(VecRestoreArrayRead(m_phys_, &m));
}

}  // namespace fedem
