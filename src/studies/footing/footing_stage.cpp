// The footing's stages: the release (the footing seated at -footing_seat_pressure) and each load
// increment, held until both domains are at rest under the target pressure, or failed.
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
}

StageStatus FootingStage::after_step(StudyRun &run) {
  const std::int64_t steps = run.stage_steps();
  if (!watch_.due(steps)) return StageStatus::running;
  DemSystem &dem = run.dem();
  const FootingOptions &f = study_.f();
  const BodyLoad load = dem.body_load(study_.footing(), true);  // the base's
  sigma_ = dem.body(study_.footing()).servo_pressure(load);
  const double s = study_.settlement();
  speed_ = std::fabs(s - s_check_) / (static_cast<double>(watch_.rule().check_every) * dem.dt());
  s_check_ = s;
  const bool equilibrium = watch_.met(run);
  const double scale = std::max(target_, f.increment);
  const bool held = std::fabs(sigma_ - target_) <= f.pressure_tolerance * scale;
  if (equilibrium && held && speed_ < f.rest_speed) return StageStatus::done;
  if (!release_ && s - s_start_ > failure_limit_) {
    failure_ = label() + ": " + study_.failure_words(s - s_start_, target_) + ": the soil has failed";
    return StageStatus::failed;
  }
  if (watch_.capped(steps)) {
    // Every measure with its tolerance: the one not met is the one to look at (the FE residual
    // too, which the equilibrium needs as much as the DE ratio).
    char b[512];
    std::snprintf(
        b, sizeof b,
        "%s: no equilibrium within %lld steps (%s, footing at %.2e m/s (rest %.1e), pressure %.4g kPa "
        "(target %.4g))%s",
        label().c_str(), static_cast<long long>(watch_.rule().max_steps), watch_.progress().c_str(), speed_,
        f.rest_speed, 1e-3 * sigma_, 1e-3 * target_,
        release_ ? ": raise -footing_max_steps or the tolerances" : "");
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
  char b[200];
  std::snprintf(b, sizeof b, "pressure %.4g kPa (target %.4g), s = %.3f mm, footing %.1e m/s, ",
                1e-3 * sigma_, 1e-3 * target_, 1e3 * study_.settlement(), speed_);
  return b + watch_.progress();
}

void FootingStage::save(SavedState &s) const {
  s.scalars["s_start"] = s_start_;
  s.scalars["s_check"] = s_check_;
  s.scalars["sigma"] = sigma_;
  s.scalars["speed"] = speed_;
}

void FootingStage::load(const SavedState &s) {
  s_start_ = s.get("s_start");
  s_check_ = s.get("s_check");
  sigma_ = s.get("sigma");
  speed_ = s.get("speed");
  failure_limit_ = study_.failure_limit(target_);
}

}  // namespace fedem::footing
