// The settlement-controlled tail: once the load control has ended (the bearing capacity bracketed,
// or a limit reached), the footing goes back to the last state held and is pushed down at a
// constant speed (-footing_tail_speed) to -footing_tail_settlement x B, the base's pressure sampled
// every kSampleEvery steps and averaged over each row's -footing_tail_record_every steps
// (load_settlement_tail.csv). Under load control the curve ends where the servo can no longer hold
// a pressure; a plate test in the laboratory is driven by the settlement and reads the pressure the
// soil offers at each settlement beyond that, which is what the tail records: the pressure at
// s/B = 0.1 and 0.15 is read from it when the held curve ends short of them.
//
// The speed is a loading rate: the tail is quasi-static only if halving it does not move its
// pressures (the README's convergence table says by how much it does).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

namespace {

constexpr std::int64_t kSampleEvery = 10;  // DE steps between samples of the base's load

}  // namespace

bool FootingStudy::tail_wanted() const {
  return f_.tail_settlement > 0 && !tail_done_ && footing_ >= 0 && s_held_ < tail_target();
}

void FootingStudy::start_tail(StudyRun &run) {
  // The last increment failed (the footing settling on): back to the state held before it.
  const bool failed_last = curve_.size() >= kCurveWidth && curve_[curve_.size() - kCurveWidth + 3] != 1.0;
  if (failed_last && !held_.empty()) restore_held();
  BodyMotion m;
  m.kind = MotionKind::prescribed;
  m.velocity = {0, 0, -f_.tail_speed};
  dem_.set_body_motion(footing_, m);
  if (run.rank() == 0)
    std::printf(
        "[footing] tail: from the state held at %.4g kPa (s = %.3f mm%s), the footing pushed down at "
        "%.3g mm/s to s = %.3f mm (%.3g B)\n",
        1e-3 * q_held_, 1e3 * settlement(), failed_last && !held_.empty() ? ", gone back to" : "",
        1e3 * f_.tail_speed, 1e3 * tail_target(), f_.tail_settlement);
}

void FootingStudy::add_tail_row(StudyRun &run, const double (&row)[kTailWidth]) {
  tail_.insert(tail_.end(), row, row + kTailWidth);
  write_tail(run);
}

void FootingStudy::report_tail() {
  if (f_.tail_settlement <= 0) return;
  double peak = 0, s_end = s_held_;
  for (std::size_t k = 0; k + kTailWidth <= tail_.size(); k += kTailWidth) {
    peak = std::max(peak, tail_[k + 1]);
    s_end = tail_[k];
  }
  summary_.set("tail_rows", static_cast<std::int64_t>(tail_.size() / kTailWidth));
  summary_.set("tail_speed_m_per_s", f_.tail_speed);
  summary_.set("tail_settlement_reached_over_B", s_end / f_.width);
  summary_.set("tail_peak_pressure_kPa", 1e-3 * peak);
}

void FootingTail::begin(StudyRun &run) {
  study_.start_tail(run);
}

StageStatus FootingTail::after_step(StudyRun &run) {
  const FootingOptions &f = study_.f();
  const std::int64_t steps = run.stage_steps();
  const bool record = steps % f.tail_record_every == 0;
  if (steps % kSampleEvery != 0 && !record) return StageStatus::running;
  DemSystem &dem = run.dem();
  const BodyLoad load = dem.body_load(study_.footing(), true);  // the base's
  q_last_ = load.force.z / study_.area();                       // the grains push the base up
  q_sum_ += q_last_;
  ++samples_;
  if (!record) return StageStatus::running;
  const double s = study_.settlement();
  q_mean_ = q_sum_ / static_cast<double>(samples_);
  const double row[kTailWidth] = {s, q_mean_, q_last_, static_cast<double>(dem.step_count()),
                                  study_.mechanism_unbalanced()};
  study_.add_tail_row(run, row);
  q_sum_ = 0;
  samples_ = 0;
  remaining_steps_ = (study_.tail_target() - s) / (f.tail_speed * dem.dt());
  if (s < study_.tail_target()) return StageStatus::running;
  study_.end_tail();
  return StageStatus::done;
}

std::string FootingTail::progress(StudyRun &run) {
  char b[160];
  std::snprintf(b, sizeof b, "s = %.3f mm of %.3f, pressure %.4g kPa (the last row's mean)",
                1e3 * study_.settlement(), 1e3 * study_.tail_target(), 1e-3 * q_mean_);
  return b;
}

double FootingTail::eta_seconds(double steps_per_second) const {
  return remaining_steps_ >= 0 && steps_per_second > 0 ? remaining_steps_ / steps_per_second : -1;
}

void FootingTail::save(SavedState &s) const {
  s.scalars["q_sum"] = q_sum_;
  s.scalars["q_last"] = q_last_;
  s.scalars["q_mean"] = q_mean_;
  s.scalars["samples"] = static_cast<double>(samples_);
  s.scalars["remaining_steps"] = remaining_steps_;
}

void FootingTail::load(const SavedState &s) {
  q_sum_ = s.get("q_sum");
  q_last_ = s.get("q_last");
  q_mean_ = s.get("q_mean");
  samples_ = static_cast<std::int64_t>(s.get("samples"));
  remaining_steps_ = s.get("remaining_steps", -1);
}

}  // namespace fedem::footing
