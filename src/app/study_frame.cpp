#include "app/study_frame.hpp"

#include <petscsys.h>

#include <filesystem>

#include "app/study.hpp"
#include "dem/dem_options.hpp"
#include "dem/particle_io.hpp"
#include "fem/fe_options.hpp"
#include "mpi/error.hpp"

namespace fedem {

void make_out_dir(MPI_Comm comm, const std::string &dir) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string err;
  if (rank == 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      err = "cannot create output directory '" + dir + "': " + (ec ? ec.message() : "not a directory") +
            " (-out_dir)";
  }
  check_collective(comm, err);
}

FrameOptions read_frame_options(MPI_Comm comm, const DemOptions &dem, const FeOptions *fe) {
  FrameOptions o;
  o.checkpoint = read_checkpoint_options(comm);
  o.measure = Measurements::read(comm);
  o.loop = fe != nullptr ? read_run_loop_options(comm, dem, *fe) : read_run_loop_options(comm, dem);
  return o;
}

namespace {
const std::string &made(MPI_Comm comm, const std::string &dir) {
  make_out_dir(comm, dir);
  return dir;
}
}  // namespace

StudyFrame::StudyFrame(MPI_Comm comm, const std::string &out_dir, const FrameOptions &o,
                       const DemOptions &dem_options, std::int64_t last_step)
    : out_dir_(made(comm, out_dir)),
      rss_start_(current_rss_bytes()),
      start_(MPI_Wtime()),
      summary(comm, out_dir_),
      checkpoints(comm, o.checkpoint, out_dir_, last_step),
      dem(comm, dem_options.params, MaterialTable(dem_options.materials), dem_options.wall_materials,
          dem_options.walls),
      measurements(comm, o.measure, out_dir_, dem_options.params.domain),
      run_loop(comm, out_dir_, dem, checkpoints, o.loop) {
  run_loop.set_measurements(&measurements);
}

void StudyFrame::setup_done() {
  summary.phase("setup", MPI_Wtime() - start_);
}

double StudyFrame::run(Study &study, const StudyPosition &from, const char *log_stage) {
  PetscLogStage stage;
  FEDEM_PETSC(PetscLogStageRegister(log_stage, &stage));
  FEDEM_PETSC(PetscLogStagePush(stage));
  const double t0 = MPI_Wtime();
  run_loop.run(study, from);
  const double seconds = MPI_Wtime() - t0;
  FEDEM_PETSC(PetscLogStagePop());
  return seconds;
}

void StudyFrame::export_particles(const std::string &file) {
  if (file.empty()) return;
  const double t0 = MPI_Wtime();
  export_particles_text(dem, file);
  extra_output_seconds_ += MPI_Wtime() - t0;
}

void StudyFrame::write_summary() {
  summary.phase("output", run_loop.output_seconds() + extra_output_seconds_);
  for (const PhaseTimer *t : dem.timers()) summary.phase(t->name(), t->seconds(), true);
  checkpoints.summarize(summary);
  measurements.summarize(summary);
  summary.set("stages", run_loop.stage_report());
  summary.write();
}

}  // namespace fedem
