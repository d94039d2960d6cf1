// The one run loop every study drives (stage.hpp): stages in turn, each stepped until its stop
// rule says so, with progress lines, periodic snapshots, checkpoints and signals handled here and
// nowhere else.
//
// One step of the loop:
//   dem.step()                  particles, walls and bodies (servos move in it)
//   coupling->after_dem_step()  if the study has FE bodies (the FE steps every n DE steps)
//   stage.after_step()          the stop rule
//   snapshots                   every -dem_output_every steps
//   progress line               about every -progress_seconds (rank 0's clock, broadcast)
//   checkpoints.after_step()    every -checkpoint_every steps / minutes, or after a signal; not
//                               on the step a stage ended (a checkpoint there would resume the
//                               ended stage): one due then is written after the next step
//
// Checkpoints: the study writes its modules' sections (Study::save); the loop adds group "study"
// with the stage index, the step and time the stage began, and the stage's own state. A resumed
// run reads that position back (read_study_position; for the fixed-steps studies, also from
// checkpoints written before there was one: fixed_steps.hpp) and passes it to run(): the study has
// rebuilt and restored its objects, the stage is rebuilt by Study::stage() and given its state by
// Stage::load() instead of begin().
#pragma once
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <string>

#include "app/checkpointing.hpp"
#include "app/stage.hpp"
#include "app/summary.hpp"
#include "dem/particle_snapshot.hpp"
#include "fem/fe_output.hpp"

namespace fedem {

class Coupling;
class DynamicRelaxation;
class Measurements;
struct DemOptions;
struct FeOptions;
class FeModel;

// Where a resumed run is: stage index, the step and time its stage began, and its state.
struct StudyPosition {
  bool resumed = false;
  int stage = 0;
  std::int64_t stage_start_step = 0;
  double stage_start_time = 0;
  SavedState stage_state;
};
// Collective: the position stored in a checkpoint written by StudyRun.
StudyPosition read_study_position(const CheckpointReader &r);

struct RunLoopOptions {
  std::int64_t output_every = 0;  // DE steps between particle (and FE) snapshots; 0: none
  bool fe_output = true;          // FE snapshots with the particle ones
  double progress_seconds = 5.0;  // wall seconds between progress lines
};
// -progress_seconds, and the snapshot options of the DEM and FE modules (-dem_output_every,
// -fe_output). Collective.
RunLoopOptions read_run_loop_options(MPI_Comm comm, const DemOptions &dem, const FeOptions &fe);
// The same for a DEM-only study (no FE snapshots).
RunLoopOptions read_run_loop_options(MPI_Comm comm, const DemOptions &dem);

class StudyRun {
 public:
  // `dem` and `checkpoints` outlive the run. Snapshot series go to out_dir (particles.xdmf,
  // geogrid.xdmf); a resumed run keeps the interrupted run's snapshots up to its step.
  StudyRun(MPI_Comm comm, std::string out_dir, DemSystem &dem, Checkpointing &checkpoints,
           RunLoopOptions options);

  // The FE side of a coupled study (nullptr: none). It may change between stages (a grid
  // inserted during the packing); the loop steps whatever is attached.
  void attach(Coupling *coupling, FeModel *model, DynamicRelaxation *relaxation);
  // The measurements asked for at stage ends (-measure_*); nullptr: none.
  void set_measurements(Measurements *m) { measurements_ = m; }

  // Collective: runs the study's stages from `from` (a fresh run: stage 0) until the study has no
  // more or stage_finished() says stop. Returns the number of stages run.
  int run(Study &study, const StudyPosition &from);

  // --- what stages use ---
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  const std::string &out_dir() const { return out_dir_; }
  DemSystem &dem() { return dem_; }
  Coupling *coupling() { return coupling_; }
  FeModel *fe_model() { return model_; }
  DynamicRelaxation *relaxation() { return relaxation_; }
  // Steps and simulated seconds since the current stage began (also across a restart).
  std::int64_t stage_steps() const;
  double stage_time() const;
  int stage_index() const { return stage_index_; }
  // Wall seconds since the current stage began (in this run: a resumed stage counts from the resume).
  double stage_wall_seconds() const;
  // Collective: a particle snapshot (and an FE one, if attached and enabled) now; nothing if
  // this run has written one at this step already (the loop's -dem_output_every one).
  void snapshot();
  // Wall seconds and steps each stage took, for summary.json ("stages").
  const JsonObject &stage_report() const { return stage_report_; }
  double output_seconds() const { return output_seconds_; }
  // Wall seconds of this rank in the stages' step loops, without the snapshots and checkpoints
  // written in them (the progress lines' measurements are in): what a particle-steps-per-second
  // figure divides by. Each loop starts and ends at a barrier, so the maximum over ranks is the
  // loop's time, not a rank's wait for the others' set-up.
  double stepping_seconds() const { return stepping_seconds_; }

 private:
  StageStatus step(Stage &stage, Study &study, const CheckpointSections &sections);
  void progress_line(Stage &stage, const std::string &tag);

  MPI_Comm comm_;
  int rank_ = 0;
  std::string out_dir_;
  DemSystem &dem_;
  Checkpointing &checkpoints_;
  RunLoopOptions o_;
  Coupling *coupling_ = nullptr;
  FeModel *model_ = nullptr;
  DynamicRelaxation *relaxation_ = nullptr;
  Measurements *measurements_ = nullptr;
  ParticleSnapshots particle_snapshots_;
  FeOutput fe_snapshots_;
  int stage_index_ = 0;
  std::int64_t stage_start_step_ = 0;
  double stage_start_time_ = 0;
  double last_line_ = 0, stage_wall_start_ = 0, output_seconds_ = 0, stepping_seconds_ = 0;
  std::int64_t line_step_ = 0, snapshot_step_ = -1;
  JsonObject stage_report_;
};

}  // namespace fedem
