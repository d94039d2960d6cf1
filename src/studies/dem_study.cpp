// The plain DEM study, `-study dem`: a packing read from -dem_particles_file or a saved packing
// (-pack_file), or a checkpoint resumed, run to step -dem_steps in one stage, "final"
// (fixed_steps.hpp), by the run loop of study_run.hpp. Measurements may ask for "initial" (the
// particles as read; not on a resumed run) and "final". At the end: the final snapshot, the export
// file (-dem_export_file) and summary.json, with the particle-steps per second of the stepping
// alone.
#include <malloc.h>
#include <petscsys.h>

#include <cstdio>

#include "app/dem_checkpoint.hpp"
#include "app/fixed_steps.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "app/study_run.hpp"
#include "dem/dem_options.hpp"
#include "dem/particle_io.hpp"
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/common/packing.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem {

namespace {

class DemStudy : public Study {
 public:
  DemStudy(DemSystem &dem, std::int64_t last_step) : dem_(dem), last_step_(last_step) {}
  std::string name() const override { return "dem"; }
  std::unique_ptr<Stage> stage(int index) override;
  std::string save(CheckpointWriter &w) override { return write_dem_checkpoint(w, dem_); }
  // The resident set when the stepping ended, before the "final" measurements (summary.json's
  // memory figure is the stepping's).
  std::size_t rss_stepping = 0;

 private:
  DemSystem &dem_;
  std::int64_t last_step_;
};

class FinalStage : public FixedStepsStage {
 public:
  FinalStage(DemStudy &study, std::int64_t last_step) : FixedStepsStage("final", last_step), study_(study) {}
  void end(StudyRun &, StageStatus) override { study_.rss_stepping = current_rss_bytes(); }

 private:
  DemStudy &study_;
};

std::unique_ptr<Stage> DemStudy::stage(int index) {
  if (index > 0) return nullptr;
  return std::make_unique<FinalStage>(*this, last_step_);
}

}  // namespace

void run_dem_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  std::string pack_file;
  // The one packing option the plain DEM study reads: the others make a packing, which it does not.
  read_options(
      ctx.comm, "The plain DEM study (-study dem)",
      {{"-pack_file", "A saved packing (HDF5, -study pack) to start from instead of -dem_particles_file",
        &pack_file}});
  const FrameOptions fo = read_frame_options(ctx.comm, o, nullptr);
  if (ctx.help) return;
  reject_unread_options("-pack_",
                        "does not apply to -study dem: it starts from a saved packing (-pack_file) and makes "
                        "none (-study pack does)");
  check_leftover_options(ctx.comm);
  if (o.particles_file.empty() && pack_file.empty() && fo.checkpoint.restart.empty())
    throw Error("no particles: give -dem_particles_file FILE (text 'x y z r' per line) or -pack_file", true);
  if (!o.particles_file.empty() && !pack_file.empty())
    throw Error("give -dem_particles_file or -pack_file, not both", true);

  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, 0), fo, o, o.steps);
  RunSummary &summary = frame.summary;
  Checkpointing &checkpoints = frame.checkpoints;
  DemSystem &dem = frame.dem;
  StudyRun &run = frame.run_loop;
  StudyPosition from;
  if (checkpoints.restarting()) {
    const double r0 = MPI_Wtime();
    read_dem_checkpoint(checkpoints.restart_file(), dem);
    from = read_fixed_steps_position(checkpoints.restart_file(), {o.steps}, dem.dt());
    const double read_seconds = MPI_Wtime() - r0;
    summary.phase("restart_read", read_seconds);
    if (!summary.rank())
      std::printf("[checkpoint] resuming %s at step %lld (t = %.6e s), read and restored in %.3f s\n",
                  checkpoints.restart_file().path().c_str(), static_cast<long long>(dem.step_count()),
                  dem.time(), read_seconds);
    checkpoints.close_restart_file();
  } else if (!pack_file.empty()) {
    const PackFileInfo info = read_pack_file(ctx.comm, pack_file, dem);
    if (!summary.rank())
      std::printf("[dem] packing %s: %lld particles, porosity %.4f\n", pack_file.c_str(),
                  static_cast<long long>(info.particles), info.porosity);
  } else {
    auto particles = read_particles_text(ctx.comm, o.particles_file, o.particles_max);
    dem.set_particles(particles);
    particles.clear();
    particles.shrink_to_fit();
  }
  malloc_trim(0);  // give the reading's transient buffers back to the system
  frame.setup_done();
  const std::int64_t first_step = dem.step_count();
  const std::int64_t rebuilds_before = dem.rebuild_count();  // a restored state carries its count
  const DemCounts c0 = dem.counts();
  if (!summary.rank())
    std::printf("[dem] %lld particles, %lld neighbour pairs, dt = %.6e s (%s), skin = %.3e m, %d rank(s)\n",
                static_cast<long long>(c0.particles), static_cast<long long>(c0.list_pairs), dem.dt(),
                o.params.dt > 0 ? "fixed" : "P-wave", dem.skin(), dem.slabs().size());
  std::fflush(stdout);  // the stepping starts soon: a pipe (mpirun, a batch log) shows it now
  if (!checkpoints.restarting()) frame.measurements.at_stage_end("initial", dem);

  DemStudy study(dem, o.steps);
  frame.run(study, from, "DEM run");
  run.snapshot();
  frame.export_particles(o.export_file);

  const double unbalanced = dem.unbalanced_force_ratio();
  const DemCounts c = dem.counts();
  const std::int64_t steps_run = o.steps - first_step;
  const double loop_seconds = run.stepping_seconds();
  const double psps = steps_run > 0 ? static_cast<double>(c.particles) * steps_run / loop_seconds : 0.0;
  summary.phase("stepping", loop_seconds);
  summary.set("study", "dem");
  summary.set("dt", dem.dt());
  summary.set("steps", static_cast<std::int64_t>(o.steps));
  summary.set("steps_run", steps_run);
  summary.set("simulated_time", dem.time());
  summary.set("particles", c.particles);
  summary.set("contacts", c.contacts);
  summary.set("wall_contacts", c.wall_contacts);
  summary.set("contacts_per_particle", c.particles ? 2.0 * c.contacts / c.particles : 0.0);
  summary.set("neighbor_pairs_per_particle",
              c.particles ? static_cast<double>(c.list_pairs) / c.particles : 0.0);
  summary.set("particle_steps_per_second", psps);
  summary.set("unbalanced_force_ratio", unbalanced);
  summary.set("kinetic_energy", dem.kinetic_energy());
  summary.set("neighbor_rebuilds", dem.rebuild_count() - rebuilds_before);  // this run's
  summary.set("slab_imbalance_max", dem.max_imbalance_seen());
  summary.set("skin", dem.skin());
  summary.set_memory(dem.memory_bytes(), study.rss_stepping - frame.rss_at_start(), c.particles);
  std::vector<double> bounds(dem.slabs().bounds().begin() + 1, dem.slabs().bounds().end() - 1);
  summary.set("slab_bounds", bounds);
  frame.write_summary();
  if (!summary.rank())
    std::printf(
        "[dem] done: %.3e particle-steps/s over %lld steps, %.2f contacts per particle; %s/summary.json\n",
        psps, static_cast<long long>(steps_run), c.particles ? 2.0 * c.contacts / c.particles : 0.0,
        frame.out_dir().c_str());
}

}  // namespace fedem
