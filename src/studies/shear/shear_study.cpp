// The direct-shear test (the paper's calibration, study C): `-study shear`; options in
// shear_options.hpp.
//
// The sample sits in a two-part rigid box (-pack_shear_box lx,ly,lower height,upper height, on the
// floor of -dem_box): the lower half is fixed, the upper half moves along +x at -shear_rate. Each
// half is four inward plates (the packing's bodies 1 and 2) and a flange of plates in the plane
// between them (the lower half's facing up beyond its x faces, the upper half's facing down beyond
// its own), so that no grain leaves the box through the opening the travel makes. A rigid platen
// on the sample is held at -shear_normal_stress by the stress servo (dem/body.hpp): free to move
// vertically, so the sample dilates, and carried along x with the upper half. Bodies translate;
// they do not tilt (docs/model.md section 6.3).
// Stages:
//   packing       (only with -shear_make_packing and no -pack_file) the layered packing, saved;
//   consolidate   the run's materials (Table 1: friction on), the platen placed on the sample and
//                 servoed to the normal stress, until the DE unbalanced-force ratio is below
//                 -shear_tolerance, the platen's stress is within -shear_stress_tolerance of the
//                 target and it moves slower than -shear_rest_speed;
//   shear         the upper half lifted by -shear_gap, then moved at the rate to
//                 -shear_max_displacement; a row of shear.csv every -shear_record_every steps.
//
// The shear stress is measured three ways, which equilibrium makes equal: from the upper half (its
// plates, flange and the platen: the force the drive must apply), from the fixed parts (the lower
// half, its flange, the container), and from the contacts across the shear plane (mid-gap): every
// force the lower set (its grains and bodies) exerts on the upper set, summed exactly.
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/dem_checkpoint.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "app/study_run.hpp"
#include "coupling/coupling_options.hpp"
#include "dem/dem_options.hpp"
#include "dem/measured_contacts.hpp"
#include "dem/particle_io.hpp"
#include "fem/fe_options.hpp"
#include "io/json.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "mpi/reduce.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/common/packing.hpp"
#include "studies/common/sheet_count.hpp"
#include "studies/shear/shear_options.hpp"
#include "studies/shear/shear_rows.hpp"

namespace fedem {

namespace {

constexpr int kLower = 1, kUpper = 2;  // the packing's shear-box halves (packing.hpp)

class ShearStudy;

class ConsolidateStage : public Stage {
 public:
  explicit ConsolidateStage(ShearStudy &study);
  void begin(StudyRun &run) override;
  StageStatus after_step(StudyRun &run) override;
  void end(StudyRun &run, StageStatus status) override;
  std::string failure() const override { return failure_; }
  std::string progress(StudyRun &run) override;
  double eta_seconds(double rate) const override { return watch_.eta_seconds(rate); }
  void save(SavedState &s) const override {
    s.scalars["z_check"] = z_check_;
    s.scalars["sigma"] = sigma_;
    s.scalars["speed"] = speed_;
  }
  void load(const SavedState &s) override {
    z_check_ = s.get("z_check");
    sigma_ = s.get("sigma");
    speed_ = s.get("speed");
  }

 private:
  ShearStudy &study_;
  EquilibriumWatch watch_;
  double z_check_ = 0, sigma_ = 0, speed_ = 0;
  std::string failure_;
};

class ShearStage : public Stage {
 public:
  explicit ShearStage(ShearStudy &study) : Stage("shear"), study_(study) {}
  void begin(StudyRun &run) override;
  StageStatus after_step(StudyRun &run) override;
  std::string progress(StudyRun &run) override;
  double eta_seconds(double rate) const override;

 private:
  ShearStudy &study_;
};

class ShearStudy : public Study {
 public:
  ShearStudy(const DemOptions &o, const FeOptions &fe, const CouplingParams &cp, const PackOptions &po,
             const ShearOptions &s, const std::string &out_dir, DemSystem &dem, Checkpointing &ck,
             RunSummary &summary);
  std::string name() const override { return "shear"; }
  std::unique_ptr<Stage> stage(int index) override;
  bool stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) override;
  std::string save(CheckpointWriter &w) override;

  // Collective: sets everything up (a fresh run or a resumed one); returns where to start.
  StudyPosition start(StudyRun &run);
  void finish(StudyRun &run);

  // --- what the stages use ---
  const ShearOptions &s() const { return s_; }
  double area() const { return lx_ * ly_; }
  int platen() const { return platen_; }
  double platen_z() const { return dem_.body(platen_).displacement.z; }
  double platen_pressure() { return dem_.body(platen_).servo_pressure(dem_.body_load(platen_)); }
  double travel() const { return dem_.body(kUpper).displacement.x - x_start_; }
  std::int64_t steps_left(std::int64_t stage_steps) const;
  void consolidate(StudyRun &run);
  void begin_shear(StudyRun &run);
  void record(StudyRun &run);
  const std::vector<double> &rows() const { return rows_; }
  void write_csv(StudyRun &run) const;

 private:
  void add_flanges();
  void add_platen(double z);
  void use_run_materials();

  const DemOptions &o_;
  FeOptions fe_;
  CouplingParams cp_;
  PackOptions po_;
  ShearOptions s_;
  std::string out_dir_;
  DemSystem &dem_;
  Checkpointing &ck_;
  RunSummary &summary_;
  std::unique_ptr<Packing> packing_;
  std::string pack_path_;
  double lx_ = 0, ly_ = 0, cx_ = 0, cy_ = 0, z_split_ = 0;
  int flange_lower_ = -1, flange_upper_ = -1;
  // State (checkpointed in group "shear"):
  int pack_stages_ = 0;
  int platen_ = -1;
  double platen_z0_ = 0;              // where the platen's face was made (m)
  double x_start_ = 0, z_start_ = 0;  // the upper half's x and the platen's z when the shear began (m)
  double sigma_consolidated_ = 0;     // the platen's stress at the end of the consolidation (Pa)
  std::vector<double> rows_;
  std::int64_t rebuilds_at_start_ = 0;
};

// ---- stages --------------------------------------------------------------------------------------

ConsolidateStage::ConsolidateStage(ShearStudy &study)
    : Stage("consolidate"), study_(study), watch_(study.s().rule) {}

void ConsolidateStage::begin(StudyRun &run) {
  study_.consolidate(run);
  z_check_ = study_.platen_z();
}

StageStatus ConsolidateStage::after_step(StudyRun &run) {
  const std::int64_t steps = run.stage_steps();
  if (!watch_.due(steps)) return StageStatus::running;
  const ShearOptions &s = study_.s();
  sigma_ = study_.platen_pressure();
  const double z = study_.platen_z();
  speed_ = std::fabs(z - z_check_) / (static_cast<double>(watch_.rule().check_every) * run.dem().dt());
  z_check_ = z;
  const bool equilibrium = watch_.met(run);
  const bool held = std::fabs(sigma_ - s.normal_stress) <= s.stress_tolerance * s.normal_stress;
  if (equilibrium && held && speed_ < s.rest_speed) return StageStatus::done;
  if (watch_.capped(steps)) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "the sample did not consolidate within %lld steps (%s, platen at %.2e m/s (rest %.1e), "
                  "stress %.4g kPa (target %.4g)): raise -shear_max_steps or the tolerances",
                  static_cast<long long>(watch_.rule().max_steps), watch_.progress().c_str(), speed_,
                  s.rest_speed, 1e-3 * sigma_, 1e-3 * s.normal_stress);
    failure_ = b;
    return StageStatus::failed;
  }
  return StageStatus::running;
}

void ConsolidateStage::end(StudyRun &run, StageStatus status) {
  if (status == StageStatus::failed) throw Error(failure_, true);
}

std::string ConsolidateStage::progress(StudyRun &run) {
  char b[160];
  std::snprintf(b, sizeof b, "platen %.4g kPa (target %.4g), %.1e m/s, ", 1e-3 * sigma_,
                1e-3 * study_.s().normal_stress, speed_);
  return b + watch_.progress();
}

void ShearStage::begin(StudyRun &run) {
  study_.begin_shear(run);
  study_.record(run);  // the row at zero travel
}

StageStatus ShearStage::after_step(StudyRun &run) {
  const std::int64_t steps = run.stage_steps();
  const bool end = study_.travel() >= study_.s().max_displacement;
  if (end || steps % study_.s().record_every == 0) study_.record(run);
  if (steps % (50 * study_.s().record_every) == 0) study_.write_csv(run);
  return end ? StageStatus::done : StageStatus::running;
}

std::string ShearStage::progress(StudyRun &run) {
  const std::vector<double> &r = study_.rows();
  const double *last = r.size() >= kRowWidth ? &r[r.size() - kRowWidth] : nullptr;
  char b[200];
  std::snprintf(b, sizeof b, "travel %.3f of %.3f mm, tau/sigma %.3f, platen rise %.4f mm",
                1e3 * study_.travel(), 1e3 * study_.s().max_displacement,
                last ? last[kTauBox] / last[kSigmaN] : 0.0, last ? 1e3 * last[kRise] : 0.0);
  return b;
}

double ShearStage::eta_seconds(double rate) const {
  return rate > 0 ? static_cast<double>(study_.steps_left(0)) / rate : -1;
}

// ---- the study -----------------------------------------------------------------------------------

ShearStudy::ShearStudy(const DemOptions &o, const FeOptions &fe, const CouplingParams &cp,
                       const PackOptions &po, const ShearOptions &s, const std::string &out_dir,
                       DemSystem &dem, Checkpointing &ck, RunSummary &summary)
    : o_(o), fe_(fe), cp_(cp), po_(po), s_(s), out_dir_(out_dir), dem_(dem), ck_(ck), summary_(summary) {
  if (po.shear_box.size() != 4)
    throw Error("-study shear needs the box: -pack_shear_box lx,ly,lower height,upper height (m)", true);
  const Box &box = dem.params().domain;
  lx_ = po.shear_box[0], ly_ = po.shear_box[1];
  cx_ = 0.5 * (box.lo.x + box.hi.x), cy_ = 0.5 * (box.lo.y + box.hi.y);
  z_split_ = box.lo.z + po.shear_box[2];
  const double dmin = po.sizes.min_diameter();
  if (!(s.gap < dmin))
    throw Error("-shear_gap " + std::to_string(s.gap) +
                    " m lets grains through: keep it below the smallest " + "diameter, " +
                    std::to_string(dmin) + " m",
                true);
  if (!(s.max_displacement < 0.5 * lx_))
    throw Error("-shear_max_displacement " + std::to_string(s.max_displacement) +
                    " m is not below half the box length (-pack_shear_box)",
                true);
  // The packing's constructor checks the box and adds the halves (bodies 1 and 2), whether it
  // then packs or a saved packing is read.
  packing_ = std::make_unique<Packing>(po, o, fe, cp, dem);
  add_flanges();
  pack_path_ = pack_file_path(po, out_dir, 0);
}

void ShearStudy::add_flanges() {
  // Beyond each x face of each half, as far as the travel and two diameters: the lower half's
  // facing up at the split, the upper half's facing down (lifted with it by the gap).
  const double w = s_.max_displacement + 2 * po_.sizes.max_diameter();
  const double xs[2] = {cx_ - 0.5 * lx_ - 0.5 * w, cx_ + 0.5 * lx_ + 0.5 * w};
  for (int half = 0; half < 2; ++half) {
    std::vector<Wall> faces;
    for (double x : xs) {
      Wall f;
      f.name = std::string(half ? "upper" : "lower") + " flange";
      f.shape = FaceShape::rectangle;
      f.point = {x, cy_, z_split_};
      f.normal = {0, 0, half ? -1.0 : 1.0};
      f.axis_u = {1, 0, 0};
      f.half = {0.5 * w, 0.5 * ly_, 0};
      faces.push_back(f);
    }
    const int b = dem_.add_body(half ? "shear box upper flange" : "shear box lower flange", faces,
                                o_.wall_materials.at(0), {cx_, cy_, z_split_});
    (half ? flange_upper_ : flange_lower_) = b;
  }
}

void ShearStudy::add_platen(double z) {
  Wall f;
  f.name = "platen";
  f.shape = FaceShape::rectangle;
  f.point = {cx_, cy_, z};
  f.normal = {0, 0, -1};
  f.axis_u = {1, 0, 0};
  f.half = {0.5 * lx_, 0.5 * ly_, 0};
  Material m = o_.materials.at(0);
  m.friction = s_.platen_friction;
  platen_z0_ = z;
  platen_ = dem_.add_body("platen", {f}, m, f.point);
}

void ShearStudy::use_run_materials() {
  dem_.set_particle_materials(o_.materials);
  // The floor under the lower half is rough, as the platen: a polished one lets the whole lower
  // sample slide towards the far wall of its half instead of shearing at the plane.
  Material base = o_.wall_materials.at(0);
  base.friction = s_.base_friction;
  dem_.set_body_material(0, base);
  Material wall = o_.wall_materials.at(0);
  wall.friction = s_.wall_friction;
  for (int b : {kLower, kUpper, flange_lower_, flange_upper_}) dem_.set_body_material(b, wall);
  dem_.set_damping(o_.params.damping);
}

StudyPosition ShearStudy::start(StudyRun &run) {
  MPI_Comm comm = dem_.comm();
  if (ck_.restarting()) {
    const CheckpointReader &r = ck_.restart_file();
    const SavedState st = SavedState::read(r, "shear");
    pack_stages_ = static_cast<int>(st.get("pack_stages"));
    platen_z0_ = st.get("platen_z0");
    x_start_ = st.get("x_start");
    z_start_ = st.get("z_start");
    sigma_consolidated_ = st.get("sigma_consolidated");
    rows_ = st.list("rows");
    if (rows_.size() % kRowWidth != 0)
      throw Error("checkpoint '" + r.path() +
                      "' holds shear rows of another width: resume it with the fedem " + "that wrote it",
                  true);
    // Bodies and materials before the state (it restores their motion; the particles take their
    // masses from the materials).
    if (st.get("platen", -1) >= 0) {
      add_platen(platen_z0_);
      use_run_materials();
    } else {
      packing_->set_packing_materials(true);
    }
    read_dem_checkpoint(r, dem_);
    const StudyPosition p = read_study_position(r);
    if (run.rank() == 0)
      std::printf("[checkpoint] resuming %s at step %lld (t = %.6e s), stage %d, %zu row(s) recorded\n",
                  r.path().c_str(), static_cast<long long>(dem_.step_count()), dem_.time(), p.stage,
                  rows_.size() / kRowWidth);
    ck_.close_restart_file();
    rebuilds_at_start_ = dem_.rebuild_count();
    return p;
  }
  if (!o_.particles_file.empty()) {
    auto particles = read_particles_text(comm, o_.particles_file, o_.particles_max);
    dem_.set_particles(particles);
    if (run.rank() == 0)
      std::printf("[shear] particles from %s: %lld\n", o_.particles_file.c_str(),
                  static_cast<long long>(dem_.counts().particles));
  } else {
    if (pack_file_exists(comm, pack_path_)) {
      const PackFileInfo info = read_pack_file(comm, pack_path_, dem_);
      if (!info.sheet_levels.empty())
        throw Error("packing file '" + pack_path_ +
                        "' holds geogrid sheets: the shear study needs a packing " +
                        "without (-fe_grid_layers 0)",
                    true);
      if (run.rank() == 0)
        std::printf("[shear] packing %s: %lld particles, porosity %.4f\n", pack_path_.c_str(),
                    static_cast<long long>(info.particles), info.porosity);
    } else if (!s_.make_packing) {
      throw Error(
          "packing file '" + pack_path_ +
              "' does not exist (-pack_file): give -shear_make_packing true to pack it in this run, or a "
              "particle file (-dem_particles_file)",
          true);
    } else {
      pack_stages_ = packing_->stage_count();
      packing_->start_in_empty_system();
      if (run.rank() == 0)
        std::printf("[shear] no packing at %s: the run makes it (%d stages)\n", pack_path_.c_str(),
                    pack_stages_);
    }
  }
  // Every grain inside the box: a particle file from elsewhere may not fit it.
  const ParticleStore &p = dem_.particles();
  std::int64_t outside = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    outside += std::fabs(p.x[i].x - cx_) > 0.5 * lx_ - 0.5 * p.r[i] ||
               std::fabs(p.x[i].y - cy_) > 0.5 * ly_ - 0.5 * p.r[i];
  outside = global_sum(comm, outside);
  if (outside > 0)
    throw Error(std::to_string(outside) + " particle(s) lie outside the shear box (-pack_shear_box " +
                    std::to_string(lx_) + "," + std::to_string(ly_) + ",... centred in -dem_box)",
                true);
  rebuilds_at_start_ = dem_.rebuild_count();
  return StudyPosition{};
}

std::unique_ptr<Stage> ShearStudy::stage(int index) {
  if (index < pack_stages_) return packing_->stage(index);
  if (index == pack_stages_) return std::make_unique<ConsolidateStage>(*this);
  if (index == pack_stages_ + 1) return std::make_unique<ShearStage>(*this);
  return nullptr;
}

bool ShearStudy::stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) {
  if (index < pack_stages_) {
    if (status == StageStatus::failed) throw Error(stage.failure(), true);
    if (index == pack_stages_ - 1) finish_packing(run, *packing_, pack_path_, summary_);
    return true;
  }
  if (index == pack_stages_) {
    sigma_consolidated_ = platen_pressure();
    run.snapshot();
    return true;
  }
  run.snapshot();
  write_csv(run);
  return false;
}

void ShearStudy::consolidate(StudyRun &run) {
  use_run_materials();
  // The platen on the highest grain top in the box, then down to the stress.
  const ParticleStore &p = dem_.particles();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned; ++i) top = std::max(top, p.x[i].z + p.r[i]);
  top = global_max(dem_.comm(), top);
  if (!std::isfinite(top)) throw Error("no particle in the shear box: is the sample empty?", true);
  const double rim = dem_.params().domain.lo.z + po_.shear_box[2] + po_.shear_box[3];
  if (top > rim)
    throw Error("the sample's top (z = " + std::to_string(top) +
                    " m) stands above the shear box's upper half (" + std::to_string(rim) +
                    " m): raise its upper height (-pack_shear_box)",
                true);
  add_platen(top);
  BodyMotion m;
  m.kind = MotionKind::servo;
  m.axis = {0, 0, -1};
  m.target = s_.normal_stress;
  m.area = area();
  m.gain = s_.gain;
  m.max_step = s_.max_speed * dem_.dt();
  dem_.set_body_motion(platen_, m);
  if (run.rank() == 0)
    std::printf("[shear] platen %.4g x %.4g m placed at z = %.5f m, servo to %.4g kPa\n", lx_, ly_, top,
                1e-3 * s_.normal_stress);
}

void ShearStudy::begin_shear(StudyRun &run) {
  if (s_.gap > 0) {
    dem_.shift_body(kUpper, {0, 0, s_.gap});
    dem_.shift_body(flange_upper_, {0, 0, s_.gap});
  }
  x_start_ = dem_.body(kUpper).displacement.x;
  z_start_ = platen_z();
  dem_.reset_reference_positions();
  BodyMotion drive;
  drive.kind = MotionKind::prescribed;
  drive.velocity = {s_.rate, 0, 0};
  dem_.set_body_motion(kUpper, drive);
  dem_.set_body_motion(flange_upper_, drive);
  BodyMotion servo = dem_.body(platen_).motion;
  servo.velocity = {s_.rate, 0, 0};
  dem_.set_body_motion(platen_, servo);
  if (run.rank() == 0)
    std::printf("[shear] shearing at %.4g m/s to %.4g mm (gap %.4g mm); inertial number about %.2e\n",
                s_.rate, 1e3 * s_.max_displacement, 1e3 * s_.gap,
                s_.rate / s_.band_diameters * std::sqrt(o_.materials.at(0).density / s_.normal_stress));
}

std::int64_t ShearStudy::steps_left(std::int64_t) const {
  const double left = s_.max_displacement - travel();
  return left > 0 ? static_cast<std::int64_t>(std::ceil(left / (s_.rate * dem_.dt()))) : 0;
}

void ShearStudy::record(StudyRun &run) {
  const double a = area();
  const BodyLoad upper = dem_.body_load(kUpper), fl_up = dem_.body_load(flange_upper_),
                 platen = dem_.body_load(platen_);
  const BodyLoad lower = dem_.body_load(kLower), fl_low = dem_.body_load(flange_lower_),
                 container = dem_.body_load(0);
  // The lower set (grains with centres below the plane, the fixed bodies) on the upper set.
  const double zp = z_split_ + 0.5 * s_.gap;
  const ContactSet c = measured_contacts(dem_);
  ExactSum sum[3];  // force x, force z, weight of the grains above the plane
  for (const PairContact &pc : c.pairs) {
    const bool a_up = pc.xa.z >= zp, b_up = pc.xb.z >= zp;
    if (a_up == b_up) continue;
    const Vec3 f = b_up ? pc.force_on_b() : -1.0 * pc.force_on_b();
    sum[0].add(f.x);
    sum[1].add(f.z);  // the grains' own normal stress across the plane
  }
  for (const BoundaryContact &bc : c.boundary) {
    if (bc.wall < 0) continue;
    const int body = dem_.walls()[bc.wall].body;
    const bool body_up = body == kUpper || body == flange_upper_ || body == platen_;
    const bool grain_up = bc.centre.z >= zp;
    if (body_up == grain_up) continue;
    sum[0].add(grain_up ? bc.force.x : -bc.force.x);  // on the upper set
  }
  const ParticleStore &p = dem_.particles();
  const double g = std::fabs(dem_.params().gravity.z);
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.x[i].z >= zp) sum[2].add(g / p.inv_mass[i]);
  sum_over_ranks(dem_.comm(), sum, 3);
  double row[kRowWidth];
  row[kStep] = static_cast<double>(dem_.step_count());
  row[kTime] = dem_.time();
  row[kTravel] = travel();
  row[kTauBox] = -(upper.force.x + fl_up.force.x + platen.force.x) / a;
  row[kTauFixed] = (lower.force.x + fl_low.force.x + container.force.x) / a;
  row[kTauContacts] = -sum[0].value() / a;
  row[kSigmaPlaten] = dem_.body(platen_).servo_pressure(platen);
  row[kSigmaContacts] = sum[1].value() / a;
  row[kSigmaN] = row[kSigmaPlaten] + sum[2].value() / a;
  row[kRise] = platen_z() - z_start_;
  row[kSigmaFlange] = fl_low.force.z < 0 ? -fl_low.force.z / a : 0.0;
  row[kUnbalanced] = dem_.unbalanced_force_ratio();
  row[kInertial] =
      s_.rate / s_.band_diameters * std::sqrt(o_.materials.at(0).density / std::max(row[kSigmaN], 1e-30));
  rows_.insert(rows_.end(), row, row + kRowWidth);
}

void ShearStudy::write_csv(StudyRun &run) const {
  if (run.rank() == 0) write_file_atomic(out_dir_ + "/shear.csv", shear_csv(rows_));
}

std::string ShearStudy::save(CheckpointWriter &w) {
  const std::string note = write_dem_checkpoint(w, dem_);
  SavedState st;
  st.scalars["pack_stages"] = pack_stages_;
  st.scalars["platen"] = platen_;
  st.scalars["platen_z0"] = platen_z0_;
  st.scalars["x_start"] = x_start_;
  st.scalars["z_start"] = z_start_;
  st.scalars["sigma_consolidated"] = sigma_consolidated_;
  st.series["rows"] = rows_;
  st.write(w, "shear");
  return note;
}

void ShearStudy::finish(StudyRun &run) {
  const ShearResult r = analyse_shear_rows(rows_, s_);
  const double deg = 180.0 / 3.14159265358979323846;
  const DemCounts c = dem_.counts();
  summary_.set("study", "shear");
  summary_.set("peak_friction_angle_deg", deg * std::atan(r.peak_ratio));
  summary_.set("peak_tau_over_sigma", r.peak_ratio);
  summary_.set("peak_shear_displacement_mm", 1e3 * r.peak_travel);
  summary_.set("peak_friction_angle_contacts_deg", deg * std::atan(r.peak_ratio_contacts));
  summary_.set("residual_friction_angle_deg", deg * std::atan(r.residual_ratio));
  summary_.set("dilation_angle_deg", deg * std::atan(r.dilation_slope));
  summary_.set("normal_stress_Pa", s_.normal_stress);
  summary_.set("normal_stress_consolidated_Pa", sigma_consolidated_);
  summary_.set("servo_deviation_max", r.servo_deviation);
  summary_.set("box_contact_shear_difference", r.box_contact_difference);
  summary_.set("shear_rate_m_per_s", s_.rate);
  summary_.set("shear_strain_rate_per_s", s_.rate / (s_.band_diameters * po_.sizes.mean_diameter));
  summary_.set("inertial_number_max", r.inertial_max);
  summary_.set("shear_displacement_mm",
               1e3 * (rows_.empty() ? 0.0 : rows_[rows_.size() - kRowWidth + kTravel]));
  summary_.set("friction", o_.materials.at(0).friction);
  summary_.set("rolling_beta", o_.materials.at(0).rolling_beta);
  summary_.set("box_m", std::vector<double>(po_.shear_box.begin(), po_.shear_box.end()));
  summary_.set("gap_m", s_.gap);
  summary_.set("rows", static_cast<std::int64_t>(rows_.size() / kRowWidth));
  summary_.set("particles", c.particles);
  summary_.set("contacts", c.contacts);
  summary_.set("dt", dem_.dt());
  summary_.set("neighbor_rebuilds", dem_.rebuild_count() - rebuilds_at_start_);
  summary_.set("packing_file", o_.particles_file.empty() ? pack_path_ : o_.particles_file);
  if (run.rank() == 0)
    std::printf(
        "[shear] done: peak friction angle %.2f deg at %.3f mm, residual %.2f deg, dilation %.2f deg "
        "(sigma_n %.4g kPa, friction %.3g)\n",
        deg * std::atan(r.peak_ratio), 1e3 * r.peak_travel, deg * std::atan(r.residual_ratio),
        deg * std::atan(r.dilation_slope), 1e-3 * s_.normal_stress, o_.materials.at(0).friction);
}

}  // namespace

void run_shear_study(const StudyContext &ctx) {
  const DemOptions o = read_dem_options(ctx.comm);
  // No FE body: a grid-less FE set-up for the packing; -fe_ and -iface_ options are refused.
  FeOptions fe;
  fe.grid_layers = 0;
  fe.formation = false;
  const CouplingParams cp;
  const PackOptions po = read_pack_options(ctx.comm);
  const ShearOptions s = read_shear_options(ctx.comm);
  const FrameOptions fo = read_frame_options(ctx.comm, o, nullptr);
  if (ctx.help) return;
  reject_option(
      "-dem_steps",
      "does not apply to -study shear: the shear runs to -shear_max_displacement (-shear_max_steps caps "
      "the consolidation)");
  reject_option("-dem_export_file", "does not apply to -study shear");
  reject_unread_options("-fe_", "does not apply to -study shear: it has no geogrid or formation");
  reject_unread_options("-iface_", "does not apply to -study shear: it has no interface facets");
  check_leftover_options(ctx.comm);

  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, 0), fo, o,
                   std::numeric_limits<std::int64_t>::max());
  ShearStudy study(o, fe, cp, po, s, frame.out_dir(), frame.dem, frame.checkpoints, frame.summary);
  const StudyPosition from = study.start(frame.run_loop);
  frame.setup_done();
  frame.summary.phase("stages", frame.run(study, from, "Shear"));
  study.finish(frame.run_loop);
  frame.write_summary();
}

}  // namespace fedem
