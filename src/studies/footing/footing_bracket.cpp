// The end of a load increment: its row of the curve, the failure rule, the state held after the
// release and after every increment held, and the bracket [held, failed] of the bearing capacity,
// narrowed by going back to the held state and trying half of the failed increment.
//
// The failure rule does not depend on the increment's size (-footing_failure_rule secant): an
// increment from the held state (q0, s0) to q fails when the footing settles within it, still
// moving, by more than k (q - q0) s0 / (q0 - q_seat), k = -footing_failure_compliance: the curve's
// tangent has become more than k times as soft as its secant at the held state (the settlement per
// Pa from the seated footing), or the footing does not stop. Both are properties of the curve at
// q0, not of the loading schedule (an "initial tangent" measured as the first increments' slope
// would be: they include the bedding-in and, on a curve bent from the start, their size). The first
// increment, from the seated footing, has no secant: it, and every increment under
// -footing_failure_rule settlement, fails beyond -footing_failure_settlement x B.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

#include "app/summary.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

namespace {

bool secant_rule(const FootingOptions &f, int held_increments) {
  return f.failure_rule == "secant" && held_increments > 0;
}

}  // namespace

double FootingStudy::secant() const {
  return q_held_ > f_.seat_pressure ? s_held_ / (q_held_ - f_.seat_pressure) : 0.0;
}

double FootingStudy::failure_limit(double target) const {
  if (secant_rule(f_, held_increments_)) return f_.failure_compliance * secant() * (target - q_from());
  return f_.failure_settlement * f_.width;
}

std::string FootingStudy::failure_words(double settled, double target) const {
  char b[256];
  if (secant_rule(f_, held_increments_))
    std::snprintf(b, sizeof b,
                  "the footing settled %.2f mm (%.3f B) without reaching equilibrium, %.3g mm per kPa of the "
                  "increment: more than %.3g times the curve's secant at %.4g kPa, %.3g mm per kPa",
                  1e3 * settled, settled / f_.width, 1e6 * settled / (target - q_from()),
                  f_.failure_compliance, 1e-3 * q_held_, 1e6 * secant());
  else
    std::snprintf(b, sizeof b, "the footing settled %.2f mm (%.3f B) without reaching equilibrium",
                  1e3 * settled, settled / f_.width);
  return b;
}

void FootingStudy::hold_state() {
  if (fe_bodies_)
    held_.capture(dem_, &fe_bodies_->model(), &fe_bodies_->relaxation(), &fe_bodies_->coupling());
  else
    held_.capture(dem_, nullptr, nullptr, nullptr);
}

void FootingStudy::restore_held() {
  if (fe_bodies_)
    held_.restore(dem_, &fe_bodies_->model(), &fe_bodies_->relaxation(), &fe_bodies_->coupling());
  else
    held_.restore(dem_, nullptr, nullptr, nullptr);
}

void FootingStudy::go_back(StudyRun &run) {
  restore_held();
  ++go_backs_;
}

bool FootingStudy::increment_finished(StudyRun &run, int index, FootingStage &fs, StageStatus status) {
  const double s = settlement(), q = fs.target(), q0 = q_from();
  const bool done = status == StageStatus::done;
  // The step of the state it started from: the held state's (the seated footing's for the first).
  const std::int64_t start = held_.empty() ? dem_.step_count() - run.stage_steps() : held_.step();
  const double row[kCurveWidth] = {q,
                                   fs.sigma(),
                                   s,
                                   done ? 1.0 : 0.0,
                                   static_cast<double>(run.stage_steps()),
                                   fs.watch().unbalanced(),
                                   fs.watch().fe_residual(),
                                   run.stage_wall_seconds(),
                                   static_cast<double>(index - pack_stages_),
                                   fs.speed(),
                                   static_cast<double>(dem_.step_count()),
                                   static_cast<double>(start),
                                   fs.mechanism(),
                                   fs.sheet_speed(),
                                   fs.sigma_mean(),
                                   static_cast<double>(fs.rejected())};
  curve_.insert(curve_.end(), row, row + kCurveWidth);
  run.snapshot();
  if (done) {
    const double ds = s - fs.start_settlement();
    const bool first = held_increments_ == 0;
    ++held_increments_;
    q_held_ = q;
    s_held_ = s;
    record_profiles(run, q);
    // The first increment also beds the footing into the loose grains of the surface: its
    // settlement is no sign of failure, and halving on it would halve every increment after.
    if (!first && ds > f_.refine_settlement * f_.width) dq_ = std::max(0.5 * dq_, f_.min_increment);
    finished_ = s >= f_.max_settlement * f_.width || q >= f_.max_pressure;
    if (q_failed_ > 0) {  // inside the bracket: its middle next, unless it is narrow enough
      finished_ = finished_ || q_failed_ - q <= f_.resolution;
      q_next_ = q + 0.5 * (q_failed_ - q);
    } else {
      q_next_ = q + dq_;
      if (q < f_.field_pressure && q_next_ > f_.field_pressure) q_next_ = f_.field_pressure;
      // The last increment ends on the cap: no pressure beyond -footing_max_pressure is applied.
      q_next_ = std::min(q_next_, f_.max_pressure);
    }
    if (!finished_) hold_state();
  } else {
    failed_ = true;
    q_failed_ = q_failed_ > 0 ? std::min(q_failed_, q) : q;
    if (run.rank() == 0) std::printf("[footing] %s\n", fs.failure().c_str());
    const bool wide = q_failed_ - q0 > f_.resolution;
    if (f_.resolution > 0 && wide && !held_.empty()) {
      go_back(run);
      q_next_ = q0 + 0.5 * (q_failed_ - q0);
      if (run.rank() == 0)
        std::printf(
            "[footing] back to the state held at %.4g kPa (step %lld); bracket [%.4g, %.4g] kPa, next %.4g "
            "kPa\n",
            1e-3 * q0, static_cast<long long>(held_.step()), 1e-3 * q_held_, 1e-3 * q_failed_,
            1e-3 * q_next_);
    } else {
      finished_ = true;
      if (f_.resolution > 0 && wide && run.rank() == 0)
        std::printf(
            "[footing] no state held to go back to (resumed from a checkpoint without one): the "
            "bracket stays [%.4g, %.4g] kPa\n",
            1e-3 * q_held_, 1e-3 * q_failed_);
    }
  }
  write_curves(run);
  return !finished_ || tail_wanted();
}

void FootingStudy::report_bracket() {
  summary_.set("bearing_capacity_kPa", 1e-3 * q_held_);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  summary_.set("bearing_capacity_bracket_kPa",
               std::vector<double>{1e-3 * q_held_, q_failed_ > 0 ? 1e-3 * q_failed_ : nan});
  summary_.set("bearing_capacity_resolved",
               q_failed_ > 0 && q_failed_ - q_held_ <= f_.resolution * (1 + 1e-12));
  summary_.set("go_backs", go_backs_);
  char b[640];
  if (f_.failure_rule == "secant")
    std::snprintf(
        b, sizeof b,
        "the largest pressure held in equilibrium under load control (servo-held increments, %lld checks "
        "in a row at rest); an increment fails when the footing settles on by more than %g times the "
        "curve's secant (settlement per kPa from the seated footing to the state held) per kPa of the "
        "increment (the first increment: %g B), or not within %lld steps; a failed increment goes back "
        "to the last state held and tries half of it, until the bracket [held, failed] is no wider "
        "than %g kPa",
        f_.hold_checks, f_.failure_compliance, f_.failure_settlement,
        static_cast<long long>(f_.rule.max_steps), 1e-3 * f_.resolution);
  else
    std::snprintf(
        b, sizeof b,
        "the largest pressure held in equilibrium under load control (servo-held increments, %lld checks "
        "in a row at rest); an increment fails when the footing settles on by more than %g B within "
        "it, or not within %lld steps; a failed increment goes back to the last state held and tries "
        "half of it, until the bracket [held, failed] is no wider than %g kPa",
        f_.hold_checks, f_.failure_settlement, static_cast<long long>(f_.rule.max_steps),
        1e-3 * f_.resolution);
  summary_.set("bearing_capacity_definition", std::string(b));
}

}  // namespace fedem::footing
