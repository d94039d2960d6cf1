// A heap of particles on a geogrid strip clamped at its two ends, the coupling's example deck: the
// DEM particles fall onto the FE geogrid, the coupling carries their weight through the interface
// facets into the grid, and the clamps carry it to the ground. At equilibrium the vertical clamp
// reaction equals the particles' weight plus the grid's own.
//
// Stages (fixed_steps.hpp, run by study_run.hpp): "hold", the FE bodies held rigid to step
// -iface_hold_steps (only if it is > 0), then "settle", the coupled run to step -dem_steps. Every
// -heap_history_every steps of both, a row of heap_history.csv.
#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "app/coupled_checkpoint.hpp"
#include "app/dem_checkpoint.hpp"
#include "app/fixed_steps.hpp"
#include "app/progress.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "app/study_run.hpp"
#include "coupling/coupling.hpp"
#include "coupling/coupling_options.hpp"
#include "coupling/fe_supports.hpp"
#include "dem/dem_options.hpp"
#include "dem/particle_io.hpp"
#include "fem/fe_options.hpp"
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem {

namespace {

struct HeapOptions {
  double clamp_length = 0.0;  // m clamped at each x end of the grid; 0: the end faces only
  bool grid_gravity = true;
  long long history_every = 0;
};

HeapOptions read_heap_options(MPI_Comm comm) {
  HeapOptions o;
  read_options(comm, "The heap-on-geogrid study (-heap_)",
               {
                   {"-heap_clamp_length",
                    "Length of grid clamped (all components fixed) at each x end, 0 for the end faces", "m",
                    &o.clamp_length, Range::at_least(0)},
                   {"-heap_grid_gravity", "Load the grid with its own weight", &o.grid_gravity},
                   {"-heap_history_every",
                    "DE steps between rows of heap_history.csv (step, time, max grid sag, clamp reaction, "
                    "unbalanced force ratio, kinetic energy, FE residual ratio); 0: none",
                    "", &o.history_every, Range::at_least(0)},
               });
  return o;
}

// The approach to rest, heap_history.csv (collective measurements; rank 0 writes). A resumed run
// appends.
class HeapHistory {
 public:
  HeapHistory(MPI_Comm comm, const std::string &out_dir, std::int64_t every, bool resumed) : every_(every) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (every_ <= 0 || rank != 0) return;
    const std::string path = out_dir + "/heap_history.csv";
    file_.reset(std::fopen(path.c_str(), resumed ? "a" : "w"));
    if (!file_) throw Error("cannot write " + path);
    if (!resumed)
      std::fprintf(file_.get(),
                   "step,time_s,grid_max_sag_m,clamp_reaction_N,unbalanced_force_ratio,kinetic_energy_J,fe_"
                   "residual_ratio\n");
  }
  // Collective, after every step: a row on the steps it is due.
  void after_step(DemSystem &dem, FeModel &model, const DynamicRelaxation &dr) {
    if (every_ <= 0 || dem.step_count() % every_ != 0) return;
    const double sag = -model.displacement_extremes(2)[0], clamps = support_reaction(model, 2);
    const double ub = dem.unbalanced_force_ratio(), ke = dem.kinetic_energy();
    if (file_)
      std::fprintf(file_.get(), "%lld,%.9e,%.9e,%.9e,%.6e,%.6e,%.6e\n",
                   static_cast<long long>(dem.step_count()), dem.time(), sag, clamps, ub, ke,
                   dr.last_residual_ratio());
  }

 private:
  struct Close {
    void operator()(std::FILE *f) const { std::fclose(f); }
  };
  std::int64_t every_;
  std::unique_ptr<std::FILE, Close> file_;
};

// A stage of the heap: the FE bodies held rigid or free from its start, a history row when due.
// The hold flag is in the coupled checkpoint, so a resumed stage has it without begin().
class HeapStage : public FixedStepsStage {
 public:
  HeapStage(std::string label, std::int64_t last_step, bool hold, Coupling &coupling, HeapHistory &history)
      : FixedStepsStage(std::move(label), last_step), hold_(hold), coupling_(coupling), history_(history) {}
  void begin(StudyRun &) override { coupling_.hold(hold_); }
  StageStatus after_step(StudyRun &run) override {
    history_.after_step(run.dem(), *run.fe_model(), *run.relaxation());
    return FixedStepsStage::after_step(run);
  }

 private:
  bool hold_;
  Coupling &coupling_;
  HeapHistory &history_;
};

class HeapStudy : public Study {
 public:
  // `last_steps`: of "hold" (if held) and "settle".
  HeapStudy(StudyRun &run, Coupling &coupling, HeapHistory &history, std::vector<std::int64_t> last_steps)
      : run_(run), coupling_(coupling), history_(history), last_(std::move(last_steps)) {}
  std::string name() const override { return "heap"; }
  std::unique_ptr<Stage> stage(int index) override {
    if (index >= static_cast<int>(last_.size())) return nullptr;
    const bool hold = index + 1 < static_cast<int>(last_.size());
    return std::make_unique<HeapStage>(hold ? "hold" : "settle", last_[index], hold, coupling_, history_);
  }
  std::string save(CheckpointWriter &w) override {
    const std::string d = write_dem_checkpoint(w, run_.dem());
    return d + "; " + write_coupled_checkpoint(w, *run_.fe_model(), *run_.relaxation(), coupling_);
  }

 private:
  StudyRun &run_;
  Coupling &coupling_;
  HeapHistory &history_;
  std::vector<std::int64_t> last_;
};

}  // namespace

void run_heap_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  const FeOptions fe = read_fe_options(ctx.comm);
  const CouplingOptions cpl = read_coupling_options(ctx.comm);
  const HeapOptions h = read_heap_options(ctx.comm);
  const FrameOptions fo = read_frame_options(ctx.comm, o, &fe);
  if (ctx.help) return;
  check_leftover_options(ctx.comm);
  OptionErrors e;
  e.require(fe.grid_layers >= 1 || fe.formation, "the heap needs an FE body: -fe_grid_layers >= 1");
  e.throw_if_any();
  const Box &box = o.params.domain;
  check_sheets_inside(fe, {box.lo.x, box.lo.y, box.lo.z}, {box.hi.x, box.hi.y, box.hi.z}, "-dem_box");
  if (o.particles_file.empty() && fo.checkpoint.restart.empty())
    throw Error("no particles: give -dem_particles_file FILE (text 'x y z r' per line)", true);

  // 1. Particles and FE bodies (or a checkpoint of them).
  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, fe.grid_layers), fo, o, o.steps);
  RunSummary &summary = frame.summary;
  Checkpointing &checkpoints = frame.checkpoints;
  DemSystem &dem = frame.dem;
  StudyRun &run = frame.run_loop;
  if (checkpoints.restarting())
    read_dem_checkpoint(checkpoints.restart_file(), dem);
  else
    dem.set_particles(read_particles_text(ctx.comm, o.particles_file, o.particles_max));
  const HexMesh serial = build_fe_mesh(fe);
  FeMesh mesh(ctx.comm, serial);
  FeModel model(mesh, group_materials(fe, serial), fe.kinematics, fe.element);
  clamp_x_ends(model, h.clamp_length);
  const Vec3 g = o.params.gravity;
  if (h.grid_gravity) model.add_body_force({g.x, g.y, g.z});
  DynamicRelaxation dr(model, fe.dr);
  CouplingParams cp = cpl.params;
  cp.substeps = fe.substeps;
  cp.subcycles = fe.subcycles;
  Coupling coupling(dem, model, dr, cp, !checkpoints.restarting());
  run.attach(&coupling, &model, &dr);
  std::vector<std::int64_t> last_steps;
  if (cpl.hold_steps > 0) last_steps.push_back(std::min<std::int64_t>(cpl.hold_steps, o.steps));
  last_steps.push_back(o.steps);
  StudyPosition from;
  if (checkpoints.restarting()) {
    read_coupled_checkpoint(checkpoints.restart_file(), model, dr, coupling);
    from = read_fixed_steps_position(checkpoints.restart_file(), last_steps, dem.dt());
    if (!summary.rank())
      std::printf("[checkpoint] resuming %s at step %lld (t = %.6e s), DE step %d of an FE interval\n",
                  checkpoints.restart_file().path().c_str(), static_cast<long long>(dem.step_count()),
                  dem.time(), coupling.steps_in_interval());
    checkpoints.close_restart_file();
  }
  frame.setup_done();
  const std::int64_t rebuilds_before = dem.rebuild_count();  // a restored state carries its count
  const DemCounts c0 = dem.counts();
  if (!summary.rank())
    std::printf(
        "[heap] %lld particles, %lld FE bricks, %d rank(s); dt_DE = %.4e s, dt_FE = %d x dt_DE, FE mass "
        "scale "
        "%.4g, FE stable step %.4e s\n",
        static_cast<long long>(c0.particles), static_cast<long long>(mesh.global_cells()), dem.slabs().size(),
        dem.dt(), coupling.substeps(), model.mass_scale(), dr.dt_stable());
  std::fflush(stdout);  // the stepping starts: a pipe (mpirun, a batch log) shows it now

  // 2. The run.
  HeapHistory history(ctx.comm, frame.out_dir(), h.history_every, checkpoints.restarting());
  HeapStudy study(run, coupling, history, last_steps);
  frame.run(study, from, "Coupled run");
  const double unbalanced = dem.unbalanced_force_ratio();

  // 3. Measurements and output.
  const double reaction = support_reaction(model, 2);
  const double sag = -model.displacement_extremes(2)[0];
  const double weight = dem.weight();
  const double grid_weight = h.grid_gravity ? -g.z * model.total_physical_mass() : 0.0;
  const Vec3 iface = coupling.last_interval_force();
  run.snapshot();
  frame.export_particles(o.export_file);

  const DemCounts c = dem.counts();
  summary.phase("stepping", run.stepping_seconds());
  for (const PhaseTimer *t : coupling.timers()) summary.phase(t->name(), t->seconds(), true);
  summary.set("study", "heap");
  summary.set("dt", dem.dt());
  summary.set("fe_dt", coupling.fe_dt());
  summary.set("fe_interval", static_cast<std::int64_t>(coupling.substeps()));
  summary.set("fe_steps", coupling.fe_steps());
  summary.set("fe_subcycles", static_cast<std::int64_t>(coupling.subcycles()));
  summary.set("fe_mass_scale", model.mass_scale());
  summary.set("fe_element", hex8::element_name(model.element()));
  summary.set("fe_residual_ratio", dr.last_residual_ratio());
  summary.set("grid_max_sag_m", sag);
  summary.set("steps", static_cast<std::int64_t>(o.steps));
  summary.set("simulated_time", dem.time());
  summary.set("particles", c.particles);
  summary.set("contacts", c.contacts);
  summary.set("wall_contacts", c.wall_contacts);
  summary.set("facet_contacts", coupling.contact_count());
  summary.set("facets_held", coupling.held_facets_total());
  summary.set("fe_cells", static_cast<std::int64_t>(mesh.global_cells()));
  summary.set("unbalanced_force_ratio", unbalanced);
  summary.set("kinetic_energy", dem.kinetic_energy());
  summary.set("clamp_reaction_N", reaction);
  summary.set("particle_weight_N", weight);
  summary.set("grid_weight_N", grid_weight);
  summary.set("interface_force_N", -iface.z);
  summary.set("clamp_reaction_over_weight", reaction / (weight + grid_weight));
  summary.set("neighbor_rebuilds", dem.rebuild_count() - rebuilds_before);  // this run's
  frame.write_summary();
  if (!summary.rank())
    std::printf(
        "[heap] done: clamps carry %.6g N; particles weigh %.6g N, the grid %.6g N (ratio %.6f); interface "
        "%.6g N; unbalanced force %s; %s/summary.json\n",
        reaction, weight, grid_weight, reaction / (weight + grid_weight), -iface.z,
        unbalanced_text(unbalanced).c_str(), frame.out_dir().c_str());
}

}  // namespace fedem
