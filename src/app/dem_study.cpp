// The plain DEM study: read a packing (a particle file, or a saved packing: -pack_file) or resume
// a checkpoint, run to step -dem_steps, write snapshots, checkpoints, the export file and
// summary.json.
#include <malloc.h>
#include <petscsys.h>

#include <cstdio>

#include "app/checkpointing.hpp"
#include "app/dem_checkpoint.hpp"
#include "app/measurements.hpp"
#include "app/pack_file.hpp"
#include "app/packing.hpp"
#include "app/progress.hpp"
#include "app/study.hpp"
#include "app/summary.hpp"
#include "dem/dem_options.hpp"
#include "dem/particle_io.hpp"
#include "dem/particle_snapshot.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

void run_dem_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  const CheckpointOptions co = read_checkpoint_options(ctx.comm);
  const MeasureOptions mo = Measurements::read(ctx.comm);
  const std::string pack_file = read_pack_options(ctx.comm).file;
  if (ctx.help) return;
  check_leftover_options(ctx.comm);
  if (o.particles_file.empty() && pack_file.empty() && co.restart.empty())
    throw Error("no particles: give -dem_particles_file FILE (text 'x y z r' per line) or -pack_file", true);
  if (!o.particles_file.empty() && !pack_file.empty())
    throw Error("give -dem_particles_file or -pack_file, not both", true);

  RunSummary summary(ctx.comm, ctx.out_dir);
  const std::size_t rss_before = current_rss_bytes();
  double t0 = MPI_Wtime();
  Checkpointing checkpoints(ctx.comm, co, ctx.out_dir, o.steps);
  Measurements measurements(ctx.comm, mo, ctx.out_dir, o.params.domain);
  DemSystem dem(ctx.comm, o.params, MaterialTable(o.materials), o.wall_materials, o.walls);
  if (checkpoints.restarting()) {
    const double r0 = MPI_Wtime();
    read_dem_checkpoint(checkpoints.restart_file(), dem);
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
  summary.phase("setup", MPI_Wtime() - t0);
  const std::int64_t first_step = dem.step_count();
  const DemCounts c0 = dem.counts();
  if (!summary.rank())
    std::printf("[dem] %lld particles, %lld neighbour pairs, dt = %.6e s (%s), skin = %.3e m, %d rank(s)\n",
                static_cast<long long>(c0.particles), static_cast<long long>(c0.list_pairs), dem.dt(),
                o.params.dt > 0 ? "fixed" : "P-wave", dem.skin(), dem.slabs().size());
  std::fflush(stdout);  // the stepping starts: a pipe (mpirun, a batch log) shows it now

  // Until the stage-based run loop: two stages, "initial" (the particles as read; not on a
  // resume) and "final".
  if (!checkpoints.restarting()) measurements.at_stage_end("initial", dem);
  ParticleSnapshots snapshots(ctx.out_dir);
  if (checkpoints.restarting()) snapshots.resume(ctx.comm, dem.step_count());
  Progress progress(ctx.comm, "dem", o.steps, 5.0);
  double output_seconds = 0;
  PetscLogStage stage;
  FEDEM_PETSC(PetscLogStageRegister("DEM run", &stage));
  FEDEM_PETSC(PetscLogStagePush(stage));
  MPI_Barrier(ctx.comm);
  const double loop_start = MPI_Wtime();
  const CheckpointSections dem_section = [&](CheckpointWriter &w) { return write_dem_checkpoint(w, dem); };
  while (dem.step_count() < o.steps) {
    dem.step();
    if (o.output_every > 0 && dem.step_count() % o.output_every == 0 && dem.step_count() < o.steps) {
      const double s = MPI_Wtime();
      snapshots.write(dem);
      output_seconds += MPI_Wtime() - s;
    }
    progress.update(dem.step_count(), dem.time(), [&] { return dem.unbalanced_force_ratio(); });
    checkpoints.after_step(dem.step_count(), dem.time(), dem_section);
  }
  MPI_Barrier(ctx.comm);
  const double loop_seconds = MPI_Wtime() - loop_start - output_seconds - checkpoints.seconds();
  const std::size_t rss_stepping = current_rss_bytes();
  FEDEM_PETSC(PetscLogStagePop());
  const double unbalanced = dem.unbalanced_force_ratio();
  progress.finish(dem.step_count(), dem.time(), unbalanced);

  t0 = MPI_Wtime();
  snapshots.write(dem);
  if (!o.export_file.empty()) export_particles_text(dem, o.export_file);
  output_seconds += MPI_Wtime() - t0;
  measurements.at_stage_end("final", dem);

  const DemCounts c = dem.counts();
  const std::int64_t steps_run = o.steps - first_step;
  const double psps = steps_run > 0 ? static_cast<double>(c.particles) * steps_run / loop_seconds : 0.0;
  summary.phase("stepping", loop_seconds);
  summary.phase("output", output_seconds);
  checkpoints.summarize(summary);
  measurements.summarize(summary);
  for (const PhaseTimer *t : dem.timers()) summary.phase(t->name(), t->seconds(), true);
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
  summary.set("neighbor_rebuilds", dem.rebuild_count());
  summary.set("slab_imbalance_max", dem.max_imbalance_seen());
  summary.set("skin", dem.skin());
  summary.set_memory(dem.memory_bytes(), rss_stepping - rss_before, c.particles);
  std::vector<double> bounds(dem.slabs().bounds().begin() + 1, dem.slabs().bounds().end() - 1);
  summary.set("slab_bounds", bounds);
  summary.write();
  if (!summary.rank())
    std::printf(
        "[dem] done: %.3e particle-steps/s over %lld steps, %.2f contacts per particle; %s/summary.json\n",
        psps, static_cast<long long>(steps_run), c.particles ? 2.0 * c.contacts / c.particles : 0.0,
        ctx.out_dir.c_str());
}

}  // namespace fedem
