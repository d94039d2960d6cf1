// The strip footing on (geogrid-reinforced) sand (the paper's study A): `-study footing`.
//
// Stages:
//   packing       (only without a saved packing) the multilayer gravitational packing with the
//                 -fe_grid_layers sheets at u and u + h below the surface (packing.hpp), saved to
//                 -pack_file for later runs;
//   release       the run's materials (Table 1: friction on), the sheets released (free to deform),
//                 the rigid rough footing placed on the surface under the servo at the seating
//                 pressure, until both domains and the footing are at rest;
//   q = X kPa     the servo's target raised by the increment, from the last state held; held when
//                 the DE unbalanced-force ratio and the FE residual are below their tolerances, the
//                 footing has stopped and the servo holds the target; then (q, s) is recorded, the
//                 state kept to go back to, and the next increment starts.
// An increment fails when the footing settles on without reaching equilibrium: more than
// -footing_failure_compliance times the curve's secant at the state held (its settlement per kPa
// from the seated footing) per kPa of the increment (-footing_failure_rule secant, the default; the
// first increment, before there is a secant, more than -footing_failure_settlement x B, which is
// the whole rule under "settlement"), or not within its step cap. A failed increment goes back to
// the last state held (held in memory, app/held_state.hpp, bit for bit) and tries half of it,
// until the bracket [held, failed] is no wider than -footing_resolution: the bearing capacity is
// its held end (footing_bracket.cpp). The loading also ends at the settlement or pressure limit.
// The increment halves (down to -footing_min_increment) after an increment other than the first
// held that settled more than -footing_refine_settlement x B, so the curve is finer near failure
// (the first increment also beds the footing in).
//
// With -footing_tail_settlement, a last stage pushes the footing from the last state held to that
// settlement at a constant speed and records the pressure the soil offers (footing_tail.cpp).
//
// The footing is a DEM body (a solid cuboid, dem/body.hpp), not FE: it is rigid, so a body is exact
// and costs one face test per nearby particle, where FE bricks would need facets, an FE solve and a
// stiffness far above the soil's.
//
// footing_study.hpp lists the files of the study, one per job.
#include "studies/footing/footing_study.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/checkpointing.hpp"
#include "app/study.hpp"
#include "app/study_frame.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "mpi/reduce.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem::footing {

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
  // The levels come from this study's options: a sheet outside the box is their error, said so.
  if (fe.grid_layers > 0) {
    const double lowest = top - (fe.grid_layers - 1) * f.h;
    if (!(lowest > box.lo.z && top < box.hi.z))
      throw Error("the sheets would lie at z = " + std::to_string(lowest) + " to " + std::to_string(top) +
                      " m (-pack_top_z " + std::to_string(po.top_z) + " m less -footing_u " +
                      std::to_string(f.u) + " m, then -footing_h " + std::to_string(f.h) +
                      " m apart), outside the box's z range " + std::to_string(box.lo.z) + " - " +
                      std::to_string(box.hi.z) +
                      " m (-dem_box): raise -pack_top_z or lower -footing_u, -footing_h",
                  true);
  }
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
  if (ck_.restarting()) return resume(run);
  open_packing(run);
  return StudyPosition{};
}

std::unique_ptr<Stage> FootingStudy::stage(int index) {
  if (index < pack_stages_) return packing_->stage(index);
  if (index == pack_stages_) return std::make_unique<FootingStage>(*this, "release", f_.seat_pressure, true);
  if (finished_) return tail_wanted() ? std::make_unique<FootingTail>(*this) : nullptr;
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

// The footing as a plate: one solid cuboid split at its bottom plane into two faces (wall.hpp,
// CuboidPart): the base (the grains whose centres lie below the bottom plane: the bottom face with
// its edges and corners), rough, whose load the servo holds and the curve reports; and the sides
// and top, smooth, which carry no vertical load but the little of grains heaped on the top.
void FootingStudy::add_footing_body(double base_z) {
  Wall face;
  face.shape = FaceShape::cuboid;
  face.point = {center_x_, center_y_, base_z + 0.5 * f_.height};
  face.half = {0.5 * f_.width, 0.5 * width_y_, 0.5 * f_.height};
  Wall base = face, sides = face;
  base.name = "footing base";
  base.part = CuboidPart::base;
  sides.name = "footing sides";
  sides.part = CuboidPart::above_base;
  Material rough = o_.materials.at(0), smooth = rough;
  rough.friction = f_.friction;
  smooth.friction = f_.side_friction;
  footing_ = dem_.add_body("footing", {base, sides}, {rough, smooth}, face.point, {0});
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
  if (finished_) {  // the tail (footing_tail.cpp)
    if (status == StageStatus::failed) throw Error(stage.failure(), true);
    return false;
  }
  auto &fs = static_cast<FootingStage &>(stage);
  if (fs.release()) {
    seated_dz_ = dem_.body(footing_).displacement.z;
    measure_k0(run);
    dq_ = f_.increment;
    q_next_ = std::min(f_.increment, f_.max_pressure);
    hold_state();
    write_curves(run);
    return true;
  }
  return increment_finished(run, index, fs, status);
}

}  // namespace fedem::footing

namespace fedem {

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
  for (const char *name : {"-dem_particles_file", "-dem_particles_max"})
    reject_option(name, "does not apply to -study footing: its particles are the packing's (-pack_file)");
  reject_option("-dem_export_file",
                "does not apply to -study footing: its particles are in the snapshots (-dem_output_every)");
  check_leftover_options(ctx.comm);

  StudyFrame frame(ctx.comm, with_sheet_count(ctx.out_dir, fe.grid_layers), fo, o,
                   std::numeric_limits<std::int64_t>::max());
  footing::FootingStudy study(frame.out_dir(), o, fe, cp, po, f, frame.dem, frame.checkpoints, frame.summary);
  const StudyPosition from = study.start(frame.run_loop);
  study.mark_start();
  frame.setup_done();
  frame.summary.phase("stages", frame.run(study, from, "Footing"));
  study.finish(frame.run_loop);
  frame.write_summary();
}

}  // namespace fedem
