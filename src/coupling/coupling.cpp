#include "coupling/coupling.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

FacetContactParams contact_params(const DemSystem &dem, const CouplingParams &p) {
  FacetContactParams c;
  for (int m = 0; m < dem.materials().count(); ++m) c.material.push_back(as_given(p.interface));
  c.smoothing_angle = p.smoothing_angle;
  return c;
}

Vec3 global_exact(MPI_Comm comm, const ExactSum s[3]) {
  ExactSum t[3] = {s[0], s[1], s[2]};
  sum_over_ranks(comm, t, 3);
  return {t[0].value(), t[1].value(), t[2].value()};
}

void add_exact(ExactSum s[3], Vec3 f) {
  s[0].add(f.x);
  s[1].add(f.y);
  s[2].add(f.z);
}

}  // namespace

FacetMotion parse_facet_motion(const std::string &s) {
  if (s == "velocity") return FacetMotion::velocity;
  if (s == "fixed") return FacetMotion::fixed;
  throw Error("unknown facet motion '" + s + "' (velocity or fixed)", true);
}

Coupling::Coupling(DemSystem &dem, FeModel &model, DynamicRelaxation &dr, const CouplingParams &p,
                   bool attach)
    : dem_(dem), model_(model), dr_(dr), p_(p), exchange_(model), contacts_(contact_params(dem, p)) {
  if (p_.substeps < 1)
    throw Error("-fe_interval must be >= 1 (DE steps per FE step); it is " + std::to_string(p_.substeps),
                true);
  if (p_.subcycles < 1)
    throw Error("-fe_subcycles must be >= 1 (FE steps per interval); it is " + std::to_string(p_.subcycles),
                true);
  interval_ = p_.substeps * dem.dt();
  fe_dt_ = interval_ / p_.subcycles;  // exact division by 1 when not sub-cycled
  try {
    dr_.setup(fe_dt_);
  } catch (const Error &e) {
    const std::string k = p_.subcycles > 1
                              ? " / k = " + std::to_string(p_.substeps) + " x " + std::to_string(dem.dt()) +
                                    " / " + std::to_string(p_.subcycles)
                              : " = " + std::to_string(p_.substeps) + " x " + std::to_string(dem.dt());
    throw Error("multiple time stepping: the FE step n x dt_DE" + k + " s cannot be stable (" + e.what() +
                    "); lower -fe_interval, raise -fe_subcycles or use -fe_mass_scaling auto",
                e.collective());
  }
  margin_ = dem.max_radius() + dem.skin();
  FEDEM_PETSC(VecDuplicate(model.external_force(), &p_base_));
  FEDEM_PETSC(VecCopy(model.external_force(), p_base_));
  x_global_ = model.create_global_vec();
  x_local_ = model.create_local_vec();
  root_start_.resize(p_.subcycles);
  owned_positions(root_start_[0]);
  for (int m = 1; m < p_.subcycles; ++m) root_start_[m] = root_start_[0];
  root_vel_.assign(p_.subcycles, std::vector<Vec3>(root_start_[0].size(), Vec3{}));
  leaf_start_.resize(p_.subcycles);
  leaf_vel_.resize(p_.subcycles);
  root_dist_ = root_start_[0];
  root_sum_.assign(3 * root_dist_.size(), ExactSum{});
  if (attach) dem.set_external(this);
}

Coupling::~Coupling() {
  dem_.set_external(nullptr);
  VecDestroy(&p_base_);
  VecDestroy(&x_global_);
  VecDestroy(&x_local_);
}

void Coupling::owned_positions(std::vector<Vec3> &x) const {
  const FeMesh &mesh = model_.mesh();
  x.resize(exchange_.num_roots());
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(model_.displacement(), &u));
  for (std::size_t k = 0; k < x.size(); ++k) {
    const PetscInt v = exchange_.root_vertex(k), d = mesh.owned_dof(v);
    const double *X = mesh.reference_position(v);
    x[k] = {X[0] + PetscRealPart(u[d]), X[1] + PetscRealPart(u[d + 1]), X[2] + PetscRealPart(u[d + 2])};
  }
  FEDEM_PETSC(VecRestoreArrayRead(model_.displacement(), &u));
}

void Coupling::owned_velocities(std::vector<Vec3> &v) const {
  const FeMesh &mesh = model_.mesh();
  v.resize(exchange_.num_roots());
  const PetscScalar *a;
  FEDEM_PETSC(VecGetArrayRead(model_.velocity(), &a));
  for (std::size_t k = 0; k < v.size(); ++k) {
    const PetscInt d = mesh.owned_dof(exchange_.root_vertex(k));
    v[k] = {PetscRealPart(a[d]), PetscRealPart(a[d + 1]), PetscRealPart(a[d + 2])};
  }
  FEDEM_PETSC(VecRestoreArrayRead(model_.velocity(), &a));
}

ParticleSpan Coupling::span(const DemSystem &dem) const {
  const ParticleStore &ps = dem.particles();
  ParticleSpan s;
  s.n = ps.n_owned;
  s.id = ps.gid.data();
  s.x = ps.x.data();
  s.v = ps.v.data();
  s.w = ps.w.data();
  s.radius = ps.r.data();
  s.material = ps.mat.data();
  return s;
}

void Coupling::flush_leaf_sums() {
  if (!distributed_) return;  // the same on every rank: the first rebuild distributes everywhere
  exchange_.reduce(leaf_sum_, root_sum_);
  std::fill(leaf_sum_.begin(), leaf_sum_.end(), ExactSum{});
}

void Coupling::set_facet_velocities(int m) {
  if (m == facet_segment_) return;
  exchange_.facets().set_node_velocities(p_.motion == FacetMotion::velocity ? leaf_vel_[m]
                                                                            : std::vector<Vec3>{});
  facet_segment_ = m;
}

void Coupling::broadcast_path() {
  for (int m = 0; m < p_.subcycles; ++m) {
    exchange_.broadcast(root_start_[m], leaf_start_[m]);
    exchange_.broadcast(root_vel_[m], leaf_vel_[m]);
  }
  facet_segment_ = -1;
}

void Coupling::save_histories(std::vector<ExternalHistory> &out) const {
  for (const FacetContactRecord &r : contacts_.contacts()) out.push_back({r.index, r.facet, r.ft});
}

void Coupling::rebuilt(const DemSystem &dem, const std::vector<ExternalHistory> &carried) {
  PhaseScope s(t_exchange_);
  // 1. This interval's sums so far go to the FE owners before the holder tables change (exact
  //    sums: reducing early gives the same bits as reducing at the FE step).
  flush_leaf_sums();
  // 2. Distribution positions: the middle of the interval's path (half-way along sub-step k/2,
  //    or its start for an even k), so that every position the facets take until the next FE step
  //    is within half of the path of it. (A restart keeps the positions of the run's last
  //    distribution: they decide when the next rebuild comes.)
  const int mid = p_.subcycles / 2;
  const double half =
      p_.motion == FacetMotion::velocity ? static_cast<double>(p_.subcycles - 2 * mid) * (0.5 * fe_dt_) : 0.0;
  if (!keep_distribution_)
    for (std::size_t k = 0; k < root_dist_.size(); ++k)
      root_dist_[k] = root_start_[mid][k] + half * root_vel_[mid][k];
  keep_distribution_ = false;
  const FeMesh &mesh = model_.mesh();
  {
    PetscScalar *g;
    FEDEM_PETSC(VecGetArray(x_global_, &g));
    for (std::size_t k = 0; k < root_dist_.size(); ++k) {
      const PetscInt d = mesh.owned_dof(exchange_.root_vertex(k));
      g[d] = root_dist_[k].x, g[d + 1] = root_dist_[k].y, g[d + 2] = root_dist_[k].z;
    }
    FEDEM_PETSC(VecRestoreArray(x_global_, &g));
    FEDEM_PETSC(DMGlobalToLocalBegin(mesh.dm(), x_global_, INSERT_VALUES, x_local_));
    FEDEM_PETSC(DMGlobalToLocalEnd(mesh.dm(), x_global_, INSERT_VALUES, x_local_));
    const PetscScalar *l;
    PetscInt n = 0;
    FEDEM_PETSC(VecGetLocalSize(x_local_, &n));
    FEDEM_PETSC(VecGetArrayRead(x_local_, &l));
    x_local_copy_.assign(l, l + n);
    FEDEM_PETSC(VecRestoreArrayRead(x_local_, &l));
  }
  exchange_.distribute(model_, x_local_copy_, dem.slabs().bounds(), margin_);
  distributed_ = true;
  InterfaceFacets &facets = exchange_.facets();
  leaf_sum_.assign(3 * facets.num_nodes(), ExactSum{});
  // 3. Candidates at the distribution positions, for the particles at their rebuild positions
  //    (where they are now, except in a restart's reconstruction of the lists).
  exchange_.broadcast(root_dist_, leaf_x_);
  facets.set_node_positions(leaf_x_);
  grid_.build(facets, margin_, margin_);
  ParticleSpan at_build = span(dem);
  at_build.x = dem.particles().x_build.data();
  contacts_.rebuild(grid_, facets, at_build, dem.skin());
  // 4. The interval's path on the holders, and the carried contact springs.
  broadcast_path();
  set_facet_velocities(segment(j_));
  std::vector<FacetContacts::Carried> c;
  c.reserve(carried.size());
  const ParticleStore &ps = dem.particles();
  for (const ExternalHistory &h : carried) c.push_back({ps.gid[h.particle], h.key, h.ft});
  contacts_.set_histories(facets, c);
}

void Coupling::add_forces(const DemSystem &dem, Vec3 *f, Vec3 *t) {
  PhaseScope s(t_contact_);
  InterfaceFacets &facets = exchange_.facets();
  // Facet positions of this DE step on the interval's path (computed from the sub-step's start,
  // not accumulated: the same bits on every holder and no drift). DE step j is on sub-step m, at
  // j dt_DE - m dt_FE = (j k - m n) dt_DE / k into it (j dt_DE when k = 1).
  const int m = segment(j_);
  const double tau =
      p_.motion == FacetMotion::velocity
          ? static_cast<double>(j_ * p_.subcycles - m * p_.substeps) * (dem.dt() / p_.subcycles)
          : 0.0;
  const std::vector<Vec3> &start = leaf_start_[m], &vel = leaf_vel_[m];
  leaf_x_.resize(start.size());
  for (std::size_t k = 0; k < start.size(); ++k) leaf_x_[k] = start[k] + tau * vel[k];
  facets.set_node_positions(leaf_x_);
  set_facet_velocities(m);
  nodal_.clear();
  contacts_.compute(facets, span(dem), dem.dt(), f, t, nodal_);
  for (const NodalForce &n : nodal_) {
    if (!(exact_sum_accepts(n.force.x) && exact_sum_accepts(n.force.y) && exact_sum_accepts(n.force.z)))
      throw Error("interface force " + std::to_string(norm(n.force)) + " N at FE node " +
                  std::to_string(n.node) +
                  ": not finite or beyond 4e12 N (the DE step is too large for the contact stiffness)");
    add_exact(&leaf_sum_[3 * static_cast<std::size_t>(n.slot)], n.force);
  }
}

void Coupling::normal_forces(std::vector<double> &fn) const {
  for (const FacetContactRecord &r : contacts_.contacts()) fn.push_back(std::fabs(r.fn));
}

void Coupling::contacts(std::vector<Contact> &out) const {
  for (const FacetContactRecord &r : contacts_.contacts()) out.push_back({r.particle, r.point, r.force});
}

void Coupling::after_dem_step() {
  if (++j_ < p_.substeps) return;
  j_ = 0;
  fe_step();
}

void Coupling::apply_interface_force() {
  const FeMesh &mesh = model_.mesh();
  const double inv_n = 1.0 / p_.substeps;
  FEDEM_PETSC(VecCopy(p_base_, model_.external_force()));
  PetscScalar *a;
  FEDEM_PETSC(VecGetArray(model_.external_force(), &a));
  for (std::size_t k = 0; k < exchange_.num_roots(); ++k) {
    const PetscInt d = mesh.owned_dof(exchange_.root_vertex(k));
    for (int c = 0; c < 3; ++c) a[d + c] += root_sum_[3 * k + c].value() * inv_n;
  }
  FEDEM_PETSC(VecRestoreArray(model_.external_force(), &a));
}

void Coupling::fe_step() {
  {
    PhaseScope s(t_exchange_);
    flush_leaf_sums();
  }
  // The interval's total, for reports (exact).
  ExactSum total[3];
  for (std::size_t k = 0; k < exchange_.num_roots(); ++k)
    for (int c = 0; c < 3; ++c) total[c].add(root_sum_[3 * k + c]);
  last_interval_force_ = (1.0 / p_.substeps) * global_exact(model_.comm(), total);
  const int k = p_.subcycles;
  if (held_) {
    std::fill(root_sum_.begin(), root_sum_.end(), ExactSum{});
    for (int m = 0; m < k; ++m) {
      if (m > 0) root_start_[m] = root_start_[0];
      std::fill(root_vel_[m].begin(), root_vel_[m].end(), Vec3{});
    }
  } else {
    PhaseScope s(t_fe_);
    apply_interface_force();
    std::fill(root_sum_.begin(), root_sum_.end(), ExactSum{});
    // The k sub-steps under the interval's force; with velocity-following facets each one's start
    // and velocity make a segment of the path, with fixed facets they sit at the end.
    for (int m = 0; m < k; ++m) {
      if (p_.motion == FacetMotion::velocity) owned_positions(root_start_[m]);
      dr_.step();
      ++fe_steps_;
      if (p_.motion == FacetMotion::velocity) owned_velocities(root_vel_[m]);
    }
    if (p_.motion == FacetMotion::fixed) {
      owned_positions(root_start_[0]);
      for (int m = 1; m < k; ++m) root_start_[m] = root_start_[0];
    }
  }
  // Facet motion since the distribution: every vertex of the interval's path (each sub-step's end;
  // its start is the previous one's end, the first the last interval's) must stay within skin/2 of
  // the distribution positions, or the candidates may miss a contact; a path longer than the skin
  // is an error.
  const double reach = p_.motion == FacetMotion::velocity ? fe_dt_ : 0.0;
  double d_far = 0, d_step = 0;
  for (std::size_t q = 0; q < root_dist_.size(); ++q) {
    double path = 0;
    for (int m = 0; m < k; ++m) {
      const Vec3 seg = reach * root_vel_[m][q];
      d_far = std::max(d_far, norm(root_start_[m][q] + seg - root_dist_[q]));
      path += norm(seg);
    }
    d_step = std::max(d_step, path);
  }
  d_far = global_max(model_.comm(), d_far);
  d_step = global_max(model_.comm(), d_step);
  const double skin = dem_.skin();
  if (d_step > skin)
    throw Error("the FE surface moved " + std::to_string(d_step) + " m in one FE " +
                    (k > 1 ? "interval" : "step") + ", more than the Verlet skin (" + std::to_string(skin) +
                    " m): lower -fe_interval or raise -dem_skin",
                true);
  if (d_far > 0.5 * skin) dem_.force_rebuild();
  PhaseScope s(t_exchange_);
  broadcast_path();
  set_facet_velocities(0);
}

std::vector<Coupling::NodeSums> Coupling::interval_sums() {
  flush_leaf_sums();
  std::vector<NodeSums> out(exchange_.num_roots());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].node = model_.mesh().node_id(exchange_.root_vertex(k));
    for (int c = 0; c < 3; ++c) out[k].f[c] = root_sum_[3 * k + c];
  }
  std::sort(out.begin(), out.end(), [](const NodeSums &a, const NodeSums &b) { return a.node < b.node; });
  return out;
}

Coupling::State Coupling::state() {
  check_collective(model_.comm(), p_.subcycles > 1
                                      ? "checkpoints of a sub-cycled coupled run are not supported "
                                        "(the checkpoint holds one FE step's path per node): drop "
                                        "-fe_subcycles or the -checkpoint_* options"
                                      : "");
  State s;
  s.fe_steps = fe_steps_;
  s.steps_in_interval = j_;
  s.held = held_;
  s.last_interval_force = last_interval_force_;
  flush_leaf_sums();
  const std::size_t n = exchange_.num_roots();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  const FeMesh &mesh = model_.mesh();
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return mesh.node_id(exchange_.root_vertex(a)) < mesh.node_id(exchange_.root_vertex(b));
  });
  for (std::size_t k : order) {
    s.node.push_back(mesh.node_id(exchange_.root_vertex(k)));
    s.start.push_back(root_start_[0][k]);
    s.velocity.push_back(root_vel_[0][k]);
    s.distributed.push_back(root_dist_[k]);
    for (int c = 0; c < 3; ++c) s.sums.push_back(root_sum_[3 * k + c]);
  }
  return s;
}

void Coupling::restore(const State &s) {
  std::string bad;
  if (p_.subcycles > 1)
    bad = "cannot resume a coupled run with -fe_subcycles > 1 (not supported): drop -fe_subcycles";
  const std::size_t n = s.node.size();
  if (s.start.size() != n || s.velocity.size() != n || s.distributed.size() != n || s.sums.size() != 3 * n)
    bad = "coupling state: inconsistent table sizes";
  if (s.steps_in_interval < 0 || s.steps_in_interval >= p_.substeps)
    bad = "coupling state: step " + std::to_string(s.steps_in_interval) + " of an interval of " +
          std::to_string(p_.substeps) + " DE steps (was -fe_interval changed?)";
  const FeMesh &mesh = model_.mesh();
  for (std::size_t k = 0; k < exchange_.num_roots() && bad.empty(); ++k) {
    const std::int64_t id = mesh.node_id(exchange_.root_vertex(k));
    const auto it = std::lower_bound(s.node.begin(), s.node.end(), id);
    if (it == s.node.end() || *it != id) {
      bad = "coupling state: no entry for FE node " + std::to_string(id) + " (a different mesh?)";
      break;
    }
    const std::size_t m = static_cast<std::size_t>(it - s.node.begin());
    root_start_[0][k] = s.start[m];
    root_vel_[0][k] = s.velocity[m];
    root_dist_[k] = s.distributed[m];
    for (int c = 0; c < 3; ++c) root_sum_[3 * k + c] = s.sums[3 * m + c];
  }
  check_collective(model_.comm(), bad);
  fe_steps_ = s.fe_steps;
  j_ = s.steps_in_interval;
  held_ = s.held;
  last_interval_force_ = s.last_interval_force;
  // The holders' tables at the restored distribution positions, the springs from the records.
  distributed_ = false;
  leaf_sum_.clear();
  keep_distribution_ = true;
  dem_.attach_external(this);
}

// Summed when asked for, from the last step's contact records and nodal forces (both kept until
// the next step's forces), not in every step.
Vec3 Coupling::step_force_on_particles() const {
  ExactSum s[3];
  for (const FacetContactRecord &r : contacts_.contacts()) add_exact(s, r.force);
  return global_exact(model_.comm(), s);
}

Vec3 Coupling::step_force_on_nodes() const {
  ExactSum s[3];
  for (const NodalForce &n : nodal_) add_exact(s, n.force);
  return global_exact(model_.comm(), s);
}

Vec3 Coupling::last_interval_force() const {
  return last_interval_force_;
}

std::int64_t Coupling::contact_count() const {
  return global_sum(model_.comm(), static_cast<std::int64_t>(contacts_.contacts().size()));
}

std::int64_t Coupling::held_facets_total() const {
  return global_sum(model_.comm(), static_cast<std::int64_t>(exchange_.facets().num_facets()));
}

}  // namespace fedem
