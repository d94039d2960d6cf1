#include "fem/dynamic_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  for (Vec *w : {&f_prev_, &residual_, &reaction_, &df_, &mv_, &v_old_}) *w = model_.create_global_vec();
  p_.check_every = std::max(1, p_.check_every);
}

DynamicRelaxation::~DynamicRelaxation() {
  for (Vec *w : {&f_prev_, &residual_, &reaction_, &df_, &mv_, &v_old_}) VecDestroy(w);
}

void DynamicRelaxation::setup(double dt_target) {
  model_.set_mass_scale(1);
  eig_ = estimate_lambda_max(model_, p_.lanczos_iterations);
  const double lambda = eig_.lanczos;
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
}

void DynamicRelaxation::update(bool check, bool advance) {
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
    for (PetscInt d = 0; d < nd; ++d) {
      const bool fixed = con[d];
      res[d] = fixed ? 0.0 : P[d] - F[d];
      reac[d] = fixed ? F[d] - P[d] : 0.0;
      df[d] = fixed || !have_previous_ ? 0.0 : F[d] - fp[d];
      vo[d] = v[d];
      mv[d] = m[d] * v[d];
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

double DynamicRelaxation::finish_check(bool adapt) {
  // One global reduction for all five numbers (PETSc's split-phase reductions are merged).
  PetscReal rn = 0, qn = 0, pn = 0;
  PetscScalar num = 0, den = 0;
  adapt = adapt && have_previous_ && p_.damping_mode == DampingMode::adaptive;
  FEDEM_PETSC(VecNormBegin(residual_, NORM_2, &rn));
  FEDEM_PETSC(VecNormBegin(reaction_, NORM_2, &qn));
  FEDEM_PETSC(VecNormBegin(model_.external_force(), NORM_2, &pn));
  if (adapt) {
    FEDEM_PETSC(VecDotBegin(v_old_, df_, &num));
    FEDEM_PETSC(VecDotBegin(v_old_, mv_, &den));
  }
  FEDEM_PETSC(VecNormEnd(residual_, NORM_2, &rn));
  FEDEM_PETSC(VecNormEnd(reaction_, NORM_2, &qn));
  FEDEM_PETSC(VecNormEnd(model_.external_force(), NORM_2, &pn));
  if (adapt) {
    FEDEM_PETSC(VecDotEnd(v_old_, df_, &num));
    FEDEM_PETSC(VecDotEnd(v_old_, mv_, &den));
    const double omega2 = PetscRealPart(num) / (dt_ * PetscRealPart(den));
    if (PetscRealPart(den) > 0 && omega2 > 0 && std::isfinite(omega2)) c_ = 2 * std::sqrt(omega2);
  }
  const double load = std::max(static_cast<double>(pn), static_cast<double>(qn));
  return load > 0 ? rn / load : (rn > 0 ? HUGE_VAL : 0.0);
}

void DynamicRelaxation::step() {
  model_.compute_internal_force();
  const bool check = steps_ % p_.check_every == 0;
  update(check, true);
  if (check) last_ratio_ = finish_check(true);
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
  update(true, false);
  last_ratio_ = finish_check(false);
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
