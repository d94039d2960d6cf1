#include "studies/common/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "app/study_run.hpp"
#include "dem/dem_options.hpp"
#include "fem/fe_boundary.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Lowest sheet first: the trims of the plan and the sheets they insert follow the sample up.
std::vector<PackStep> make_plan(double base, const PackOptions &o, const std::vector<double> &levels) {
  std::vector<PackStep> plan;
  const double overfill = o.sizes.max_diameter();
  double z = base;
  std::vector<double> stops = levels;
  stops.push_back(o.top_z);
  for (std::size_t k = 0; k < stops.size(); ++k) {
    const double target = stops[k] + overfill;
    const int n = std::max(1, static_cast<int>(std::ceil((target - z) / o.layer_thickness - 1e-9)));
    for (int i = 0; i < n; ++i)
      plan.push_back({PackStep::layer, z + (target - z) * i / n, z + (target - z) * (i + 1) / n, -1});
    plan.push_back({PackStep::trim, 0, stops[k], k + 1 < stops.size() ? static_cast<int>(k) : -1});
    z = stops[k];
  }
  plan.push_back({PackStep::settle, 0, o.top_z, -1});
  return plan;
}

std::int64_t count_if_owned(const DemSystem &dem, const std::function<bool(Vec3, double)> &f) {
  const ParticleStore &p = dem.particles();
  std::int64_t n = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) n += f(p.x[i], p.r[i]);
  return global_sum(dem.comm(), n);
}

double max_particle_id(const DemSystem &dem) {
  const ParticleStore &p = dem.particles();
  double m = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) m = std::max(m, static_cast<double>(p.gid[i]));
  return global_max(dem.comm(), m);
}

// The solid of one sheet: its ribs as boxes (the lattice of fem/geogrid_mesh.cpp: rib k's lower
// face at lo + k pitch, the last one ending at the sheet's outer face), mid-plane at z.
std::vector<Box> rib_boxes(const GeogridParams &g, double z) {
  std::vector<Box> ribs;
  const double zlo = z - 0.5 * g.rib_thickness, zhi = z + 0.5 * g.rib_thickness;
  auto lattice = [&](double lo, double hi, int n, int k) {
    const double a = k + 1 == n ? hi - g.rib_width : lo + k * (hi - lo - g.rib_width) / (n - 1);
    return std::pair<double, double>{a, k + 1 == n ? hi : a + g.rib_width};
  };
  for (int k = 0; k < g.transverse_ribs; ++k) {  // along y, one per x position
    const auto x = lattice(g.x_min(), g.x_max(), g.transverse_ribs, k);
    ribs.push_back({{x.first, g.y_min(), zlo}, {x.second, g.y_max(), zhi}});
  }
  for (int k = 0; k < g.longitudinal_ribs; ++k) {  // along x, one per y position
    const auto y = lattice(g.y_min(), g.y_max(), g.longitudinal_ribs, k);
    ribs.push_back({{g.x_min(), y.first, zlo}, {g.x_max(), y.second, zhi}});
  }
  return ribs;
}

// The distance from a point to the ribs (m; 0 inside one).
double rib_distance(const std::vector<Box> &ribs, Vec3 x) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box &b : ribs) {
    const double dx = std::max({b.lo.x - x.x, 0.0, x.x - b.hi.x});
    const double dy = std::max({b.lo.y - x.y, 0.0, x.y - b.hi.y});
    const double dz = std::max({b.lo.z - x.z, 0.0, x.z - b.hi.z});
    best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return best;
}

}  // namespace

std::string pack_file_path(const PackOptions &o, const std::string &out_dir, int sheets) {
  return with_sheet_count(o.file.empty() ? out_dir + "/packing.h5" : o.file, sheets);
}

double surface_height(const DemSystem &dem, double empty) {
  const ParticleStore &p = dem.particles();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned; ++i) top = std::max(top, p.x[i].z + p.r[i]);
  top = global_max(dem.comm(), top);
  return std::isfinite(top) ? top : empty;
}

// ---- the stages -------------------------------------------------------------------------------

// A layer: its cloud appears above the surface, falls and settles while the box shakes; once the
// layer is in equilibrium the shaking stops at the end of a half period (the box back where it
// started) and the layer settles again with the box still.
class PackLayerStage : public Stage {
 public:
  // `strict`: the layer settles to -pack_tolerance (a trim cuts it), else to -pack_layer_tolerance.
  PackLayerStage(Packing &p, int index, int layer_number, const PackStep &s, bool strict)
      : Stage("layer " + std::to_string(layer_number) + " (" + fmt(s.bottom) + "-" + fmt(s.top) + " m)"),
        p_(p),
        index_(index),
        step_(s),
        strict_(strict),
        watch_(strict ? p.options().settle : p.options().layer_rule()) {}

  void begin(StudyRun &run) override {
    DemSystem &dem = run.dem();
    const PackOptions &o = p_.options();
    const Box &box = dem.params().domain;
    double x0, x1, y0, y1;
    p_.cloud_region(x0, x1, y0, y1);
    if (p_.fe() == nullptr && p_.has_formation()) {  // the formation is there from the first layer
      p_.rebuild_sheets(0, true);
      p_.fe()->coupling().hold(true);
      run.attach(&p_.fe()->coupling(), &p_.fe()->model(), &p_.fe()->relaxation());
    }
    const double surface = surface_height(dem, p_.base());
    const double solid = (x1 - x0) * (y1 - y0) * (step_.top - step_.bottom) * (1 - o.porosity);
    const double clear = 0.5 * o.sizes.max_diameter();  // above the surface and inside the walls
    CloudParams c;
    c.sizes = o.sizes;
    c.lo = {x0 + clear, y0 + clear, surface + clear};
    c.hi = {x1 - clear, y1 - clear, 0};
    c.hi.z = c.lo.z + solid / ((c.hi.x - c.lo.x) * (c.hi.y - c.lo.y) * o.cloud_fraction);
    c.solid_volume = solid;
    c.seed = static_cast<std::uint64_t>(o.seed);
    c.stream = static_cast<std::uint64_t>(index_);
    c.first_id = static_cast<std::int64_t>(max_particle_id(dem)) + 1;
    if (c.hi.z > box.hi.z)
      throw Error("the cloud of " + label() + " reaches z = " + fmt(c.hi.z) + " m, above the box top " +
                      fmt(box.hi.z) + " m: raise -dem_box's zhi or -pack_cloud_fraction",
                  true);
    // A cloud that stands above the shear box's rim spreads over it while it falls, and a grain
    // that comes down on a plate's top edge meets the plate already deep inside it (a face has no
    // rim) and is thrown out of the box.
    const double rim = o.shear_box.size() == 4 ? box.lo.z + o.shear_box[2] + o.shear_box[3] : c.hi.z;
    if (c.hi.z > rim)
      throw Error("the cloud of " + label() + " reaches z = " + fmt(c.hi.z) +
                      " m, above the shear box's top " + fmt(rim) +
                      " m: raise its upper height (-pack_shear_box), -pack_cloud_fraction, or make "
                      "the layers thinner (-pack_layer_thickness)",
                  true);
    std::string error;
    std::vector<ParticleInit> mine;
    if (run.rank() == 0) {
      for (const CloudSphere &s : make_cloud(c, error)) {
        ParticleInit q;
        q.gid = s.id;
        q.r = s.r;
        q.x = s.x;
        mine.push_back(q);
      }
    }
    if (!error.empty())
      error = "packing layer: " + error +
              " (-pack_cloud_fraction sets the cloud box's solid fraction; the sizes: -pack_mean_diameter, "
              "-pack_sd_diameter, -pack_truncate_sd)";
    check_collective(run.comm(), error);
    cloud_ = static_cast<std::int64_t>(global_sum(run.comm(), static_cast<std::int64_t>(mine.size())));
    if (o.freeze_depth > 0) dem.set_freeze_level(surface - o.freeze_depth);
    // A particle released at rest from the cloud's top reaches the surface after this long.
    // Before that the ratio says nothing: the impacts' contact forces dwarf the weights of the
    // particles still falling, and a layer could pass the tolerance in mid-air.
    const double g = norm(dem.params().gravity);
    fall_time_ = g > 0 ? std::sqrt(2 * (c.hi.z - surface) / g) : 0.0;
    dem.add_particles(mine);
    shake(run, true);
  }

  StageStatus after_step(StudyRun &run) override {
    DemSystem &dem = run.dem();
    if (phase_ == kShaking && run.stage_time() >= p_.options().shake_time) {
      // Stop at the end of the current half period, where sin(2 pi f (t - t0)) = 0: the box is
      // back where it started.
      const double f = p_.options().shake_frequency, t0 = dem.body(0).motion_t0;
      stop_time_ = t0 + std::ceil((dem.time() - t0) * 2 * f) / (2 * f);
      phase_ = kStopping;
    }
    if (phase_ == kStopping && dem.time() >= stop_time_ - 0.5 * dem.dt()) {
      shake(run, false);
      phase_ = kStill;
    }
    if (!watch_.due(run.stage_steps())) return StageStatus::running;
    if (watch_.met(run) && phase_ == kStill && run.stage_time() >= fall_time_) return StageStatus::done;
    if (watch_.capped(run.stage_steps())) return StageStatus::failed;
    return StageStatus::running;
  }

  std::string failure() const override {
    return label() + " did not settle in " + std::to_string(watch_.rule().max_steps) +
           " steps (unbalanced-force ratio " + std::to_string(watch_.unbalanced()) + ", tolerance " +
           std::to_string(watch_.rule().unbalanced) + "): raise -pack_max_steps or " +
           (strict_ ? "-pack_tolerance" : "-pack_layer_tolerance");
  }
  std::string progress(StudyRun &run) override {
    static const char *names[] = {"shaking", "stopping", "still"};
    return std::to_string(cloud_) + " new particles, " + names[phase_] + ", " + watch_.progress();
  }
  double eta_seconds(double rate) const override { return watch_.eta_seconds(rate); }
  void save(SavedState &s) const override {
    s.scalars["phase"] = phase_;
    s.scalars["stop_time"] = stop_time_;
    s.scalars["cloud"] = static_cast<double>(cloud_);
    s.scalars["fall_time"] = fall_time_;
  }
  void load(const SavedState &s) override {
    p_.use_packing_step();
    phase_ = static_cast<int>(s.get("phase"));
    stop_time_ = s.get("stop_time");
    cloud_ = static_cast<std::int64_t>(s.get("cloud"));
    fall_time_ = s.get("fall_time");
  }

 private:
  enum { kShaking = 0, kStopping = 1, kStill = 2 };
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
  }
  void shake(StudyRun &run, bool on) {
    const PackOptions &o = p_.options();
    BodyMotion m;
    if (on && o.shake_amplitude > 0) {
      m.kind = MotionKind::prescribed;
      const double a = o.shake_amplitude;
      m.amplitude = {o.shake_axis != "y" ? a : 0.0, o.shake_axis != "x" ? a : 0.0, 0.0};
      m.frequency = o.shake_frequency;
    }
    // The container, and the shear box's halves (-pack_shear_box) that the clouds fill: they
    // shake with it (the particles inside touch no other wall).
    const int shaken = o.shear_box.empty() ? 1 : 3;  // bodies 0; 1 and 2
    for (int body = 0; body < shaken; ++body) run.dem().set_body_motion(body, m);
    if (on && o.shake_amplitude == 0) phase_ = kStill;  // nothing to stop
  }

  Packing &p_;
  int index_;
  PackStep step_;
  bool strict_;
  EquilibriumWatch watch_;
  int phase_ = kShaking;
  double stop_time_ = 0, fall_time_ = 0;
  std::int64_t cloud_ = 0;
};

// A trim: the particles above a level are removed; at a grid level the sheet and its facets are
// inserted, held rigid (-pack_sheet_placement). press: the particles reaching above the sheet's
// bottom face laid -pack_sheet_press_depth above its level are removed, the sheet is laid there
// and pressed down to its level at -pack_sheet_press_speed (every node of it prescribed), then
// held; cut: the particles above its bottom face at its level removed; ribs: only those that
// overlap its ribs. Then the sample settles.
class PackTrimStage : public Stage {
 public:
  PackTrimStage(Packing &p, const PackStep &s, bool final_settle)
      : Stage(final_settle ? "final settling"
              : s.sheet >= 0
                  ? "geogrid " + std::to_string(s.sheet + 1) + " at z = " + std::to_string(s.top) + " m"
                  : "trim at z = " + std::to_string(s.top) + " m"),
        p_(p),
        step_(s),
        final_(final_settle),
        watch_(p.options().settle) {}

  void begin(StudyRun &run) override {
    DemSystem &dem = run.dem();
    if (final_) dem.set_freeze_level(-std::numeric_limits<double>::infinity());  // all of it settles
    if (!final_) {
      const PackOptions &o = p_.options();
      const bool sheet = step_.sheet >= 0;
      const std::string &how = o.sheet_placement;
      const double lift = sheet && how == "press" ? p_.press_depth() : 0.0;
      // A sheet's bottom face is half its thickness below the level (press: where it is laid).
      const double cut = step_.top + lift - (sheet ? 0.5 * p_.fe_o_.grid.rib_thickness : 0.0);
      TrimRecord t;
      t.level = step_.top;
      t.cut = cut;
      t.sheet = step_.sheet;
      t.before = dem.counts().particles;
      t.above_cut = count_if_owned(dem, [cut](Vec3 x, double r) { return x.z + r > cut; });
      if (sheet && how == "ribs") {
        // Only the particles that the ribs would overlap; those in the apertures stay.
        const std::vector<Box> ribs = rib_boxes(p_.fe_o_.grid, step_.top);
        removed_ = dem.remove_particles(
            [&ribs](std::int64_t, Vec3 x, double r) { return rib_distance(ribs, x) < r; });
      } else {
        removed_ = dem.remove_particles([cut](std::int64_t, Vec3 x, double r) { return x.z + r > cut; });
      }
      t.removed = removed_;
      t.after = dem.counts().particles;
      t.last_id = static_cast<std::int64_t>(max_particle_id(dem));
      p_.trims_.push_back(t);
      if (sheet) {
        // press: the new sheet is built `lift` above its level, every node of it prescribed.
        p_.rebuild_sheets(step_.sheet + 1, true, lift);
        run.attach(&p_.fe()->coupling(), &p_.fe()->model(), &p_.fe()->relaxation());
        pressing_ = lift > 0;
        if (pressing_) press_to(0.0);
        p_.fe()->coupling().hold(!pressing_);
      }
    }
  }
  StageStatus after_step(StudyRun &run) override {
    if (pressing_) {
      // The sheet goes down at the press speed; at its level it is held rigid again.
      const double down = std::min(p_.options().press_speed * run.stage_time(), p_.press_depth());
      press_to(-down);
      // Two more FE intervals at the level, so that the facets have reached it when it is held.
      const double at_level =
          p_.press_depth() / p_.options().press_speed + 2 * p_.fe()->coupling().interval();
      if (run.stage_time() >= at_level) {
        pressing_ = false;
        p_.fe()->coupling().hold(true);
      }
      return StageStatus::running;
    }
    if (!watch_.due(run.stage_steps())) return StageStatus::running;
    if (watch_.met(run)) return StageStatus::done;
    return watch_.capped(run.stage_steps()) ? StageStatus::failed : StageStatus::running;
  }
  std::string failure() const override {
    return label() + ": the sample did not settle in " + std::to_string(watch_.rule().max_steps) +
           " steps: raise -pack_max_steps or -pack_tolerance";
  }
  std::string progress(StudyRun &run) override {
    return (removed_ > 0 ? std::to_string(removed_) + " particles removed, " : std::string()) +
           (pressing_ ? "pressing the sheet down, " : std::string()) + watch_.progress();
  }
  double eta_seconds(double rate) const override { return watch_.eta_seconds(rate); }
  void save(SavedState &s) const override {
    s.scalars["removed"] = static_cast<double>(removed_);
    s.scalars["pressing"] = pressing_ ? 1.0 : 0.0;
  }
  void load(const SavedState &s) override {
    p_.use_packing_step();
    removed_ = static_cast<std::int64_t>(s.get("removed"));
    pressing_ = s.get("pressing") != 0;
  }

 private:
  // Collective: the nodes of the sheet being placed (the highest) prescribed at a vertical
  // displacement dz from where it was built; those of the sheets below it at zero (the FE steps
  // while the new one moves, and they must stay where they are).
  void press_to(double dz) {
    FeModel &m = p_.fe()->model();
    const std::vector<int> &groups = p_.fe()->sheet_groups();
    std::vector<PetscInt> nodes;
    std::vector<std::array<double, 3>> values;
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (PetscInt v : nodes_of_group(m.mesh(), groups[g])) {
        nodes.push_back(v);
        values.push_back({0.0, 0.0, g + 1 == groups.size() ? dz : 0.0});
      }
    m.constrain_local_nodes(nodes, {true, true, true}, values);
    m.apply_constraints();
  }

  Packing &p_;
  PackStep step_;
  bool final_;
  EquilibriumWatch watch_;
  std::int64_t removed_ = 0;
  bool pressing_ = false;
};

std::vector<double> TrimRecord::flat() const {
  return {level,
          cut,
          static_cast<double>(sheet),
          static_cast<double>(before),
          static_cast<double>(above_cut),
          static_cast<double>(removed),
          static_cast<double>(after),
          static_cast<double>(last_id)};
}

TrimRecord TrimRecord::from(const double *v) {
  TrimRecord t;
  t.level = v[0];
  t.cut = v[1];
  t.sheet = static_cast<int>(v[2]);
  t.before = static_cast<std::int64_t>(v[3]);
  t.above_cut = static_cast<std::int64_t>(v[4]);
  t.removed = static_cast<std::int64_t>(v[5]);
  t.after = static_cast<std::int64_t>(v[6]);
  t.last_id = static_cast<std::int64_t>(v[7]);
  return t;
}

// ---- Packing --------------------------------------------------------------------------------

Packing::Packing(const PackOptions &o, const DemOptions &dem_options, const FeOptions &fe,
                 const CouplingParams &cp, DemSystem &dem)
    : o_(o), dem_o_(dem_options), fe_o_(fe), cp_(cp), levels_(fe.layer_heights()), dem_(dem) {
  std::sort(levels_.begin(), levels_.end());
  base_ = o.base_z >= 0 ? o.base_z : dem.params().domain.lo.z;
  if (fe.formation) base_ = std::max(base_, fe.formation_params.box[5]);
  std::string bad;
  if (!(o.top_z > base_ + o.sizes.max_diameter()))
    bad = "-pack_top_z " + std::to_string(o.top_z) + " m is not above the sample's base " +
          std::to_string(base_) + " m by a particle diameter";
  for (double z : levels_)
    if (bad.empty() && !(z > base_ + o.sizes.max_diameter() && z < o.top_z - o.sizes.max_diameter()))
      bad = "geogrid level " + std::to_string(z) + " m is not inside the sample (" + std::to_string(base_) +
            " - " + std::to_string(o.top_z) + " m) by a particle diameter (-fe_grid_top_z, -fe_grid_spacing)";
  if (bad.empty() && o.top_z + o.sizes.max_diameter() > dem.params().domain.hi.z)
    bad = "-pack_top_z " + std::to_string(o.top_z) + " m leaves no room under the box top (-dem_box)";
  if (bad.empty() && o.region.size() == 4) {
    const Box &box = dem.params().domain;
    if (o.region[0] < box.lo.x || o.region[1] > box.hi.x || o.region[2] < box.lo.y || o.region[3] > box.hi.y)
      bad = "-pack_region " + std::to_string(o.region[0]) + "," + std::to_string(o.region[1]) + "," +
            std::to_string(o.region[2]) + "," + std::to_string(o.region[3]) +
            " reaches outside the box (-dem_box): keep the clouds' region inside it";
  }
  if (!bad.empty()) throw Error(bad, true);
  if (o.shear_box.size() == 4) {
    double x0, x1, y0, y1;
    cloud_region(x0, x1, y0, y1);
    const Box &box = dem.params().domain;
    if (x0 < box.lo.x || x1 > box.hi.x || y0 < box.lo.y || y1 > box.hi.y ||
        o.top_z > box.lo.z + o.shear_box[2] + o.shear_box[3])
      throw Error("-pack_shear_box does not fit in the box (-dem_box), or -pack_top_z is above its top",
                  true);
    add_shear_box();
  }
  plan_ = make_plan(base_, o_, levels_);
  cp_.interface.friction = o.friction;
  if (o.young > 0) {
    // The run's P-wave step (as DemSystem::start_empty takes it, or -dem_dt), lengthened by
    // sqrt(E / young) for the softest particle material the packing softens.
    double e_min = std::numeric_limits<double>::infinity(), rho_over_e = 0;
    for (const Material &m : dem_options.materials) {
      e_min = std::min(e_min, m.young);
      rho_over_e = std::max(rho_over_e, m.density / m.young);
    }
    if (o.young > e_min) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "-pack_young %g Pa is stiffer than the particles' %g Pa (-dem_young): it is for softer "
                    "contacts while packing",
                    o.young, e_min);
      throw Error(b, true);
    }
    // The sheets and the formation are held rigid while packing: their facets are walls, as soft
    // as the container's (the FE bodies the packing builds take cp_).
    cp_.interface.young = std::min(cp_.interface.young, o.young);
    const DemParams &p = dem_options.params;
    run_dt_ = p.dt > 0 ? p.dt : p.dt_safety * 0.5 * o.sizes.min_diameter() * std::sqrt(rho_over_e);
    soft_dt_ = run_dt_ * std::sqrt(e_min / o.young);
  }
}

Packing::~Packing() = default;

std::unique_ptr<Stage> Packing::stage(int index) {
  if (index < 0 || index >= stage_count()) return nullptr;
  const PackStep &s = plan_[static_cast<std::size_t>(index)];
  if (s.kind == PackStep::layer) {
    int number = 1;
    for (int k = 0; k < index; ++k) number += plan_[static_cast<std::size_t>(k)].kind == PackStep::layer;
    // A layer that the next cloud falls on need only settle to the layer tolerance (the next
    // layers compact it again); the one a trim cuts settles to the strict tolerance, so that the
    // sample does not sink below the trim level (and away from a sheet laid on it) afterwards.
    const bool trimmed_next = plan_[static_cast<std::size_t>(index) + 1].kind != PackStep::layer;
    return std::make_unique<PackLayerStage>(*this, index, number, s, trimmed_next);
  }
  return std::make_unique<PackTrimStage>(*this, s, s.kind == PackStep::settle);
}

void Packing::cloud_region(double &x0, double &x1, double &y0, double &y1) const {
  const Box &box = dem_.params().domain;
  x0 = box.lo.x, x1 = box.hi.x, y0 = box.lo.y, y1 = box.hi.y;
  if (o_.region.size() == 4) x0 = o_.region[0], x1 = o_.region[1], y0 = o_.region[2], y1 = o_.region[3];
  if (o_.shear_box.size() == 4) {
    const double cx = 0.5 * (box.lo.x + box.hi.x), cy = 0.5 * (box.lo.y + box.hi.y);
    x0 = cx - 0.5 * o_.shear_box[0], x1 = cx + 0.5 * o_.shear_box[0];
    y0 = cy - 0.5 * o_.shear_box[1], y1 = cy + 0.5 * o_.shear_box[1];
  }
}

void Packing::add_shear_box() {
  // Each half: four plates facing inwards, from the floor up (lower) and above it (upper).
  double x0, x1, y0, y1;
  cloud_region(x0, x1, y0, y1);
  const double z0 = dem_.params().domain.lo.z, h[2] = {o_.shear_box[2], o_.shear_box[3]};
  const Material wall = dem_o_.wall_materials.at(0);
  for (int half = 0; half < 2; ++half) {
    const double za = z0 + (half ? h[0] : 0.0), zb = za + h[half], zc = 0.5 * (za + zb);
    auto plate = [&](const char *name, Vec3 centre, Vec3 normal, Vec3 axis_u, double hu, double hv) {
      Wall w;
      w.name = std::string(half ? "upper " : "lower ") + name;
      w.shape = FaceShape::rectangle;
      w.point = centre;
      w.normal = normal;
      w.axis_u = axis_u;
      w.half = {hu, hv, 0};
      return w;
    };
    // axis_u along y (x plates) or x (y plates); the other in-plane axis is normal x axis_u = +-z.
    const std::vector<Wall> faces{
        plate("x0", {x0, 0.5 * (y0 + y1), zc}, {1, 0, 0}, {0, 1, 0}, 0.5 * (y1 - y0), 0.5 * h[half]),
        plate("x1", {x1, 0.5 * (y0 + y1), zc}, {-1, 0, 0}, {0, 1, 0}, 0.5 * (y1 - y0), 0.5 * h[half]),
        plate("y0", {0.5 * (x0 + x1), y0, zc}, {0, 1, 0}, {1, 0, 0}, 0.5 * (x1 - x0), 0.5 * h[half]),
        plate("y1", {0.5 * (x0 + x1), y1, zc}, {0, -1, 0}, {1, 0, 0}, 0.5 * (x1 - x0), 0.5 * h[half])};
    dem_.add_body(half ? "shear box upper" : "shear box lower", faces, wall,
                  {0.5 * (x0 + x1), 0.5 * (y0 + y1), za});
  }
}

void Packing::rebuild_sheets(int count, bool attach, double top_lift) {
  fe_.reset();
  top_lift_ = count > 0 ? top_lift : 0.0;
  if (count <= 0 && !fe_o_.formation) return;
  fe_ = std::make_unique<FeBodies>(dem_, fe_o_, cp_, dem_o_.params.gravity, count, attach, top_lift);
}

double Packing::deepest_rib_overlap() const {
  std::vector<Box> ribs;
  for (int k = 0; k < sheets_inserted(); ++k) {
    const std::vector<Box> b = rib_boxes(fe_o_.grid, levels_[static_cast<std::size_t>(k)]);
    ribs.insert(ribs.end(), b.begin(), b.end());
  }
  double deepest = 0;
  const ParticleStore &p = dem_.particles();
  if (!ribs.empty())
    for (std::size_t i = 0; i < p.n_owned; ++i)
      deepest = std::max(deepest, (p.r[i] - rib_distance(ribs, p.x[i])) / p.r[i]);
  return global_max(dem_.comm(), deepest);
}

void Packing::set_packing_materials(bool packing) {
  std::vector<Material> m = dem_o_.materials;
  Material wall = dem_o_.wall_materials.at(0);
  const bool soft = packing && o_.young > 0;
  if (packing) {
    for (Material &x : m) {
      x.friction = o_.friction;
      if (!o_.rolling) x.rolling_beta = 0;
      if (soft) x.young = o_.young;
    }
    wall.friction = o_.friction;
    if (soft) wall.young = std::min(wall.young, o_.young);
  }
  dem_.set_particle_materials(m);
  dem_.set_body_material(0, wall);
  // The shear box's halves (bodies 1 and 2) are walls the clouds touch: as soft as the container.
  if (o_.young > 0 && o_.shear_box.size() == 4)
    for (int b : {1, 2}) dem_.set_body_material(b, wall);
  dem_.set_damping(packing ? o_.damping : dem_o_.params.damping);
  dem_.set_viscous_damping(packing ? o_.viscous : 0.0);
  if (o_.young > 0) dem_.set_dt(packing ? soft_dt_ : run_dt_);
}

void Packing::use_packing_step() const {
  if (o_.young > 0) dem_.set_dt(soft_dt_);
}

void Packing::use_run_step() const {
  if (o_.young > 0) dem_.set_dt(run_dt_);
}

void Packing::start_in_empty_system() {
  dem_.start_empty(0.5 * o_.sizes.max_diameter(), 0.5 * o_.sizes.mean_diameter,
                   0.5 * o_.sizes.min_diameter());
  set_packing_materials(true);
}

}  // namespace fedem
