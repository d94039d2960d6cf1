// The packing on its own, `-study pack`: the multilayer gravitational packing of
// packing.hpp with the geogrid sheets and rigid bodies the deck defines, measured (porosity,
// coordination number, fabric) and saved to -pack_file (default <out_dir>/packing.h5) for the
// loading studies.
#include <petscsys.h>

#include <cstdio>
#include <limits>

#include "app/coupled_checkpoint.hpp"
#include "app/dem_checkpoint.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "app/study_run.hpp"
#include "coupling/coupling_options.hpp"
#include "dem/dem_options.hpp"
#include "dem/particle_io.hpp"
#include "fem/fe_options.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/common/packing.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem {

namespace {

class PackStudy : public Study {
 public:
  PackStudy(Packing &packing, DemSystem &dem) : packing_(packing), dem_(dem) {}
  std::string name() const override { return "pack"; }
  std::unique_ptr<Stage> stage(int index) override { return packing_.stage(index); }
  bool stage_finished(StudyRun &, int, Stage &stage, StageStatus status) override {
    if (status == StageStatus::failed) throw Error(stage.failure(), true);
    return true;
  }
  std::string save(CheckpointWriter &w) override {
    std::string note = write_dem_checkpoint(w, dem_);
    FeBodies *b = packing_.fe();
    if (b != nullptr) note += "; " + write_coupled_checkpoint(w, b->model(), b->relaxation(), b->coupling());
    SavedState s;
    s.scalars["sheets"] = packing_.sheets_inserted();
    s.scalars["fe"] = b != nullptr;
    s.scalars["sheet_lift"] = packing_.sheet_lift();
    std::vector<double> &trims = s.series["trims"];
    for (const TrimRecord &t : packing_.trims())
      for (double v : t.flat()) trims.push_back(v);
    s.write(w, "pack_state");
    return note;
  }

 private:
  Packing &packing_;
  DemSystem &dem_;
};

}  // namespace

void run_pack_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  const FeOptions fe = read_fe_options(ctx.comm);
  CouplingParams cp = read_coupling_options(ctx.comm).params;
  cp.substeps = fe.substeps;
  cp.subcycles = fe.subcycles;
  const PackOptions po = read_pack_options(ctx.comm);
  const FrameOptions fo = read_frame_options(ctx.comm, o, &fe);
  if (ctx.help) return;
  reject_option(
      "-dem_steps",
      "does not apply to -study pack: each layer settles to -pack_tolerance (-pack_max_steps caps one "
      "settling)");
  for (const char *name : {"-dem_particles_file", "-dem_particles_max"})
    reject_option(name, "does not apply to -study pack: it makes its particles (the -pack_* options)");
  check_leftover_options(ctx.comm);
  const Box &box = o.params.domain;
  check_sheets_inside(fe, {box.lo.x, box.lo.y, box.lo.z}, {box.hi.x, box.hi.y, box.hi.z}, "-dem_box");

  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, fe.grid_layers), fo, o,
                   std::numeric_limits<std::int64_t>::max());
  RunSummary &summary = frame.summary;
  Checkpointing &checkpoints = frame.checkpoints;
  DemSystem &dem = frame.dem;
  StudyRun &run = frame.run_loop;
  Packing packing(po, o, fe, cp, dem);
  StudyPosition from;
  if (checkpoints.restarting()) {
    const CheckpointReader &r = checkpoints.restart_file();
    const SavedState s = SavedState::read(r, "pack_state");
    // The materials before the state (as the footing's and the shear's resumes do): setting them
    // asks for a neighbour rebuild, which the restored state must be able to say no to.
    packing.set_packing_materials(true);
    read_dem_checkpoint(r, dem);
    packing.use_packing_step();  // -pack_young's, before the FE bodies take their interval from it
    const int sheets = static_cast<int>(s.get("sheets"));
    const std::vector<double> &flat = s.list("trims");
    std::vector<TrimRecord> trims;
    for (std::size_t k = 0; k + TrimRecord::kFields <= flat.size(); k += TrimRecord::kFields)
      trims.push_back(TrimRecord::from(&flat[k]));
    packing.set_trims(trims);
    if (s.get("fe") != 0) {
      packing.rebuild_sheets(sheets, false, s.get("sheet_lift"));
      FeBodies &b = *packing.fe();
      read_coupled_checkpoint(r, b.model(), b.relaxation(), b.coupling());
      run.attach(&b.coupling(), &b.model(), &b.relaxation());
    }
    from = read_study_position(r);
    checkpoints.close_restart_file();
  } else {
    packing.start_in_empty_system();
  }
  frame.setup_done();
  if (summary.rank() == 0) {
    std::printf(
        "[pack] %d stages: sample from z = %.4g to %.4g m, %d geogrid sheet(s); dt = %.4e s, %d rank(s)\n",
        packing.stage_count(), packing.base(), po.top_z, fe.grid_layers, dem.dt(), dem.slabs().size());
    std::fflush(stdout);
  }
  PackStudy study(packing, dem);
  summary.phase("stages", frame.run(study, from, "Packing"));
  const std::string path = pack_file_path(po, frame.out_dir(), fe.grid_layers);
  const double t2 = MPI_Wtime();
  finish_packing(run, packing, path, summary);
  run.snapshot();
  frame.add_output_seconds(MPI_Wtime() - t2);
  frame.export_particles(o.export_file);
  if (packing.fe() != nullptr)
    for (const PhaseTimer *t : packing.fe()->coupling().timers())
      summary.phase(t->name(), t->seconds(), true);
  summary.set("study", "pack");
  summary.set("dt", dem.dt());
  summary.set("steps", dem.step_count());
  summary.set("simulated_time", dem.time());
  summary.set("packing_file", path);
  frame.write_summary();
}

}  // namespace fedem
