#include "app/fixed_steps.hpp"

#include "app/progress.hpp"

namespace fedem {

StageStatus FixedStepsStage::after_step(StudyRun &run) {
  return run.dem().step_count() >= last_ ? StageStatus::done : StageStatus::running;
}

std::string FixedStepsStage::progress(StudyRun &run) {
  return "unbalanced force = " + unbalanced_text(run.dem().unbalanced_force_ratio());
}

StudyPosition read_fixed_steps_position(const CheckpointReader &r,
                                        const std::vector<std::int64_t> &last_steps, double dt) {
  if (r.has("study")) return read_study_position(r);
  StudyPosition p;
  p.resumed = true;
  std::int64_t start = 0;
  while (p.stage + 1 < static_cast<int>(last_steps.size()) && r.step() > last_steps[p.stage]) {
    start = last_steps[p.stage];
    ++p.stage;
  }
  p.stage_start_step = start;
  p.stage_start_time = start == 0 ? 0.0 : r.time() - static_cast<double>(r.step() - start) * dt;
  return p;
}

}  // namespace fedem
