// Explicit dynamic relaxation (Eq. 1): M a + c M v + f_int(u) = P, lumped M, mass-proportional
// damping c (1/s), central differences:
//   v(n+1/2) = [(1 - c dt/2) v(n-1/2) + dt M^-1 (P - f_int(u_n))] / (1 + c dt/2),
//   u(n+1)   = u_n + dt v(n+1/2),
// constrained dofs held at their prescribed values. Stable for dt <= 2/sqrt(lambda_max(M^-1 K))
// whatever c is; the step is the Lanczos estimate times a safety factor when that estimate has
// converged (stable_step.hpp), otherwise the Gershgorin bound times it (said on stdout).
//
// Damping: `fixed` uses the given c; `adaptive` (Underwood's scheme, [ours] as default) sets
// c = 2 omega with omega^2 the Rayleigh quotient of the current motion,
//   omega^2 = v.(f_int(u_n) - f_int(u_n-1)) / (dt v.M v),
// i.e. critical damping of the mode the structure is moving in, updated every check.
// Mass scaling (fictitious masses; docs/model.md section 2): `none`; `factor` (M times a given number);
// `auto`: the smallest factor >= 1 that makes a requested dt (n DE steps, dt_FE = n dt_DE) stable.
// Convergence: |P - f_int| on the free dofs over the applied load, max(|P|, |reactions|). With a
// residual window W > 0, of the loads and internal forces averaged over about the last W steps
// (exponentially, weight 1/W; the first W steps a plain mean): under loads that fluctuate from
// step to step (grains rattling on a coupled sheet) the instantaneous ratio has a floor set by the
// fluctuation, the averaged one says whether the mean state is in equilibrium. The reactions of
// the checks are then those of the averaged forces too.
//
// Rank-count independence (a run gives the same bits at any np, so a checkpoint can be resumed on
// another rank count): the forces are FeModel's exact sums, the update is per dof on its owner,
// the norms and the Rayleigh quotient of a check are exact sums, and dt, the mass scale and the
// initial damping derive from the 30-bit-rounded Lanczos estimate (stable_step.hpp) by per-rank
// arithmetic on equal inputs. A check throws a collective Error if a force could not be summed
// (not finite, or beyond 4e12 N), naming the node whose load it was, or the element (or node)
// whose internal force diverged.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "fem/fe_model.hpp"
#include "fem/stable_step.hpp"

namespace fedem {

enum class MassScaling { none, factor, automatic };
enum class DampingMode { adaptive, fixed };

struct DrParams {
  double dt = 0;           // s; 0: dt_safety * 2/sqrt(lambda_max)
  double dt_safety = 0.8;  // -
  MassScaling mass_scaling = MassScaling::none;
  double mass_factor = 1;  // for MassScaling::factor (-)
  DampingMode damping_mode = DampingMode::adaptive;
  double damping = 0;       // c for DampingMode::fixed (1/s)
  double tolerance = 1e-6;  // residual / applied load (-)
  std::int64_t max_steps = 1000000;
  int check_every = 10;             // steps between residual checks and damping updates
  int residual_window = 0;          // steps the residual's forces are averaged over; 0: none
  int lanczos_iterations = 200;     // most Lanczos iterations of the lambda_max estimate
  double lanczos_tolerance = 1e-3;  // its residual bound over the estimate, to accept it (-)
};

struct DrResult {
  bool converged = false;
  std::int64_t steps = 0;
  double residual_ratio = 0;
};

class DynamicRelaxation {
 public:
  DynamicRelaxation(FeModel &model, const DrParams &params);
  ~DynamicRelaxation();
  DynamicRelaxation(const DynamicRelaxation &) = delete;
  DynamicRelaxation &operator=(const DynamicRelaxation &) = delete;

  // Collective. Estimates lambda_max with the physical masses, scales the masses, fixes dt.
  // dt_target (s) is the step the caller needs (e.g. n dt_DE); 0 means params.dt, and if that is
  // 0 too, the stable step. Throws a collective Error if the step cannot be stable. Call again
  // after a deactivation or a change of constraints.
  void setup(double dt_target = 0);
  // Collective: one step (internal force at u_n, update to u_n+1, local refresh).
  void step();
  // Collective: steps until the residual ratio is below the tolerance or max_steps; `on_check`
  // (if given) sees the step count and residual ratio at every check, on every rank.
  DrResult solve(const std::function<void(std::int64_t, double)> &on_check = {});
  // Collective: residual ratio of the current state (computes the internal force; never averaged).
  double residual_ratio();

  double dt() const { return dt_; }
  double damping() const { return c_; }
  double dt_stable() const { return dt_stable_; }               // with the scaled masses (s)
  const EigenEstimate &eigen_unscaled() const { return eig_; }  // physical masses (1/s^2)
  std::int64_t steps() const { return steps_; }
  double last_residual_ratio() const { return last_ratio_; }
  PhaseTimer &update_timer() { return update_timer_; }

  // What a checkpoint holds to resume the relaxation bitwise: the step count (it fixes the check
  // schedule), the damping estimate, the last residual ratio, and whether previous_force() holds
  // the internal force of the step before the next check (its Rayleigh quotient needs it).
  // With a residual window, also the steps averaged so far (capped at the window) and the two
  // averages, average_load() and average_internal_force().
  struct State {
    std::int64_t steps = 0;
    double damping = 0, last_ratio = 1;
    bool have_previous = false;
    std::int64_t averaged = 0;
  };
  State state() const { return {steps_, c_, last_ratio_, have_previous_, averaged_}; }
  // After setup(): the setup's dt and mass scale stay, the rest is the checkpoint's.
  void restore(const State &s) {
    steps_ = s.steps;
    c_ = s.damping;
    last_ratio_ = s.last_ratio;
    have_previous_ = s.have_previous;
    averaged_ = s.averaged;
  }
  Vec previous_force() const { return f_prev_; }  // the owned dofs, laid out as the displacement
  Vec average_load() const { return p_avg_; }     // the same layout
  Vec average_internal_force() const { return f_avg_; }

 private:
  // The fused loop over the owned dofs: residual and damping terms (check), central-difference
  // update (advance).
  void update(bool check, bool advance, bool averaged);
  double finish_check(bool adapt, bool averaged);
  void accumulate_averages();
  [[noreturn]] void throw_unsummable() const;

  FeModel &model_;
  DrParams p_;
  EigenEstimate eig_;
  double dt_ = 0, dt_stable_ = 0, c_ = 0, last_ratio_ = 1;
  std::int64_t steps_ = 0, averaged_ = 0;
  bool have_previous_ = false;
  Vec f_prev_ = nullptr, residual_ = nullptr, reaction_ = nullptr, df_ = nullptr, mv_ = nullptr,
      v_old_ = nullptr, p_avg_ = nullptr, f_avg_ = nullptr;
  PhaseTimer update_timer_{"FE update"};
};

MassScaling parse_mass_scaling(const std::string &s);
DampingMode parse_damping_mode(const std::string &s);

}  // namespace fedem
