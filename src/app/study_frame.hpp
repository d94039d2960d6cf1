// The common wiring of a staged study, done once for all of them: the options every such study
// reads besides its own (checkpoints, measurements, the run loop's snapshots and progress lines),
// and the objects it runs with (summary.json, the checkpoint schedule, the DEM system, the
// measurements, the run loop), built in that order. A study's entry point reads like this:
//
//   const DemOptions o = read_dem_options(ctx.comm);               // the study's own options
//   const FrameOptions fo = read_frame_options(ctx.comm, o, &fe);  // nullptr: no FE bodies
//   if (ctx.help) return;
//   refuse_options({...}, "-study NAME");                          // what it does not use
//   check_leftover_options(ctx.comm);
//   StudyFrame frame(ctx.comm, out_dir, fo, o, last_step);         // out_dir created here
//   ... its own objects, set up or restored from frame.checkpoints.restart_file() ...
//   frame.setup_done();
//   frame.run(study, from, "Log stage name");
//   ... its own results into frame.summary ...
//   frame.write_summary();
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>

#include "app/checkpoint_options.hpp"
#include "app/checkpointing.hpp"
#include "app/measurements.hpp"
#include "app/stage.hpp"
#include "app/study_run.hpp"
#include "app/summary.hpp"
#include "dem/dem_system.hpp"

namespace fedem {

struct DemOptions;
struct FeOptions;

struct FrameOptions {
  CheckpointOptions checkpoint;
  MeasureOptions measure;
  RunLoopOptions loop;
};

// Collective: -checkpoint_*, -restart, -measure_*, -progress_seconds, and the snapshot options
// of `dem` and `fe` (nullptr: a study without FE bodies, no FE snapshots). Their help under -help.
FrameOptions read_frame_options(MPI_Comm comm, const DemOptions &dem, const FeOptions *fe);

class StudyFrame {
 public:
  // Collective: creates `out_dir`; the checkpoint schedule validates a -restart checkpoint
  // against `last_step` (the run's last DE step; no bound: the maximum). The DEM system is built
  // from `dem` without particles.
  StudyFrame(MPI_Comm comm, const std::string &out_dir, const FrameOptions &o, const DemOptions &dem_options,
             std::int64_t last_step);
  StudyFrame(const StudyFrame &) = delete;
  StudyFrame &operator=(const StudyFrame &) = delete;

  const std::string &out_dir() const { return out_dir_; }
  int rank() const { return summary.rank(); }
  // This rank's resident set when the frame began (before any particle was read).
  std::size_t rss_at_start() const { return rss_start_; }

  // The study's set-up has ended: summary phase "setup" from the frame's start.
  void setup_done();
  // Collective: the study's stages from `from`, inside PETSc log stage `log_stage`. Returns the
  // wall seconds of the run loop.
  double run(Study &study, const StudyPosition &from, const char *log_stage);
  // Collective: writes -dem_export_file (if given) and counts its seconds as output.
  void export_particles(const std::string &file);
  // Wall seconds of the study's own output (a packing file), reported with the snapshots'.
  void add_output_seconds(double seconds) { extra_output_seconds_ += seconds; }
  // Collective: the phases and fields every staged study reports (output, the engine's timers,
  // checkpoints, measurements, the stage report), then writes summary.json.
  void write_summary();

 private:
  std::string out_dir_;
  std::size_t rss_start_ = 0;
  double start_ = 0, extra_output_seconds_ = 0;

 public:
  RunSummary summary;
  Checkpointing checkpoints;
  DemSystem dem;
  Measurements measurements;
  StudyRun run_loop;
};

}  // namespace fedem
