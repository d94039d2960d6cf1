// The stop rule of quasi-static stages (a settling layer, a load increment, the opened void):
// both domains in equilibrium, checked every `check_every` DE steps of the stage:
//   - the DE unbalanced-force ratio (mean |net force| / mean contact normal force; DemSystem) is
//     below `unbalanced`;
//   - the FE residual ratio (|P - f_int| over the applied load, on the free dofs; the dynamic
//     relaxation's last check) is below `fe_residual`, when the study has a free FE body;
//   - the stage's own conditions (a footing at rest, a target reached), which the stage adds.
// Reaching `max_steps` first is the stage's failure (an error for a packing layer, a recorded
// failure for a load increment), never a silent stop.
//
// The ratio's trend over the last checks gives the progress line an ETA: the ratio of a settling
// granular assembly falls roughly exponentially with time, so log(ratio) is fitted linearly
// against the step count and extrapolated to the tolerance.
#pragma once
#include <cstdint>
#include <deque>
#include <string>

#include "app/stage.hpp"

namespace fedem {

struct EquilibriumRule {
  double unbalanced = 1e-2;        // DE unbalanced-force ratio tolerance (-)
  double fe_residual = 0;          // FE residual ratio tolerance (-); 0: not checked
  std::int64_t check_every = 200;  // DE steps between checks
  std::int64_t min_steps = 0;      // no verdict before this many steps of the stage
  std::int64_t max_steps = 0;      // step cap of the stage; 0: none
};

class EquilibriumWatch {
 public:
  explicit EquilibriumWatch(EquilibriumRule rule) : rule_(rule) {}
  const EquilibriumRule &rule() const { return rule_; }

  // Whether this stage step is a check (the same on every rank).
  bool due(std::int64_t stage_steps) const { return stage_steps > 0 && stage_steps % rule_.check_every == 0; }
  // Collective, on a due step: measures both ratios; true if both are within their tolerances
  // and the stage has run min_steps.
  bool met(StudyRun &run);
  bool capped(std::int64_t stage_steps) const {
    return rule_.max_steps > 0 && stage_steps >= rule_.max_steps;
  }

  double unbalanced() const { return unbalanced_; }
  double fe_residual() const { return fe_residual_; }
  // "unbalanced 3.1e-3 (tol 1e-2), FE residual 2.0e-4 (tol 1e-3)" (the last check's values).
  std::string progress() const;
  // Seconds to the tolerance at `steps_per_second`, from the trend; negative when unknown.
  double eta_seconds(double steps_per_second) const;

 private:
  EquilibriumRule rule_;
  double unbalanced_ = -1, fe_residual_ = -1;
  std::deque<std::pair<double, double>> trend_;  // (stage step, log10 ratio) of the last checks
};

}  // namespace fedem
