// The footing's results in summary.json, and the closing line.
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>

#include "app/summary.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

namespace {

// The settlement ratios of summary.json's pressure_at_s_over_B_kPa.
constexpr double kRatios[] = {0.02, 0.05, 0.1, 0.15};
constexpr const char *kRatioKeys[] = {"0.02", "0.05", "0.1", "0.15"};

}  // namespace

// q at s/B = ratio on the load-settlement curve: linear between the held states (the rows held,
// in their order, after the seated footing at s = 0 and the seating pressure), then on from the
// last held state along the settlement-controlled tail's rows (their window means); NaN (JSON
// null) beyond the last point. tools/footing_compare.py interpolates the same way.
double FootingStudy::pressure_at(double ratio) const {
  double s0 = 0, q0 = f_.seat_pressure;
  for (std::size_t k = 0; k + kCurveWidth <= curve_.size(); k += kCurveWidth) {
    const double *r = &curve_[k];
    if (r[3] != 1.0) continue;
    const double s1 = r[2] / f_.width, q1 = r[0];
    if (s0 <= ratio && ratio <= s1) return s1 == s0 ? q0 : q0 + (q1 - q0) * (ratio - s0) / (s1 - s0);
    s0 = s1, q0 = q1;
  }
  for (std::size_t k = 0; k + kTailWidth <= tail_.size(); k += kTailWidth) {
    const double s1 = tail_[k] / f_.width, q1 = tail_[k + 1];
    if (s0 <= ratio && ratio <= s1) return s1 == s0 ? q0 : q0 + (q1 - q0) * (ratio - s0) / (s1 - s0);
    s0 = s1, q0 = q1;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void FootingStudy::finish(StudyRun &run) {
  // The curves once more: a run resumed inside the tail has written none of its own.
  write_curves(run);
  const DemCounts c = dem_.counts();
  summary_.set("study", "footing");
  report_bracket();
  summary_.set("failure_reached", failed_);
  JsonObject at;
  for (std::size_t k = 0; k < std::size(kRatios); ++k) at.set(kRatioKeys[k], 1e-3 * pressure_at(kRatios[k]));
  summary_.set("pressure_at_s_over_B_kPa", at);
  report_k0();
  report_tail();
  summary_.set("footing_width_m", f_.width);
  summary_.set("footing_center_x_m", center_x_);
  summary_.set("footing_area_m2", area());
  summary_.set("final_settlement_mm", footing_ >= 0 ? 1e3 * settlement() : 0.0);
  summary_.set("increments", static_cast<std::int64_t>(curve_.size() / kCurveWidth));
  summary_.set("particles", c.particles);
  summary_.set("contacts", c.contacts);
  summary_.set("geogrid_sheets", static_cast<std::int64_t>(fe_.grid_layers));
  if (fe_bodies_) {
    summary_.set("fe_cells", static_cast<std::int64_t>(fe_bodies_->mesh().global_cells()));
    summary_.set("facets_held", fe_bodies_->coupling().held_facets_total());
    summary_.set("fe_mass_scale", fe_bodies_->model().mass_scale());
    summary_.set("fe_interval", static_cast<std::int64_t>(fe_bodies_->coupling().substeps()));
    for (const PhaseTimer *t : fe_bodies_->coupling().timers()) summary_.phase(t->name(), t->seconds(), true);
  }
  summary_.set("dt", dem_.dt());
  // For tuning -dem_skin: this run's rebuilds (since the start or the restart; the packing
  // stages' too when the run makes its packing).
  summary_.set("neighbor_rebuilds", dem_.rebuild_count() - rebuilds_at_start_);
  summary_.set("packing_file", pack_path_);
  // The sheets' fields at -footing_field_pressure: the file of that increment's row (held), named by
  // its step; found from the curve, so a resumed run names it too.
  for (std::size_t k = 0; fe_.grid_layers > 0 && k + kCurveWidth <= curve_.size(); k += kCurveWidth) {
    const double *r = &curve_[k];
    if (r[3] != 1.0 || std::fabs(r[0] - f_.field_pressure) >= 1e-6 * f_.field_pressure) continue;
    char name[64];
    std::snprintf(name, sizeof name, "geogrid_%09lld.h5", static_cast<long long>(r[10]));
    summary_.set("geogrid_fields_at_field_pressure", std::string(name));
  }
  if (run.rank() == 0) {
    if (failed_)
      std::printf(
          "[footing] done: bearing capacity %.4g kPa, bracket [%.4g, %.4g] kPa (held, failed; %lld "
          "go-back(s))\n",
          1e-3 * q_held_, 1e-3 * q_held_, 1e-3 * q_failed_, static_cast<long long>(go_backs_));
    else
      std::printf("[footing] done: no failure up to %.4g kPa and s = %.2f mm (the limits)\n", 1e-3 * q_held_,
                  footing_ >= 0 ? 1e3 * settlement() : 0.0);
  }
}

}  // namespace fedem::footing
