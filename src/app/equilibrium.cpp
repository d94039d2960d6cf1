#include "app/equilibrium.hpp"

#include <cmath>
#include <cstdio>

#include "app/study_run.hpp"
#include "coupling/coupling.hpp"
#include "fem/dynamic_relaxation.hpp"

namespace fedem {

bool EquilibriumWatch::met(StudyRun &run) {
  unbalanced_ = run.dem().unbalanced_force_ratio();
  fe_residual_ = run.relaxation() != nullptr ? run.relaxation()->last_residual_ratio() : -1.0;
  if (std::isfinite(unbalanced_) && unbalanced_ > 0) {
    trend_.emplace_back(static_cast<double>(run.stage_steps()), std::log10(unbalanced_));
    if (trend_.size() > 8) trend_.pop_front();
  }
  const bool fe_ok =
      rule_.fe_residual <= 0 || run.relaxation() == nullptr || fe_residual_ < rule_.fe_residual;
  return run.stage_steps() >= rule_.min_steps && unbalanced_ < rule_.unbalanced && fe_ok;
}

std::string EquilibriumWatch::progress() const {
  char text[160];
  if (unbalanced_ < 0) return "unbalanced -";
  if (!std::isfinite(unbalanced_))
    std::snprintf(text, sizeof text, "unbalanced - (no contacts yet; tol %.1e)", rule_.unbalanced);
  else
    std::snprintf(text, sizeof text, "unbalanced %.2e (tol %.1e)", unbalanced_, rule_.unbalanced);
  std::string s = text;
  if (rule_.fe_residual > 0 && fe_residual_ >= 0) {
    std::snprintf(text, sizeof text, ", FE residual %.2e (tol %.1e)", fe_residual_, rule_.fe_residual);
    s += text;
  }
  return s;
}

double EquilibriumWatch::eta_seconds(double steps_per_second) const {
  if (trend_.size() < 3 || !(steps_per_second > 0)) return -1;
  // Least-squares slope of log10(ratio) against the step.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto &[x, y] : trend_) sx += x, sy += y, sxx += x * x, sxy += x * y;
  const double n = static_cast<double>(trend_.size());
  const double den = n * sxx - sx * sx;
  if (!(den > 0)) return -1;
  const double slope = (n * sxy - sx * sy) / den;
  const double now = trend_.back().second, target = std::log10(rule_.unbalanced);
  if (now <= target) return 0;
  if (!(slope < 0)) return -1;  // not falling: no estimate
  return (target - now) / slope / steps_per_second;
}

}  // namespace fedem
