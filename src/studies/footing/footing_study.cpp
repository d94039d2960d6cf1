// The strip footing on (geogrid-reinforced) sand (the paper's study A): `-study footing`.
//
// Stages:
//   packing       (only without a saved packing) the multilayer gravitational packing with the
//                 -fe_grid_layers sheets at u and u + h below the surface (packing.hpp), saved to
//                 -pack_file for later runs;
//   release       the run's materials (Table 1: friction on), the sheets released (free to deform),
//                 the rigid rough footing placed on the surface under the servo at the seating
//                 pressure, until both domains and the footing are at rest;
//   q = X kPa     the servo's target raised by the increment; held until the DE unbalanced-force
//                 ratio and the FE residual are below their tolerances, the footing has stopped and
//                 the servo holds the target; then (q, s) is recorded and the next increment starts.
// The loading ends at failure (an increment under which the footing settles on by more than
// -footing_failure_settlement x B without reaching equilibrium, or does not settle within its
// step cap), or at the settlement or pressure limit. The increment halves (down to
// -footing_min_increment) after an increment other than the first that settled more than
// -footing_refine_settlement x B, so the curve is finer near failure (the first increment also
// beds the footing in). The bearing capacity is the largest pressure held in
// equilibrium.
//
// The footing is a DEM body (a solid cuboid, dem/body.hpp), not FE: it is rigid, so a body is exact
// and costs one face test per nearby particle, where FE bricks would need facets, an FE solve and a
// stiffness far above the soil's.
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/coupled_checkpoint.hpp"
#include "app/dem_checkpoint.hpp"
#include "app/equilibrium.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "app/study_run.hpp"
#include "coupling/coupling_options.hpp"
#include "dem/dem_options.hpp"
#include "fem/fe_options.hpp"
#include "io/json.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "mpi/reduce.hpp"
#include "studies/common/fe_bodies.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/common/packing.hpp"
#include "studies/common/sheet_count.hpp"
#include "studies/footing/footing.hpp"

namespace fedem {

namespace {

PetscErrorCode read_all(MPI_Comm comm, FootingOptions &f, long long &check_every, long long &max_steps) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Strip footing study (-footing_)", "");
  PetscCall(opt_real(PetscOptionsObject, "-footing_width", "Footing width B along x (m)", &f.width));
  PetscCall(opt_real(PetscOptionsObject, "-footing_length",
                     "Footing length along y (m); 0: the box's width (plane strain)", &f.length));
  PetscCall(opt_real(PetscOptionsObject, "-footing_height", "Footing thickness (m)", &f.height));
  PetscCall(opt_real(PetscOptionsObject, "-footing_center_x",
                     "Footing centre along x (m); < 0: the box's centre", &f.center_x));
  PetscCall(opt_real(PetscOptionsObject, "-footing_friction", "Friction of the footing's faces (-): rough",
                     &f.friction));
  PetscCall(opt_real(PetscOptionsObject, "-footing_u", "Depth of the top geogrid below the footing base (m)",
                     &f.u));
  PetscCall(opt_real(PetscOptionsObject, "-footing_h", "Vertical spacing of the geogrids (m)", &f.h));
  PetscCall(opt_real(PetscOptionsObject, "-footing_seat_pressure",
                     "Servo pressure while the footing is seated, before the first increment (Pa)",
                     &f.seat_pressure));
  PetscCall(opt_real(PetscOptionsObject, "-footing_increment", "Load increment (Pa)", &f.increment));
  PetscCall(opt_real(PetscOptionsObject, "-footing_min_increment", "Smallest load increment (Pa)",
                     &f.min_increment));
  PetscCall(opt_real(PetscOptionsObject, "-footing_refine_settlement",
                     "An increment settling more than this x B halves the next increments (-; not the first)",
                     &f.refine_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_failure_settlement",
                     "Failure: one increment settles on by more than this x B without equilibrium (-)",
                     &f.failure_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_settlement", "Stop at this settlement / B (-)",
                     &f.max_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_pressure",
                     "Largest pressure applied: the loading stops once it is held (Pa)", &f.max_pressure));
  PetscCall(opt_real(PetscOptionsObject, "-footing_gain", "Servo gain (-), in (0, 1]", &f.gain));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_speed",
                     "Fastest footing motion the servo may ask for (m/s)", &f.max_speed));
  PetscCall(opt_real(PetscOptionsObject, "-footing_tolerance",
                     "Equilibrium: DE unbalanced-force ratio below this (-)", &f.rule.unbalanced));
  PetscCall(opt_real(PetscOptionsObject, "-footing_fe_tolerance",
                     "Equilibrium: FE residual ratio below this (-); 0: not checked", &f.rule.fe_residual));
  PetscCall(opt_real(PetscOptionsObject, "-footing_rest_speed",
                     "Equilibrium: the footing moves slower than this (m/s)", &f.rest_speed));
  PetscCall(opt_real(PetscOptionsObject, "-footing_pressure_tolerance",
                     "Equilibrium: the measured pressure within this fraction of the target (-)",
                     &f.pressure_tolerance));
  PetscCall(opt_int(PetscOptionsObject, "-footing_check_every", "DE steps between equilibrium checks",
                    &check_every));
  PetscCall(opt_int(PetscOptionsObject, "-footing_max_steps",
                    "DE steps an increment may take; more is failure (the release stage: an error)",
                    &max_steps));
  PetscCall(opt_real(PetscOptionsObject, "-footing_field_pressure",
                     "The geogrid fields at this pressure are kept apart (Pa)", &f.field_pressure));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

FootingOptions read_footing_options(MPI_Comm comm) {
  FootingOptions f;
  long long check_every = f.rule.check_every, max_steps = f.rule.max_steps;
  FEDEM_PETSC_ALL(read_all(comm, f, check_every, max_steps));
  OptionErrors e;
  e.require(f.width > 0, "-footing_width must be > 0 (m)");
  e.require(f.length >= 0, "-footing_length must be >= 0 (m)");
  e.require(f.height > 0, "-footing_height must be > 0 (m)");
  e.require(f.friction >= 0, "-footing_friction must be >= 0");
  e.require(f.u > 0 && f.h > 0, "-footing_u and -footing_h must be > 0 (m)");
  e.require(f.seat_pressure >= 0, "-footing_seat_pressure must be >= 0 (Pa)");
  e.require(f.increment > 0, "-footing_increment must be > 0 (Pa)");
  e.require(f.min_increment > 0 && f.min_increment <= f.increment,
            "-footing_min_increment must be in (0, -footing_increment]");
  e.require(f.refine_settlement > 0, "-footing_refine_settlement must be > 0");
  e.require(f.failure_settlement > 0, "-footing_failure_settlement must be > 0");
  e.require(f.max_settlement > 0, "-footing_max_settlement must be > 0");
  e.require(f.max_pressure > 0, "-footing_max_pressure must be > 0 (Pa)");
  e.require(f.gain > 0 && f.gain <= 1, "-footing_gain must be in (0, 1]");
  e.require(f.max_speed > 0, "-footing_max_speed must be > 0 (m/s)");
  e.require(f.rule.unbalanced > 0, "-footing_tolerance must be > 0");
  e.require(f.rule.fe_residual >= 0, "-footing_fe_tolerance must be >= 0");
  e.require(f.rest_speed > 0, "-footing_rest_speed must be > 0 (m/s)");
  e.require(f.pressure_tolerance > 0 && f.pressure_tolerance < 1,
            "-footing_pressure_tolerance must be in (0, 1)");
  e.require(check_every >= 1, "-footing_check_every must be >= 1");
  e.require(max_steps >= 1, "-footing_max_steps must be >= 1");
  e.throw_if_any();
  f.rule.check_every = check_every;
  f.rule.max_steps = max_steps;
  return f;
}

// ---- the study ---------------------------------------------------------------------------------

namespace {

// One row of the load-settlement curve, kept flat in the study's state (series "curve"): q, sigma,
// s, converged, steps, unbalanced, fe residual, wall s, increment, footing speed, the DE step of
// the record (the snapshot files of the increment carry it in their names).
constexpr int kCurveWidth = 11;
// One row of geogrid_profiles.csv (series "profiles").
constexpr int kProfileWidth = 5;  // q, sheet, max downward displacement, max Sxx, min Sxx

class FootingStudy;

// The release stage (target = the seating pressure) and the load increments (target = q).
class FootingStage : public Stage {
 public:
  FootingStage(FootingStudy &study, std::string label, double target, bool release);
  void begin(StudyRun &run) override;
  StageStatus after_step(StudyRun &run) override;
  void end(StudyRun &run, StageStatus status) override;
  std::string failure() const override { return failure_; }
  std::string progress(StudyRun &run) override;
  double eta_seconds(double rate) const override { return watch_.eta_seconds(rate); }
  void save(SavedState &s) const override;
  void load(const SavedState &s) override;
  double target() const { return target_; }
  bool release() const { return release_; }
  double sigma() const { return sigma_; }
  // The footing's speed over the last check interval (m/s).
  double speed() const { return speed_; }
  const EquilibriumWatch &watch() const { return watch_; }
  double start_settlement() const { return s_start_; }

 private:
  FootingStudy &study_;
  double target_;
  bool release_;
  EquilibriumWatch watch_;
  double s_start_ = 0, s_check_ = 0, sigma_ = 0, speed_ = 0;
  std::string failure_;
};

class FootingStudy : public Study {
 public:
  FootingStudy(const std::string &out_dir, const DemOptions &o, const FeOptions &fe, const CouplingParams &cp,
               const PackOptions &po, const FootingOptions &f, DemSystem &dem, Checkpointing &ck,
               RunSummary &summary);
  std::string name() const override { return "footing"; }
  std::unique_ptr<Stage> stage(int index) override;
  bool stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) override;
  std::string save(CheckpointWriter &w) override;

  // Collective: sets everything up (a fresh run or a resumed one); returns where to start.
  StudyPosition start(StudyRun &run);
  // The DEM state's rebuild count once set up (a packing file's or a checkpoint's state carries
  // its own): the summary reports the rebuilds of this run.
  void mark_start() { rebuilds_at_start_ = dem_.rebuild_count(); }
  void finish(StudyRun &run);

  // --- what the stages use ---
  const FootingOptions &f() const { return f_; }
  int footing() const { return footing_; }
  double area() const { return width_y_ * f_.width; }
  // Settlement since the footing was seated (m, positive downwards).
  double settlement() const { return -(dem_.body(footing_).displacement.z - seated_dz_); }
  void place_footing(StudyRun &run);
  void release_sheets(StudyRun &run);
  BodyMotion servo(double target) const;

 private:
  void write_curves(StudyRun &run);
  void record_profiles(StudyRun &run, double q);
  void add_curve_steps(std::int64_t next_stage_start);
  void add_footing_body(double base_z);
  // Table 1 for the loading: the run's particle and wall materials and damping (-dem_*).
  void use_run_materials();
  Vec3 gravity() const { return o_.params.gravity; }

  const DemOptions &o_;
  FeOptions fe_;
  CouplingParams cp_;
  PackOptions po_;
  FootingOptions f_;
  DemSystem &dem_;
  Checkpointing &ck_;
  RunSummary &summary_;
  std::unique_ptr<Packing> packing_;
  std::unique_ptr<FeBodies> fe_bodies_;
  int pack_stages_ = 0;
  std::string pack_path_;
  double width_y_ = 0, center_x_ = 0, center_y_ = 0;
  // State (checkpointed in group "footing"):
  int footing_ = -1;      // the footing's body index, once placed
  double base_z_ = 0;     // the footing's base when placed (m)
  double seated_dz_ = 0;  // its vertical displacement when seated (m)
  double q_next_ = 0, dq_ = 0, q_held_ = 0;
  bool released_ = false, finished_ = false, failed_ = false;
  std::vector<double> curve_, profiles_;
  std::int64_t rebuilds_at_start_ = 0;
};

FootingStage::FootingStage(FootingStudy &study, std::string label, double target, bool release)
    : Stage(std::move(label)), study_(study), target_(target), release_(release), watch_(study.f().rule) {}

void FootingStage::begin(StudyRun &run) {
  if (release_) {
    study_.release_sheets(run);
    study_.place_footing(run);
  }
  run.dem().set_body_motion(study_.footing(), study_.servo(target_));
  s_start_ = s_check_ = study_.settlement();
}

StageStatus FootingStage::after_step(StudyRun &run) {
  const std::int64_t steps = run.stage_steps();
  if (!watch_.due(steps)) return StageStatus::running;
  DemSystem &dem = run.dem();
  const FootingOptions &f = study_.f();
  const BodyLoad load = dem.body_load(study_.footing());
  sigma_ = dem.body(study_.footing()).servo_pressure(load);
  const double s = study_.settlement();
  speed_ = std::fabs(s - s_check_) / (static_cast<double>(watch_.rule().check_every) * dem.dt());
  s_check_ = s;
  const bool equilibrium = watch_.met(run);
  const double scale = std::max(target_, f.increment);
  const bool held = std::fabs(sigma_ - target_) <= f.pressure_tolerance * scale;
  if (equilibrium && held && speed_ < f.rest_speed) return StageStatus::done;
  if (!release_ && s - s_start_ > f.failure_settlement * f.width) {
    char b[256];
    std::snprintf(
        b, sizeof b,
        "%s: the footing settled %.2f mm (%.3f B) without reaching equilibrium: the soil has failed",
        label().c_str(), 1e3 * (s - s_start_), (s - s_start_) / f.width);
    failure_ = b;
    return StageStatus::failed;
  }
  if (watch_.capped(steps)) {
    // Every measure with its tolerance: the one not met is the one to look at (the FE residual
    // too, which the equilibrium needs as much as the DE ratio).
    char b[512];
    std::snprintf(
        b, sizeof b,
        "%s: no equilibrium within %lld steps (%s, footing at %.2e m/s (rest %.1e), pressure %.4g kPa "
        "(target %.4g))%s",
        label().c_str(), static_cast<long long>(watch_.rule().max_steps), watch_.progress().c_str(), speed_,
        f.rest_speed, 1e-3 * sigma_, 1e-3 * target_,
        release_ ? ": raise -footing_max_steps or the tolerances" : "");
    failure_ = b;
    return StageStatus::failed;
  }
  return StageStatus::running;
}

void FootingStage::end(StudyRun &run, StageStatus status) {
  if (release_ && status == StageStatus::failed)
    throw Error("the footing could not be seated: " + failure_, true);
}

std::string FootingStage::progress(StudyRun &run) {
  char b[200];
  std::snprintf(b, sizeof b, "pressure %.4g kPa (target %.4g), s = %.3f mm, footing %.1e m/s, ",
                1e-3 * sigma_, 1e-3 * target_, 1e3 * study_.settlement(), speed_);
  return b + watch_.progress();
}

void FootingStage::save(SavedState &s) const {
  s.scalars["s_start"] = s_start_;
  s.scalars["s_check"] = s_check_;
  s.scalars["sigma"] = sigma_;
  s.scalars["speed"] = speed_;
}

void FootingStage::load(const SavedState &s) {
  s_start_ = s.get("s_start");
  s_check_ = s.get("s_check");
  sigma_ = s.get("sigma");
  speed_ = s.get("speed");
}

}  // namespace

namespace {

FootingStudy::FootingStudy(const std::string &out_dir, const DemOptions &o, const FeOptions &fe,
                           const CouplingParams &cp, const PackOptions &po, const FootingOptions &f,
                           DemSystem &dem, Checkpointing &ck, RunSummary &summary)
    : o_(o), fe_(fe), cp_(cp), po_(po), f_(f), dem_(dem), ck_(ck), summary_(summary) {
  const Box &box = dem.params().domain;
  width_y_ = f.length > 0 ? f.length : box.hi.y - box.lo.y;
  center_x_ = f.center_x >= 0 ? f.center_x : 0.5 * (box.lo.x + box.hi.x);
  center_y_ = 0.5 * (box.lo.y + box.hi.y);
  // The sheets sit u and u + h below the surface, which the packing trims flat at -pack_top_z.
  // The grid's own placement options would be overridden: given and different, they are an error.
  const double top = po.top_z - f.u;
  const auto conflicts = [](const char *name, double given, double placed) {
    PetscBool set = PETSC_FALSE;
    FEDEM_PETSC(PetscOptionsHasName(nullptr, nullptr, name, &set));
    return set && std::fabs(given - placed) > 1e-9;
  };
  if (fe.grid_layers > 0 && (conflicts("-fe_grid_top_z", fe.grid_top_z, top) ||
                             conflicts("-fe_grid_spacing", fe.grid_spacing, f.h)))
    throw Error("-fe_grid_top_z " + std::to_string(fe.grid_top_z) + " / -fe_grid_spacing " +
                    std::to_string(fe.grid_spacing) +
                    " m: the footing study places the sheets by -footing_u and -footing_h (top sheet at " +
                    std::to_string(top) + " m, spacing " + std::to_string(f.h) +
                    " m); drop the -fe_grid options or make them agree",
                true);
  fe_.grid_top_z = top;
  fe_.grid_spacing = f.h;
  check_sheets_inside(fe_, {box.lo.x, box.lo.y, box.lo.z}, {box.hi.x, box.hi.y, box.hi.z}, "-dem_box");
  pack_path_ = pack_file_path(po, out_dir, fe.grid_layers);
  std::string bad;
  if (center_x_ - 0.5 * f.width < box.lo.x || center_x_ + 0.5 * f.width > box.hi.x ||
      width_y_ > box.hi.y - box.lo.y + 1e-12)
    bad =
        "the footing (-footing_width, -footing_length, -footing_center_x) does not fit in the box (-dem_box)";
  check_collective(dem.comm(), bad);
}

StudyPosition FootingStudy::start(StudyRun &run) {
  MPI_Comm comm = dem_.comm();
  if (ck_.restarting()) {
    const CheckpointReader &r = ck_.restart_file();
    const SavedState s = SavedState::read(r, "footing");
    pack_stages_ = static_cast<int>(s.get("pack_stages"));
    footing_ = static_cast<int>(s.get("footing", -1));
    base_z_ = s.get("base_z");
    seated_dz_ = s.get("seated_dz");
    q_next_ = s.get("q_next");
    dq_ = s.get("dq");
    q_held_ = s.get("q_held");
    released_ = s.get("released") != 0;
    finished_ = s.get("finished") != 0;
    failed_ = s.get("failed") != 0;
    curve_ = s.list("curve");
    profiles_ = s.list("profiles");
    // The rows are stored flat: a checkpoint from a fedem with other columns cannot be read as ours,
    // except the rows before the step column, whose steps follow from the stage in progress.
    const int width = static_cast<int>(s.get("curve_width", 9));
    const StudyPosition p = read_study_position(r);
    if (width == kCurveWidth - 1 && curve_.size() % width == 0) add_curve_steps(p.stage_start_step);
    if (curve_.size() % kCurveWidth != 0 || (width != kCurveWidth && width != kCurveWidth - 1))
      throw Error("checkpoint '" + r.path() + "' holds load-settlement rows of " + std::to_string(width) +
                      " numbers; this fedem keeps " + std::to_string(kCurveWidth) +
                      " (resume it with the fedem that wrote it)",
                  true);
    if (pack_stages_ > 0) packing_ = std::make_unique<Packing>(po_, o_, fe_, cp_, dem_);
    if (footing_ >= 0) add_footing_body(base_z_);
    // The materials before the state: setting them asks for a neighbour rebuild, which the
    // restored state must be able to say no to (a rebuild the interrupted run did not make
    // changes the run), and the restored particles take their masses from them.
    if (released_)
      use_run_materials();
    else if (packing_)
      packing_->set_packing_materials(true);
    read_dem_checkpoint(r, dem_);
    const int sheets = static_cast<int>(s.get("sheets"));
    if (released_ && fe_.grid_layers > 0) {
      fe_bodies_ = std::make_unique<FeBodies>(dem_, fe_, cp_, gravity(), -1, false);
      read_coupled_checkpoint(r, fe_bodies_->model(), fe_bodies_->relaxation(), fe_bodies_->coupling());
      run.attach(&fe_bodies_->coupling(), &fe_bodies_->model(), &fe_bodies_->relaxation());
    } else if (!released_ && s.get("fe") != 0) {
      packing_->rebuild_sheets(sheets, false, s.get("sheet_lift"));
      FeBodies &b = *packing_->fe();
      read_coupled_checkpoint(r, b.model(), b.relaxation(), b.coupling());
      run.attach(&b.coupling(), &b.model(), &b.relaxation());
    }
    const std::string label = r.string_attribute("study", "stage_label");  // collective
    if (run.rank() == 0)
      std::printf(
          "[checkpoint] resuming %s at step %lld (t = %.6e s), stage %d (%s), %zu increment(s) recorded\n",
          r.path().c_str(), static_cast<long long>(dem_.step_count()), dem_.time(), p.stage, label.c_str(),
          curve_.size() / kCurveWidth);
    ck_.close_restart_file();
    return p;
  }
  int exists = 0;
  if (run.rank() == 0) exists = std::filesystem::exists(pack_path_) ? 1 : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, comm);
  if (exists) {
    const PackFileInfo info = read_pack_file(comm, pack_path_, dem_);
    const std::vector<double> want = [&] {
      std::vector<double> z = fe_.layer_heights();
      std::sort(z.begin(), z.end());
      return z;
    }();
    bool same = info.sheet_levels.size() == want.size() && std::fabs(info.top_z - po_.top_z) < 1e-9;
    for (std::size_t k = 0; same && k < want.size(); ++k)
      same = std::fabs(info.sheet_levels[k] - want[k]) < 1e-9;
    if (!same)
      throw Error("packing file '" + pack_path_ + "' has " + std::to_string(info.sheet_levels.size()) +
                      " geogrid sheet(s) and its surface at z = " + std::to_string(info.top_z) +
                      " m; this run asks for " + std::to_string(want.size()) + " (-fe_grid_layers) at u = " +
                      std::to_string(f_.u) + " m, h = " + std::to_string(f_.h) + " m below -pack_top_z " +
                      std::to_string(po_.top_z) +
                      " m: give another -pack_file (a missing one is made by the run)",
                  true);
    if (run.rank() == 0)
      std::printf("[footing] packing %s: %lld particles, porosity %.4f, %zu sheet(s)\n", pack_path_.c_str(),
                  static_cast<long long>(info.particles), info.porosity, info.sheet_levels.size());
  } else {
    packing_ = std::make_unique<Packing>(po_, o_, fe_, cp_, dem_);
    pack_stages_ = packing_->stage_count();
    dem_.start_empty(0.5 * po_.sizes.max_diameter(), 0.5 * po_.sizes.mean_diameter,
                     0.5 * po_.sizes.min_diameter());
    packing_->set_packing_materials(true);
    if (run.rank() == 0)
      std::printf("[footing] no packing at %s: the run makes it (%d stages)\n", pack_path_.c_str(),
                  pack_stages_);
  }
  return StudyPosition{};
}

std::unique_ptr<Stage> FootingStudy::stage(int index) {
  if (index < pack_stages_) return packing_->stage(index);
  if (index == pack_stages_) return std::make_unique<FootingStage>(*this, "release", f_.seat_pressure, true);
  if (finished_) return nullptr;
  char label[64];
  std::snprintf(label, sizeof label, "q = %.4g kPa", 1e-3 * q_next_);
  return std::make_unique<FootingStage>(*this, label, q_next_, false);
}

void FootingStudy::release_sheets(StudyRun &run) {
  if (packing_) packing_->rebuild_sheets(0, false);
  run.attach(nullptr, nullptr, nullptr);
  use_run_materials();
  if (fe_.grid_layers > 0) {
    fe_bodies_ = std::make_unique<FeBodies>(dem_, fe_, cp_, gravity(), -1, true);
    fe_bodies_->coupling().hold(false);
    run.attach(&fe_bodies_->coupling(), &fe_bodies_->model(), &fe_bodies_->relaxation());
  }
  released_ = true;
}

void FootingStudy::use_run_materials() {
  dem_.set_particle_materials(o_.materials);
  dem_.set_body_material(0, o_.wall_materials.at(0));
  // The packing's damping (-pack_damping) ends with the packing, as its friction does.
  dem_.set_damping(o_.params.damping);
}

void FootingStudy::add_footing_body(double base_z) {
  Wall face;
  face.name = "footing";
  face.shape = FaceShape::cuboid;
  face.point = {center_x_, center_y_, base_z + 0.5 * f_.height};
  face.half = {0.5 * f_.width, 0.5 * width_y_, 0.5 * f_.height};
  Material m = o_.materials.at(0);
  m.friction = f_.friction;
  footing_ = dem_.add_body("footing", {face}, m, face.point);
}

void FootingStudy::place_footing(StudyRun &run) {
  // The base goes on the highest particle top under the footprint.
  const ParticleStore &p = dem_.particles();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (std::fabs(p.x[i].x - center_x_) < 0.5 * f_.width + p.r[i] &&
        std::fabs(p.x[i].y - center_y_) < 0.5 * width_y_ + p.r[i])
      top = std::max(top, p.x[i].z + p.r[i]);
  top = global_max(dem_.comm(), top);
  if (!std::isfinite(top)) throw Error("no particle under the footing: is the sample empty?", true);
  base_z_ = top;
  add_footing_body(base_z_);
  seated_dz_ = 0;
  dem_.reset_reference_positions();
  if (run.rank() == 0)
    std::printf("[footing] footing B = %.4g m x %.4g m placed on the surface at z = %.5f m\n", f_.width,
                width_y_, base_z_);
}

BodyMotion FootingStudy::servo(double target) const {
  BodyMotion m;
  m.kind = MotionKind::servo;
  m.axis = {0, 0, -1};
  m.target = target;
  m.area = area();
  m.gain = f_.gain;
  m.max_step = f_.max_speed * dem_.dt();
  return m;
}

bool FootingStudy::stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) {
  if (index < pack_stages_) {
    if (status == StageStatus::failed) throw Error(stage.failure(), true);
    if (index == pack_stages_ - 1) {
      const PackFileInfo info = finish_packing(run, *packing_, pack_path_, summary_);
      if (run.rank() == 0)
        std::printf("[footing] packing saved to %s: %lld particles, porosity %.4f\n", pack_path_.c_str(),
                    static_cast<long long>(info.particles), info.porosity);
    }
    return true;
  }
  auto &fs = static_cast<FootingStage &>(stage);
  if (fs.release()) {
    seated_dz_ = dem_.body(footing_).displacement.z;
    dq_ = f_.increment;
    q_next_ = std::min(f_.increment, f_.max_pressure);
    write_curves(run);
    return true;
  }
  const double s = settlement(), q = fs.target();
  const bool done = status == StageStatus::done;
  const double row[kCurveWidth] = {q,
                                   fs.sigma(),
                                   s,
                                   done ? 1.0 : 0.0,
                                   static_cast<double>(run.stage_steps()),
                                   fs.watch().unbalanced(),
                                   fs.watch().fe_residual(),
                                   run.stage_wall_seconds(),
                                   static_cast<double>(index - pack_stages_),
                                   fs.speed(),
                                   static_cast<double>(dem_.step_count())};
  curve_.insert(curve_.end(), row, row + kCurveWidth);
  run.snapshot();
  if (done) {
    q_held_ = q;
    record_profiles(run, q);
    // The first increment also beds the footing into the loose grains of the surface: its
    // settlement is no sign of failure, and halving on it would halve every increment after.
    const bool first = index == pack_stages_ + 1;
    if (!first && s - fs.start_settlement() > f_.refine_settlement * f_.width)
      dq_ = std::max(0.5 * dq_, f_.min_increment);
    q_next_ = q + dq_;
    if (q < f_.field_pressure && q_next_ > f_.field_pressure) q_next_ = f_.field_pressure;
    // The last increment ends on the cap: no pressure beyond -footing_max_pressure is applied.
    q_next_ = std::min(q_next_, f_.max_pressure);
    finished_ = s >= f_.max_settlement * f_.width || q >= f_.max_pressure;
  } else {
    failed_ = finished_ = true;
    if (run.rank() == 0) std::printf("[footing] %s\n", fs.failure().c_str());
  }
  write_curves(run);
  return !finished_;
}

void FootingStudy::record_profiles(StudyRun &run, double q) {
  if (!fe_bodies_) return;
  FeModel &model = fe_bodies_->model();
  const FeMesh &mesh = model.mesh();
  std::vector<double> x;
  model.current_positions(x);
  const std::vector<hex8::Stress> stress = model.element_stress();
  const std::vector<int> &groups = fe_bodies_->sheet_groups();
  // Per sheet: max downward displacement, max Sxx, -(min Sxx): one max reduction.
  std::vector<double> v(3 * groups.size(), -std::numeric_limits<double>::max());
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    const auto it = std::find(groups.begin(), groups.end(), mesh.cell_group(c));
    if (it == groups.end()) continue;
    const std::size_t k = static_cast<std::size_t>(it - groups.begin());
    for (int a = 0; a < 8; ++a) {
      const PetscInt n = mesh.cell_nodes(c)[a];
      v[3 * k] = std::max(v[3 * k], -(x[3 * n + 2] - mesh.reference_position(n)[2]));
    }
    v[3 * k + 1] = std::max(v[3 * k + 1], stress[c].sxx);
    v[3 * k + 2] = std::max(v[3 * k + 2], -stress[c].sxx);
  }
  max_over_ranks(run.comm(), v.data(), static_cast<int>(v.size()));
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const double row[kProfileWidth] = {q, static_cast<double>(k), v[3 * k], v[3 * k + 1], -v[3 * k + 2]};
    profiles_.insert(profiles_.end(), row, row + kProfileWidth);
  }
}

// The rows of a checkpoint written before the curve kept each row's DE step: the stage in
// progress began on the step the last row was recorded, and each row's step is the next row's
// less the next row's own steps.
void FootingStudy::add_curve_steps(std::int64_t next_stage_start) {
  constexpr int w = kCurveWidth - 1;
  const std::size_t n = curve_.size() / w;
  std::vector<double> rows(n * kCurveWidth);
  double step = static_cast<double>(next_stage_start);
  for (std::size_t k = n; k-- > 0;) {
    std::copy(curve_.begin() + static_cast<std::ptrdiff_t>(k * w),
              curve_.begin() + static_cast<std::ptrdiff_t>((k + 1) * w),
              rows.begin() + static_cast<std::ptrdiff_t>(k * kCurveWidth));
    rows[k * kCurveWidth + w] = step;
    step -= curve_[k * w + 4];  // the row's steps
  }
  curve_.swap(rows);
}

void FootingStudy::write_curves(StudyRun &run) {
  if (run.rank() != 0) return;
  std::string t =
      "# strip footing load-settlement curve (fedem -study footing); B = " + std::to_string(f_.width) +
      " m; settlement from the seated footing; converged = 1 for an increment held in equilibrium\n"
      "pressure_kPa,settlement_mm,s_over_B,measured_pressure_kPa,converged,steps,unbalanced_force_ratio,"
      "fe_residual_ratio,wall_seconds,increment,footing_speed_m_s,step\n";
  char b[320];
  for (std::size_t k = 0; k + kCurveWidth <= curve_.size(); k += kCurveWidth) {
    const double *r = &curve_[k];
    std::snprintf(b, sizeof b, "%.6g,%.6g,%.6g,%.6g,%d,%lld,%.4e,%.4e,%.2f,%d,%.4e,%lld\n", 1e-3 * r[0],
                  1e3 * r[2], r[2] / f_.width, 1e-3 * r[1], static_cast<int>(r[3]),
                  static_cast<long long>(r[4]), r[5], r[6], r[7], static_cast<int>(r[8]), r[9],
                  static_cast<long long>(r[10]));
    t += b;
  }
  write_file_atomic(run.out_dir() + "/load_settlement.csv", t);
  if (fe_.grid_layers == 0) return;
  std::string g =
      "# geogrid maxima per sheet at each converged increment; sheet 0 is the lowest\n"
      "pressure_kPa,sheet,max_downward_displacement_mm,max_sxx_MPa,min_sxx_MPa\n";
  for (std::size_t k = 0; k + kProfileWidth <= profiles_.size(); k += kProfileWidth) {
    const double *r = &profiles_[k];
    std::snprintf(b, sizeof b, "%.6g,%d,%.6g,%.6g,%.6g\n", 1e-3 * r[0], static_cast<int>(r[1]), 1e3 * r[2],
                  1e-6 * r[3], 1e-6 * r[4]);
    g += b;
  }
  write_file_atomic(run.out_dir() + "/geogrid_profiles.csv", g);
}

std::string FootingStudy::save(CheckpointWriter &w) {
  std::string note = write_dem_checkpoint(w, dem_);
  FeBodies *b = released_ ? fe_bodies_.get() : (packing_ ? packing_->fe() : nullptr);
  if (b != nullptr) note += "; " + write_coupled_checkpoint(w, b->model(), b->relaxation(), b->coupling());
  SavedState s;
  s.scalars["pack_stages"] = pack_stages_;
  s.scalars["footing"] = footing_;
  s.scalars["base_z"] = base_z_;
  s.scalars["seated_dz"] = seated_dz_;
  s.scalars["q_next"] = q_next_;
  s.scalars["dq"] = dq_;
  s.scalars["q_held"] = q_held_;
  s.scalars["released"] = released_;
  s.scalars["finished"] = finished_;
  s.scalars["failed"] = failed_;
  s.scalars["sheets"] = b != nullptr ? b->sheets() : 0;
  s.scalars["fe"] = b != nullptr;
  s.scalars["sheet_lift"] = !released_ && packing_ ? packing_->sheet_lift() : 0.0;
  s.scalars["curve_width"] = kCurveWidth;
  s.series["curve"] = curve_;
  s.series["profiles"] = profiles_;
  s.write(w, "footing");
  return note;
}

void FootingStudy::finish(StudyRun &run) {
  const DemCounts c = dem_.counts();
  summary_.set("study", "footing");
  summary_.set("bearing_capacity_kPa", 1e-3 * q_held_);
  summary_.set("failure_reached", failed_);
  summary_.set("footing_width_m", f_.width);
  summary_.set("footing_center_x_m", center_x_);
  summary_.set("footing_area_m2", area());
  summary_.set("final_settlement_mm", footing_ >= 0 ? 1e3 * settlement() : 0.0);
  summary_.set("increments", static_cast<std::int64_t>(curve_.size() / kCurveWidth));
  summary_.set("particles", c.particles);
  summary_.set("contacts", c.contacts);
  summary_.set("geogrid_sheets", static_cast<std::int64_t>(fe_.grid_layers));
  if (fe_bodies_) {
    summary_.set("fe_cells", static_cast<std::int64_t>(fe_bodies_->mesh().global_cells()));
    summary_.set("facets_held", fe_bodies_->coupling().held_facets_total());
    summary_.set("fe_mass_scale", fe_bodies_->model().mass_scale());
    summary_.set("fe_substeps", static_cast<std::int64_t>(fe_bodies_->coupling().substeps()));
    for (const PhaseTimer *t : fe_bodies_->coupling().timers()) summary_.phase(t->name(), t->seconds(), true);
  }
  summary_.set("dt", dem_.dt());
  // For tuning -dem_skin: this run's rebuilds (since the start or the restart; the packing
  // stages' too when the run makes its packing).
  summary_.set("neighbor_rebuilds", dem_.rebuild_count() - rebuilds_at_start_);
  summary_.set("packing_file", pack_path_);
  // The sheets' fields at -footing_field_pressure: the file of that increment's row (held), named by
  // its step; found from the curve, so a resumed run names it too.
  for (std::size_t k = 0; fe_.grid_layers > 0 && k + kCurveWidth <= curve_.size(); k += kCurveWidth) {
    const double *r = &curve_[k];
    if (r[3] != 1.0 || std::fabs(r[0] - f_.field_pressure) >= 1e-6 * f_.field_pressure) continue;
    char name[64];
    std::snprintf(name, sizeof name, "geogrid_%09lld.h5", static_cast<long long>(r[10]));
    summary_.set("geogrid_fields_at_field_pressure", std::string(name));
  }
  if (run.rank() == 0) {
    if (failed_)
      std::printf("[footing] done: bearing capacity %.4g kPa (the last pressure held; %s)\n", 1e-3 * q_held_,
                  "the next increment failed");
    else
      std::printf("[footing] done: no failure up to %.4g kPa and s = %.2f mm (the limits)\n", 1e-3 * q_held_,
                  footing_ >= 0 ? 1e3 * settlement() : 0.0);
  }
}

}  // namespace

void run_footing_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  const FeOptions fe = read_fe_options(ctx.comm);
  CouplingParams cp = read_coupling_options(ctx.comm).params;
  cp.substeps = fe.substeps;
  cp.subcycles = fe.subcycles;
  const PackOptions po = read_pack_options(ctx.comm);
  const FootingOptions f = read_footing_options(ctx.comm);
  const FrameOptions fo = read_frame_options(ctx.comm, o, &fe);
  if (ctx.help) return;
  reject_option("-dem_steps",
                "does not apply to -study footing: the loading runs to failure, -footing_max_settlement or "
                "-footing_max_pressure (-footing_max_steps caps one increment)");
  check_leftover_options(ctx.comm);

  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, fe.grid_layers), fo, o,
                   std::numeric_limits<std::int64_t>::max());
  FootingStudy study(frame.out_dir(), o, fe, cp, po, f, frame.dem, frame.checkpoints, frame.summary);
  const StudyPosition from = study.start(frame.run_loop);
  study.mark_start();
  frame.setup_done();
  frame.summary.phase("stages", frame.run(study, from, "Footing"));
  study.finish(frame.run_loop);
  frame.write_summary();
}

}  // namespace fedem
