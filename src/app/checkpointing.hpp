// The checkpoint schedule of a run: when a checkpoint is due (every N steps, every M
// minutes, after SIGTERM or SIGINT), the files in <out_dir>/checkpoints/, and at a restart the
// checkpoint to resume from, validated. Beside it: checkpoint_options.hpp (the options and the
// physics check), stop_signal.hpp (the signals, the resume command), dem_checkpoint.hpp and
// coupled_checkpoint.hpp (the modules' sections of the file).
//
// A study builds it and reads the restart file; the run loop (study_run.cpp) calls after_step():
//   Checkpointing ck(comm, read_checkpoint_options(comm), out_dir, last_step);
//   DemSystem dem(...);
//   if (ck.restarting()) read_dem_checkpoint(ck.restart_file(), dem);  // instead of set_particles
//   while (dem.step_count() < last_step) {
//     dem.step();
//     ck.after_step(dem.step_count(), dem.time(),
//                   [&](CheckpointWriter &w) { return write_dem_checkpoint(w, dem); });
//   }
// A coupled study writes and reads more sections in the same callback and after the same
// read: each module its own group ("fe", "coupling"), through CheckpointWriter/Reader; the run
// loop adds the stage position (group "study").
//
// Signals (StopSignals): after_step() looks at the flag on every rank every kPollSteps steps (one
// small MPI_Allreduce, which also carries the -checkpoint_minutes verdict of rank 0's clock), so
// every rank stops after the same step: it writes a checkpoint, prints the step and the command
// that resumes the run, and throws a collective Error (every rank exits non-zero).
#pragma once
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "app/checkpoint_options.hpp"
#include "app/stop_signal.hpp"
#include "app/summary.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

// Writes a module's sections into the file; returns a short description for the log line.
using CheckpointSections = std::function<std::string(CheckpointWriter &)>;

class Checkpointing {
 public:
  static constexpr int kPollSteps = 10;  // steps between looks at the signal flag and the clock

  // Collective. Installs the signal handlers (until destroyed). With -restart: finds the
  // checkpoint, opens and validates it (format, options, step not beyond `last_step`).
  Checkpointing(MPI_Comm comm, CheckpointOptions options, std::string out_dir, std::int64_t last_step);
  Checkpointing(const Checkpointing &) = delete;
  Checkpointing &operator=(const Checkpointing &) = delete;

  bool restarting() const { return !restart_path_.empty(); }  // also after close_restart_file()
  const CheckpointReader &restart_file() const { return *restart_; }
  void close_restart_file() { restart_.reset(); }  // collective

  // Collective, after every step: writes a checkpoint when one is due. After a signal it writes
  // one (if this step has none yet), prints how to resume and throws a collective Error.
  // `between_stages` (a staged study, study_run.hpp: the step a stage ended on, the same on every
  // rank): nothing is written or polled now, because the state belongs to no stage yet (a
  // checkpoint would resume the ended stage and step it on); a checkpoint due now is written
  // after the next step instead.
  void after_step(std::int64_t step, double time, const CheckpointSections &sections,
                  bool between_stages = false);
  // Collective: writes <out_dir>/checkpoints/ckpt_<step>.h5 now, then drops the old ones beyond
  // -checkpoint_keep.
  void write(std::int64_t step, double time, const CheckpointSections &sections);

  int count() const { return count_; }
  std::uint64_t bytes() const { return bytes_; }
  double seconds() const { return seconds_; }
  // Adds checkpoints, checkpoint_bytes, the restart's file and step to the summary, and the
  // checkpoint phase.
  void summarize(RunSummary &summary) const;

 private:
  void open_restart();
  void prune(std::int64_t step) const;
  StopSignals signals_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  CheckpointOptions o_;
  std::string dir_;
  std::int64_t last_step_;
  std::unique_ptr<CheckpointReader> restart_;
  std::string restart_path_;
  std::int64_t restart_step_ = -1;
  std::int64_t last_written_step_ = -1;
  bool deferred_ = false;   // a checkpoint was due at a step between stages
  double last_write_time_;  // MPI_Wtime of the last checkpoint (or of the start), rank 0's clock
  int count_ = 0;
  std::uint64_t bytes_ = 0;
  double seconds_ = 0;
};

}  // namespace fedem
