#include "fem/dynamic_relaxation.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>

#include "fem/exact_assembly.hpp"
#include "mpi/error.hpp"

namespace fedem {

MassScaling parse_mass_scaling(const std::string &s) {
  if (s == "none") return MassScaling::none;
  if (s == "factor") return MassScaling::factor;
  if (s == "auto") return MassScaling::automatic;
  throw Error("unknown FE mass scaling '" + s + "' (none, factor, auto)", true);
}

DampingMode parse_damping_mode(const std::string &s) {
  if (s == "adaptive") return DampingMode::adaptive;
  if (s == "fixed") return DampingMode::fixed;
  throw Error("unknown FE damping mode '" + s + "' (adaptive, fixed)", true);
}

DynamicRelaxation::DynamicRelaxation(FeModel &model, const DrParams &params) : model_(model), p_(params) {
  for (Vec *w : {&f_prev_, &residual_, &reaction_, &df_, &mv_, &v_old_, &p_avg_, &f_avg_})
    *w = model_.create_global_vec();
  p_.check_every = std::max(1, p_.check_every);
  p_.residual_window = std::max(0, p_.residual_window);
}

DynamicRelaxation::~DynamicRelaxation() {
  for (Vec *w : {&f_prev_, &residual_, &reaction_, &df_, &mv_, &v_old_, &p_avg_, &f_avg_}) VecDestroy(w);
}

void DynamicRelaxation::setup(double dt_target) {
  model_.set_mass_scale(1);
  eig_ = estimate_lambda_max(model_, p_.lanczos_iterations, p_.lanczos_tolerance);
  // Rounded to 30 bits (stable_step.hpp), so everything below, the automatic mass scale included,
  // is computed from the same numbers on every rank and at any rank count. The scale itself is not
  // rounded again: that could only lower it below what the requested step needs, or raise it for
  // nothing. An unconverged Lanczos estimate may be below lambda_max: the Gershgorin bound instead.
  const double lambda = eig_.lambda_max();
  int rank = 0;
  MPI_Comm_rank(model_.comm(), &rank);
  if (!eig_.converged && rank == 0)
    std::printf(
        "[fe] Lanczos estimate of lambda_max %.6e 1/s^2 not converged after %d iterations (residual bound "
        "%.2e of it > -fe_lanczos_tol %.1e): the FE step uses the Gershgorin bound %.6e 1/s^2 (a step %.1f "
        "%% "
        "smaller; raise -fe_lanczos_its)\n",
        eig_.lanczos, eig_.iterations, eig_.lanczos > 0 ? eig_.residual / eig_.lanczos : HUGE_VAL,
        eig_.tolerance, eig_.gershgorin,
        eig_.lanczos > 0 ? 100 * (1 - std::sqrt(eig_.lanczos / eig_.gershgorin)) : 0.0);
  const double dt_physical = lambda > 0 ? 2 / std::sqrt(lambda) : HUGE_VAL;
  const double requested = dt_target > 0 ? dt_target : p_.dt;
  double s = 1;
  std::string bad;
  switch (p_.mass_scaling) {
    case MassScaling::none:
      break;
    case MassScaling::factor:
      s = p_.mass_factor;
      break;
    case MassScaling::automatic:
      if (!(requested > 0))
        bad = "-fe_mass_scaling auto needs a requested FE step (-fe_dt, or n DE steps from the coupling)";
      else if (std::isfinite(dt_physical))
        s = std::max(1.0, std::pow(requested / (p_.dt_safety * dt_physical), 2));
      break;
  }
  model_.set_mass_scale(s);
  dt_stable_ = dt_physical * std::sqrt(s);
  if (requested > 0) {
    dt_ = requested;
    if (dt_ > p_.dt_safety * dt_stable_ * (1 + 1e-12) && bad.empty()) {
      char msg[256];
      std::snprintf(
          msg, sizeof msg,
          "FE step %.6e s exceeds the stable step %.6e s (safety %.2f x 2/sqrt(lambda_max), mass scale "
          "%.4g); lower -fe_dt or use -fe_mass_scaling",
          dt_, p_.dt_safety * dt_stable_, p_.dt_safety, s);
      bad = msg;
    }
  } else {
    dt_ = std::isfinite(dt_stable_) ? p_.dt_safety * dt_stable_ : 1.0;
  }
  check_collective(model_.comm(), bad);
  c_ = p_.damping_mode == DampingMode::fixed
           ? p_.damping
           : (eig_.lanczos_min > 0 ? 2 * std::sqrt(eig_.lanczos_min / s) : 0.0);
  have_previous_ = false;
  averaged_ = 0;
}

void DynamicRelaxation::accumulate_averages() {
  // A plain mean over the first W steps, then weight 1/W: per dof on its owner (any rank count).
  averaged_ = std::min<std::int64_t>(averaged_ + 1, p_.residual_window);
  const double w = 1.0 / static_cast<double>(averaged_);
  const PetscInt nd = model_.owned_dofs();
  PetscScalar *pa, *fa;
  const PetscScalar *P, *F;
  FEDEM_PETSC(VecGetArray(p_avg_, &pa));
  FEDEM_PETSC(VecGetArray(f_avg_, &fa));
  FEDEM_PETSC(VecGetArrayRead(model_.external_force(), &P));
  FEDEM_PETSC(VecGetArrayRead(model_.internal_force(), &F));
  for (PetscInt d = 0; d < nd; ++d) {
    pa[d] += w * (P[d] - pa[d]);
    fa[d] += w * (F[d] - fa[d]);
  }
  FEDEM_PETSC(VecRestoreArrayRead(model_.internal_force(), &F));
  FEDEM_PETSC(VecRestoreArrayRead(model_.external_force(), &P));
  FEDEM_PETSC(VecRestoreArray(f_avg_, &fa));
  FEDEM_PETSC(VecRestoreArray(p_avg_, &pa));
}

void DynamicRelaxation::update(bool check, bool advance, bool averaged) {
  PhaseScope scope(update_timer_);
  const PetscInt nd = model_.owned_dofs();
  const auto &con = model_.constrained();
  const auto &pre = model_.prescribed();
  PetscScalar *u, *v;
  const PetscScalar *m, *P, *F;
  FEDEM_PETSC(VecGetArray(model_.displacement(), &u));
  FEDEM_PETSC(VecGetArray(model_.velocity(), &v));
  FEDEM_PETSC(VecGetArrayRead(model_.mass(), &m));
  FEDEM_PETSC(VecGetArrayRead(model_.external_force(), &P));
  FEDEM_PETSC(VecGetArrayRead(model_.internal_force(), &F));
  if (check) {
    PetscScalar *res, *reac, *df, *mv, *vo;
    const PetscScalar *fp;
    FEDEM_PETSC(VecGetArray(residual_, &res));
    FEDEM_PETSC(VecGetArray(reaction_, &reac));
    FEDEM_PETSC(VecGetArray(df_, &df));
    FEDEM_PETSC(VecGetArray(mv_, &mv));
    FEDEM_PETSC(VecGetArray(v_old_, &vo));
    FEDEM_PETSC(VecGetArrayRead(f_prev_, &fp));
    // The residual and reactions of the averaged forces, or of this step's.
    const PetscScalar *Pr = P, *Fr = F;
    if (averaged) {
      FEDEM_PETSC(VecGetArrayRead(p_avg_, &Pr));
      FEDEM_PETSC(VecGetArrayRead(f_avg_, &Fr));
    }
    for (PetscInt d = 0; d < nd; ++d) {
      const bool fixed = con[d];
      res[d] = fixed ? 0.0 : Pr[d] - Fr[d];
      reac[d] = fixed ? Fr[d] - Pr[d] : 0.0;
      df[d] = fixed || !have_previous_ ? 0.0 : F[d] - fp[d];
      vo[d] = v[d];
      mv[d] = m[d] * v[d];
    }
    if (averaged) {
      FEDEM_PETSC(VecRestoreArrayRead(f_avg_, &Fr));
      FEDEM_PETSC(VecRestoreArrayRead(p_avg_, &Pr));
    }
    FEDEM_PETSC(VecRestoreArrayRead(f_prev_, &fp));
    FEDEM_PETSC(VecRestoreArray(v_old_, &vo));
    FEDEM_PETSC(VecRestoreArray(mv_, &mv));
    FEDEM_PETSC(VecRestoreArray(df_, &df));
    FEDEM_PETSC(VecRestoreArray(reaction_, &reac));
    FEDEM_PETSC(VecRestoreArray(residual_, &res));
  }
  if (advance) {
    const double a = 0.5 * c_ * dt_, keep = (1 - a) / (1 + a), push = dt_ / (1 + a);
    for (PetscInt d = 0; d < nd; ++d) {
      if (con[d]) {
        u[d] = pre[d];
        v[d] = 0;
        continue;
      }
      v[d] = keep * v[d] + push * (P[d] - F[d]) / m[d];
      u[d] += dt_ * v[d];
    }
  }
  FEDEM_PETSC(VecRestoreArrayRead(model_.internal_force(), &F));
  FEDEM_PETSC(VecRestoreArrayRead(model_.external_force(), &P));
  FEDEM_PETSC(VecRestoreArrayRead(model_.mass(), &m));
  FEDEM_PETSC(VecRestoreArray(model_.velocity(), &v));
  FEDEM_PETSC(VecRestoreArray(model_.displacement(), &u));
}

namespace {

// 2^-e for the global max |x| of a vector in [2^(e-1), 2^e): scaled entries are below 1 in
// magnitude, so their squares and products are too, and an exact sum of them holds any number of
// dofs below 2^42. 1 for a zero vector.
double inverse_scale(double top) {
  if (!(top > 0)) return 1;
  int e = 0;
  std::frexp(top, &e);
  return std::ldexp(1.0, -e);
}

}  // namespace

double DynamicRelaxation::finish_check(bool adapt, bool averaged) {
  // The norms and the Rayleigh quotient decide when the run stops and how it is damped, so they are
  // exact sums (of squares and products of the owners' values, scaled by powers of two from the
  // global maxima): the same bits at any rank count. Two reductions: the maxima (and whether any
  // rank met a value that cannot be summed), then the five sums.
  adapt = adapt && have_previous_ && p_.damping_mode == DampingMode::adaptive;
  enum { kRes, kReac, kLoad, kV, kDf, kMv, kBad, kTops };
  const PetscInt nd = model_.owned_dofs();
  const PetscScalar *arr[6];
  Vec vecs[6] = {residual_, reaction_, averaged ? p_avg_ : model_.external_force(), v_old_, df_, mv_};
  for (int k = 0; k < 6; ++k) FEDEM_PETSC(VecGetArrayRead(vecs[k], &arr[k]));
  double top[kTops] = {0, 0, 0, 0, 0, 0, model_.summed_out_of_range() ? 1.0 : 0.0};
  const int scanned = adapt ? 6 : 3;  // the damping terms only when they are used
  for (int k = 0; k < scanned; ++k) {
    // Local accumulators (top[] would be stored and reloaded every iteration: it may alias the
    // arrays, as far as the compiler knows); std::max, not std::fmax (a libm call), NaN and inf
    // being caught by the flag.
    const PetscScalar *a = arr[k];
    double m = 0;
    int bad = 0;
    for (PetscInt d = 0; d < nd; ++d) {
      const double x = std::fabs(PetscRealPart(a[d]));
      m = std::max(m, x);
      bad |= !(x <= DBL_MAX);
    }
    top[k] = m;
    if (bad) top[kBad] = 1;
  }
  max_over_ranks(model_.comm(), top, kTops);
  if (top[kBad] > 0) {
    for (int k = 0; k < 6; ++k) FEDEM_PETSC(VecRestoreArrayRead(vecs[k], &arr[k]));
    throw_unsummable();
  }
  double inv[6];
  for (int k = 0; k < 6; ++k) inv[k] = inverse_scale(top[k]);
  enum { kResSq, kReacSq, kLoadSq, kNum, kDen, kSums };
  ExactSum sum[kSums];
  for (PetscInt d = 0; d < nd; ++d) {
    const double r = PetscRealPart(arr[kRes][d]) * inv[kRes], q = PetscRealPart(arr[kReac][d]) * inv[kReac],
                 p = PetscRealPart(arr[kLoad][d]) * inv[kLoad];
    sum[kResSq].add(r * r);
    sum[kReacSq].add(q * q);
    sum[kLoadSq].add(p * p);
  }
  if (adapt)
    for (PetscInt d = 0; d < nd; ++d) {
      const double v = PetscRealPart(arr[kV][d]) * inv[kV];
      sum[kNum].add(v * (PetscRealPart(arr[kDf][d]) * inv[kDf]));
      sum[kDen].add(v * (PetscRealPart(arr[kMv][d]) * inv[kMv]));
    }
  for (int k = 0; k < 6; ++k) FEDEM_PETSC(VecRestoreArrayRead(vecs[k], &arr[k]));
  sum_over_ranks(model_.comm(), sum, kSums);
  const double rn = std::sqrt(to_double(sum[kResSq])) / inv[kRes];
  const double qn = std::sqrt(to_double(sum[kReacSq])) / inv[kReac];
  const double pn = std::sqrt(to_double(sum[kLoadSq])) / inv[kLoad];
  if (adapt) {
    const double num = to_double(sum[kNum]) / (inv[kV] * inv[kDf]);
    const double den = to_double(sum[kDen]) / (inv[kV] * inv[kMv]);
    const double omega2 = num / (dt_ * den);
    if (den > 0 && omega2 > 0 && std::isfinite(omega2)) c_ = 2 * std::sqrt(omega2);
  }
  const double load = std::max(pn, qn);
  return load > 0 ? rn / load : (rn > 0 ? HUGE_VAL : 0.0);
}

void DynamicRelaxation::throw_unsummable() const {
  // Collective. The culprit, by the lowest id over the ranks (the same message everywhere): a node
  // whose load P is not finite or beyond the exact sums' range, else an element whose internal
  // force was, else a node whose internal force is (a diverged state).
  const FeMesh &mesh = model_.mesh();
  const PetscScalar *P, *F;
  FEDEM_PETSC(VecGetArrayRead(model_.external_force(), &P));
  FEDEM_PETSC(VecGetArrayRead(model_.internal_force(), &F));
  double load_node = HUGE_VAL, force_node = HUGE_VAL;  // lowest node ids (exact in double below 2^53)
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    if (!mesh.owned(v)) continue;
    const PetscInt d = mesh.owned_dof(v);
    for (int i = 0; i < 3; ++i) {
      if (!exact_sum_accepts(PetscRealPart(P[d + i])))
        load_node = std::min(load_node, static_cast<double>(mesh.node_id(v)));
      if (!exact_sum_accepts(PetscRealPart(F[d + i])))
        force_node = std::min(force_node, static_cast<double>(mesh.node_id(v)));
    }
  }
  FEDEM_PETSC(VecRestoreArrayRead(model_.internal_force(), &F));
  FEDEM_PETSC(VecRestoreArrayRead(model_.external_force(), &P));
  const double given =
      model_.unsummable_node() >= 0 ? static_cast<double>(model_.unsummable_node()) : HUGE_VAL;
  const double cell =
      model_.unsummable_cell() >= 0 ? static_cast<double>(model_.unsummable_cell()) : HUGE_VAL;
  double ids[3] = {-std::min(load_node, given), -cell, -force_node};
  max_over_ranks(model_.comm(), ids, 3);  // max of -id: the lowest id
  const std::string at = " (FE step " + std::to_string(steps_) + ")";
  if (ids[0] > -HUGE_VAL)
    throw Error("FE node " + std::to_string(static_cast<long long>(-ids[0])) +
                    " has a load that is not finite or beyond 4e12 N" + at +
                    ": check the loads applied to it (point loads, tractions, interface forces, body force)",
                true);
  if (ids[1] > -HUGE_VAL)
    throw Error("FE element " + std::to_string(static_cast<long long>(-ids[1])) +
                    " has an internal force that is not finite or beyond 4e12 N" + at +
                    ": the relaxation diverged (lower -fe_dt_safety, or check -fe_mass_scaling and the "
                    "element's material)",
                true);
  throw Error((ids[2] > -HUGE_VAL ? "FE node " + std::to_string(static_cast<long long>(-ids[2]))
                                  : std::string("an FE node")) +
                  " has an internal force that is not finite or beyond 4e12 N" + at +
                  ": the relaxation diverged (lower -fe_dt_safety, or check -fe_mass_scaling and the loads)",
              true);
}

void DynamicRelaxation::step() {
  model_.compute_internal_force();
  const bool averaged = p_.residual_window > 0;
  if (averaged) accumulate_averages();
  const bool check = steps_ % p_.check_every == 0;
  update(check, true, averaged);
  if (check) last_ratio_ = finish_check(true, averaged);
  ++steps_;
  // The next check estimates the damping from the force change over one step, so the force of
  // the step before it is kept.
  if (steps_ % p_.check_every == 0) {
    FEDEM_PETSC(VecCopy(model_.internal_force(), f_prev_));
    have_previous_ = true;
  }
  model_.refresh_local();
}

double DynamicRelaxation::residual_ratio() {
  model_.compute_internal_force();
  update(true, false, false);
  last_ratio_ = finish_check(false, false);
  return last_ratio_;
}

DrResult DynamicRelaxation::solve(const std::function<void(std::int64_t, double)> &on_check) {
  DrResult r;
  const std::int64_t start = steps_;
  for (;;) {
    step();
    const bool checked = (steps_ - 1) % p_.check_every == 0;
    if (checked && on_check) on_check(steps_, last_ratio_);
    if (checked && last_ratio_ < p_.tolerance) {
      r.converged = true;
      break;
    }
    if (steps_ - start >= p_.max_steps) break;
  }
  r.steps = steps_ - start;
  r.residual_ratio = last_ratio_;
  return r;
}

}  // namespace fedem
