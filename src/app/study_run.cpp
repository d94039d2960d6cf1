#include "app/study_run.hpp"

#include <cstdio>

#include "app/measurements.hpp"
#include "coupling/coupling.hpp"
#include "dem/dem_options.hpp"
#include "fem/fe_options.hpp"
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"

namespace fedem {

namespace {

std::vector<std::string> split_names(const std::string &names) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p < names.size()) {
    const std::size_t q = std::min(names.find(' ', p), names.size());
    if (q > p) out.push_back(names.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

}  // namespace

// Group layout: attribute "scalars" (the names, space-separated) with dataset "scalar_values" in
// that order; attribute "series" (names) with one dataset per series. Rank 0 writes the rows.
void SavedState::write(CheckpointWriter &w, const std::string &group) const {
  int rank = 0;
  MPI_Comm_rank(w.comm(), &rank);
  w.group(group);
  std::string names;
  std::vector<double> values;
  for (const auto &[key, value] : scalars) {
    names += (names.empty() ? "" : " ") + key;
    values.push_back(value);
  }
  w.attribute(group, "scalars", names);
  w.write(group + "/scalar_values", rank == 0 ? values : std::vector<double>());
  names.clear();
  for (const auto &[key, v] : series) {
    w.write(group + "/" + key, rank == 0 ? v : std::vector<double>());
    names += (names.empty() ? "" : " ") + key;
  }
  w.attribute(group, "series", names);
}

SavedState SavedState::read(const CheckpointReader &r, const std::string &group) {
  SavedState s;
  const std::vector<std::string> keys = split_names(r.string_attribute(group, "scalars"));
  std::vector<double> values;
  const std::string vpath = group + "/scalar_values";
  r.read(vpath, 0, r.rows(vpath, 1), 1, values);
  r.check(values.size() != keys.size() ? "is corrupt: '" + group + "' has " + std::to_string(keys.size()) +
                                             " scalar names but " + std::to_string(values.size()) + " values"
                                       : "");
  for (std::size_t k = 0; k < keys.size(); ++k) s.scalars[keys[k]] = values[k];
  for (const std::string &key : split_names(r.string_attribute(group, "series"))) {
    const std::string path = group + "/" + key;
    r.read(path, 0, r.rows(path, 1), 1, s.series[key]);
  }
  return s;
}

StudyPosition read_study_position(const CheckpointReader &r) {
  r.check(r.has("study") ? ""
                         : "has no stage position (group 'study'): it is not a checkpoint of this study");
  StudyPosition p;
  p.resumed = true;
  p.stage = static_cast<int>(r.int_attribute("study", "stage"));
  p.stage_start_step = r.int_attribute("study", "stage_start_step");
  p.stage_start_time = r.real_attribute("study", "stage_start_time");
  p.stage_state = SavedState::read(r, "study/stage");
  return p;
}

RunLoopOptions read_run_loop_options(MPI_Comm comm, const DemOptions &dem) {
  RunLoopOptions o;
  read_options(comm, "Run loop of the staged studies",
               {{"-progress_seconds", "Wall time between progress lines", "s", &o.progress_seconds,
                 Range::greater_than(0)}});
  o.output_every = dem.output_every;
  o.fe_output = false;
  return o;
}

RunLoopOptions read_run_loop_options(MPI_Comm comm, const DemOptions &dem, const FeOptions &fe) {
  RunLoopOptions o = read_run_loop_options(comm, dem);
  o.fe_output = fe.output;
  return o;
}

StudyRun::StudyRun(MPI_Comm comm, std::string out_dir, DemSystem &dem, Checkpointing &checkpoints,
                   RunLoopOptions options)
    : comm_(comm),
      out_dir_(std::move(out_dir)),
      dem_(dem),
      checkpoints_(checkpoints),
      o_(options),
      particle_snapshots_(out_dir_),
      fe_snapshots_(out_dir_, "geogrid") {
  MPI_Comm_rank(comm_, &rank_);
}

void StudyRun::attach(Coupling *coupling, FeModel *model, DynamicRelaxation *relaxation) {
  coupling_ = coupling;
  model_ = model;
  relaxation_ = relaxation;
}

std::int64_t StudyRun::stage_steps() const {
  return dem_.step_count() - stage_start_step_;
}

double StudyRun::stage_time() const {
  return dem_.time() - stage_start_time_;
}

double StudyRun::stage_wall_seconds() const {
  return MPI_Wtime() - stage_wall_start_;
}

void StudyRun::snapshot() {
  if (dem_.step_count() == snapshot_step_) return;
  snapshot_step_ = dem_.step_count();
  const double t0 = MPI_Wtime();
  particle_snapshots_.write(dem_);
  if (model_ != nullptr && o_.fe_output) fe_snapshots_.write(*model_, dem_.time(), dem_.step_count());
  output_seconds_ += MPI_Wtime() - t0;
}

int StudyRun::run(Study &study, const StudyPosition &from) {
  if (from.resumed) {
    particle_snapshots_.resume(comm_, dem_.step_count());
    fe_snapshots_.resume(comm_, dem_.step_count());
  }
  int ran = 0;
  for (int k = from.resumed ? from.stage : 0;; ++k) {
    std::unique_ptr<Stage> stage = study.stage(k);
    if (!stage) break;
    stage_index_ = k;
    const bool resuming = from.resumed && k == from.stage;
    if (resuming) {
      stage_start_step_ = from.stage_start_step;
      stage_start_time_ = from.stage_start_time;
      stage->load(from.stage_state);
    } else {
      stage_start_step_ = dem_.step_count();
      stage_start_time_ = dem_.time();
      stage->begin(*this);
    }
    stage_wall_start_ = last_line_ = MPI_Wtime();
    line_step_ = dem_.step_count();
    if (rank_ == 0) {
      std::printf("[%s] stage %d: %s%s\n", study.name().c_str(), k, stage->label().c_str(),
                  resuming ? " (resumed)" : "");
      std::fflush(stdout);
    }
    // Built once per stage (a std::function of three pointers allocates).
    const CheckpointSections sections = [this, &study, s = stage.get()](CheckpointWriter &w) {
      const std::string note = study.save(w);
      w.group("study");
      w.attribute("study", "stage", static_cast<std::int64_t>(stage_index_));
      w.attribute("study", "stage_label", s->label());
      w.attribute("study", "stage_start_step", stage_start_step_);
      w.attribute("study", "stage_start_time", stage_start_time_);
      SavedState state;
      s->save(state);
      state.write(w, "study/stage");
      // The position first: a module's note may end a line that scripts read.
      return "stage " + std::to_string(stage_index_) + " (" + s->label() + "); " + note;
    };
    const bool over = stage->last_step() >= 0 && dem_.step_count() >= stage->last_step();
    StageStatus status = over ? StageStatus::done : StageStatus::running;
    MPI_Barrier(comm_);
    const double loop_start = MPI_Wtime(), output0 = output_seconds_, checkpoint0 = checkpoints_.seconds();
    while (status == StageStatus::running) status = step(*stage, study, sections);
    MPI_Barrier(comm_);
    stepping_seconds_ +=
        MPI_Wtime() - loop_start - (output_seconds_ - output0) - (checkpoints_.seconds() - checkpoint0);
    progress_line(*stage, study.name());
    stage->end(*this, status);
    if (measurements_ != nullptr) measurements_->at_stage_end(stage->label(), dem_);
    JsonObject entry;
    entry.set("label", stage->label());
    entry.set("steps", stage_steps());
    entry.set("simulated_seconds", stage_time());
    entry.set("wall_seconds", MPI_Wtime() - stage_wall_start_);
    entry.set("status", status == StageStatus::done ? "done" : "failed");
    if (status == StageStatus::failed) entry.set("failure", stage->failure());
    stage_report_.set(std::to_string(k), entry);
    ++ran;
    const bool go_on = study.stage_finished(*this, k, *stage, status);
    if (!go_on) break;
  }
  return ran;
}

StageStatus StudyRun::step(Stage &stage, Study &study, const CheckpointSections &sections) {
  dem_.step();
  if (coupling_ != nullptr) coupling_->after_dem_step();
  const StageStatus status = stage.after_step(*this);
  const std::int64_t step = dem_.step_count();
  if (o_.output_every > 0 && step % o_.output_every == 0) snapshot();
  // Progress: rank 0's clock decides, every 50 steps, for every rank (the line's measurements are
  // collective). Not on a stage's last step: the loop prints the stage's last line then.
  if (status == StageStatus::running && step % 50 == 0) {
    int due = rank_ == 0 && MPI_Wtime() - last_line_ >= o_.progress_seconds;
    MPI_Bcast(&due, 1, MPI_INT, 0, comm_);
    if (due) progress_line(stage, study.name());
  }
  // The step a stage with its own stop rule ended on is no stage's: a checkpoint due then waits
  // for the next step. A stage that ends at a given step of the run needs no wait (resumed there,
  // it ends without stepping), and the run's last checkpoint is written on its last step.
  checkpoints_.after_step(step, dem_.time(), sections,
                          status != StageStatus::running && stage.last_step() < 0);
  return status;
}

// "[dem] step 1000/2000  final (+1000)  t = 2.000000e-02 s  <stage's note>  4012 steps/s  stage ETA
// 0 s": the step first (with the stage's last step, if it has one), then the stage and its steps.
void StudyRun::progress_line(Stage &stage, const std::string &tag) {
  const std::string note = stage.progress(*this);
  const double now = MPI_Wtime();
  const std::int64_t step = dem_.step_count(), last = stage.last_step();
  const double rate = (step - line_step_) / std::max(1e-9, now - last_line_);
  double eta = -1;
  if (last < 0)
    eta = stage.eta_seconds(rate);
  else if (step >= last)
    eta = 0;
  else if (rate > 0)
    eta = (last - step) / rate;
  last_line_ = now;
  line_step_ = step;
  if (rank_ != 0) return;
  char last_text[32] = "", eta_text[64] = "";
  if (last >= 0) std::snprintf(last_text, sizeof last_text, "/%lld", static_cast<long long>(last));
  if (eta >= 0) std::snprintf(eta_text, sizeof eta_text, "  stage ETA %.0f s", eta);
  std::printf("[%s] step %lld%s  %s (+%lld)  t = %.6e s  %s  %.0f steps/s%s\n", tag.c_str(),
              static_cast<long long>(step), last_text, stage.label().c_str(),
              static_cast<long long>(stage_steps()), dem_.time(), note.c_str(), rate, eta_text);
  std::fflush(stdout);
}

}  // namespace fedem
