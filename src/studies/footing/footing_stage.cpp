// The footing's stages: the release (the footing seated at -footing_seat_pressure) and each load
// increment, held until both domains are at rest under the target pressure, or failed.
//
// Held means -footing_hold_checks checks in a row (every -footing_check_every steps) pass, each on
//   - the DE unbalanced-force ratio over all particles (EquilibriumWatch) and over the mechanism's,
//     those within -footing_mechanism_radius B of the base's centre line (DemSystem::
//     unbalanced_force_ratio_near), both below -footing_tolerance;
//   - the servo's pressure averaged over the check window, within -footing_pressure_tolerance of the
//     target;
//   - the footing's speed over the window, below -footing_rest_speed;
//   - each sheet's speed, the rate of its largest sag over the window, below
//     -footing_sheet_rest_speed (a speed of the soil's pace, whatever the FE mass scale), and the
//     FE residual ratio when -footing_fe_tolerance asks for it.
// One check that passes proves little: a footing that stalls for a window and then creeps on is
// not at rest. A passing streak broken by a failing check is counted (rejected_holds).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mpi/error.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

FootingStage::FootingStage(FootingStudy &study, std::string label, double target, bool release)
    : Stage(std::move(label)), study_(study), target_(target), release_(release), watch_(study.f().rule) {}

void FootingStage::begin(StudyRun &run) {
  if (release_) {
    study_.release_sheets(run);
    study_.place_footing(run);
  }
  run.dem().set_body_motion(study_.footing(), study_.servo(target_));
  s_start_ = s_check_ = study_.settlement();
  failure_limit_ = study_.failure_limit(target_);
  study_.sheet_sags(sags_);
}

StageStatus FootingStage::after_step(StudyRun &run) {
  DemSystem &dem = run.dem();
  // The servo's pressure of this step (the same on every rank, no reduction), for the window's mean.
  sigma_sum_ += dem.body(study_.footing()).servo_sigma;
  ++sigma_steps_;
  const std::int64_t steps = run.stage_steps();
  if (!watch_.due(steps)) return StageStatus::running;
  const FootingOptions &f = study_.f();
  const BodyLoad load = dem.body_load(study_.footing(), true);  // the base's
  sigma_ = dem.body(study_.footing()).servo_pressure(load);
  sigma_mean_ = sigma_sum_ / static_cast<double>(std::max<std::int64_t>(sigma_steps_, 1));
  sigma_sum_ = 0;
  sigma_steps_ = 0;
  const double window = static_cast<double>(watch_.rule().check_every) * dem.dt();
  const double s = study_.settlement();
  speed_ = std::fabs(s - s_check_) / window;
  s_check_ = s;
  const bool equilibrium = watch_.met(run);
  mechanism_ = study_.mechanism_unbalanced();
  sheet_speed_ = study_.sheet_speed(sags_, window);
  const double scale = std::max(target_, f.increment);
  const bool held = std::fabs(sigma_mean_ - target_) <= f.pressure_tolerance * scale;
  const bool pass = equilibrium && mechanism_ < f.rule.unbalanced && held && speed_ < f.rest_speed &&
                    sheet_speed_ < f.sheet_rest_speed;
  if (pass) {
    ++streak_;
  } else {
    if (streak_ > 0 && run.rank() == 0)
      std::printf(
          "[footing] %s: %lld check(s) in a row passed, the one at +%lld steps not (footing %.2e m/s, "
          "sheets %.2e m/s, mechanism %.2e, unbalanced %.2e, pressure %.4g kPa): not at rest at "
          "s = %.4f mm\n",
          label().c_str(), static_cast<long long>(streak_), static_cast<long long>(steps), speed_,
          sheet_speed_, mechanism_, watch_.unbalanced(), 1e-3 * sigma_mean_, 1e3 * s);
    rejected_ += streak_ > 0;
    streak_ = 0;
  }
  if (streak_ >= f.hold_checks) return StageStatus::done;
  if (!release_ && s - s_start_ > failure_limit_) {
    failure_ = label() + ": " + study_.failure_words(s - s_start_, target_) + ": the soil has failed";
    return StageStatus::failed;
  }
  if (watch_.capped(steps)) {
    // Every measure with its tolerance: the one not met is the one to look at (the FE residual
    // too, which the equilibrium needs as much as the DE ratio).
    char b[640];
    std::snprintf(
        b, sizeof b,
        "%s: no equilibrium within %lld steps (%s, mechanism %.2e, footing at %.2e m/s (rest %.1e), "
        "sheets at %.2e m/s (rest %.1e), pressure %.4g kPa over the window (target %.4g))%s",
        label().c_str(), static_cast<long long>(watch_.rule().max_steps), watch_.progress().c_str(),
        mechanism_, speed_, f.rest_speed, sheet_speed_, f.sheet_rest_speed, 1e-3 * sigma_mean_,
        1e-3 * target_, release_ ? ": raise -footing_max_steps or the tolerances" : "");
    failure_ = b;
    return StageStatus::failed;
  }
  return StageStatus::running;
}

void FootingStage::end(StudyRun &run, StageStatus status) {
  if (release_ && status == StageStatus::failed)
    throw Error("the footing could not be seated: " + failure_, true);
}

std::string FootingStage::progress(StudyRun &run) {
  char b[280];
  std::snprintf(b, sizeof b,
                "pressure %.4g kPa (target %.4g), s = %.3f mm, footing %.1e m/s, sheets %.1e m/s, mechanism "
                "%.2e, checks passed %lld of %lld, ",
                1e-3 * sigma_mean_, 1e-3 * target_, 1e3 * study_.settlement(), speed_, sheet_speed_,
                mechanism_, static_cast<long long>(streak_), study_.f().hold_checks);
  return b + watch_.progress();
}

void FootingStage::save(SavedState &s) const {
  s.scalars["s_start"] = s_start_;
  s.scalars["s_check"] = s_check_;
  s.scalars["sigma"] = sigma_;
  s.scalars["speed"] = speed_;
  s.scalars["sigma_sum"] = sigma_sum_;
  s.scalars["sigma_steps"] = static_cast<double>(sigma_steps_);
  s.scalars["sigma_mean"] = sigma_mean_;
  s.scalars["mechanism"] = mechanism_;
  s.scalars["sheet_speed"] = sheet_speed_;
  s.scalars["streak"] = static_cast<double>(streak_);
  s.scalars["rejected"] = static_cast<double>(rejected_);
  s.series["sags"] = sags_;
}

void FootingStage::load(const SavedState &s) {
  s_start_ = s.get("s_start");
  s_check_ = s.get("s_check");
  sigma_ = s.get("sigma");
  speed_ = s.get("speed");
  sigma_sum_ = s.get("sigma_sum");
  sigma_steps_ = static_cast<std::int64_t>(s.get("sigma_steps"));
  sigma_mean_ = s.get("sigma_mean");
  mechanism_ = s.get("mechanism");
  sheet_speed_ = s.get("sheet_speed");
  streak_ = static_cast<std::int64_t>(s.get("streak"));
  rejected_ = static_cast<std::int64_t>(s.get("rejected"));
  sags_ = s.list("sags");
  failure_limit_ = study_.failure_limit(target_);
}

}  // namespace fedem::footing
