// A stage that runs to a given step of the run: the plain DEM study's run to -dem_steps, the
// heap's hold and settling, any study's settling for a set number of steps. The end is a step of
// the run, not of the stage, so that -dem_steps counts the whole run and a resumed run continues
// to the same step; a stage whose end is reached already (zero steps asked, or a resume from a
// checkpoint of its last step) ends without a step (StudyRun). It keeps no state of its own: its
// end comes from the options, its clock from the engine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "app/stage.hpp"
#include "app/study_run.hpp"

namespace fedem {

class FixedStepsStage : public Stage {
 public:
  FixedStepsStage(std::string label, std::int64_t last_step) : Stage(std::move(label)), last_(last_step) {}
  std::int64_t last_step() const override { return last_; }

  StageStatus after_step(StudyRun &run) override;
  // Collective: "unbalanced force = 3.142e-03", or "unbalanced force = none (no contact forces)"
  // when no contact force is there to compare the net forces with.
  std::string progress(StudyRun &run) override;

 private:
  std::int64_t last_;
};

// Collective: where a run resumed from `r` is, for a study of fixed-steps stages that end at the
// steps `last_steps` (ascending, the first stage beginning at step 0). A checkpoint written by
// StudyRun says so itself (group "study"); one written before the studies ran in stages has no
// such group, and the position follows from its step: the first stage whose last step it has not
// passed, begun at the previous stage's last step. That stage's start time is then the
// checkpoint's time less the steps since at `dt`, which only the stage report (summary.json
// "stages") reads.
StudyPosition read_fixed_steps_position(const CheckpointReader &r,
                                        const std::vector<std::int64_t> &last_steps, double dt);

}  // namespace fedem
