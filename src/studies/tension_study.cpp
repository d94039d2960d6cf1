// Study "geogrid_tension": one SS-0 sheet pulled in uniaxial tension to -tension_strain, relaxed to
// equilibrium by the explicit FE solver; reports the secant stiffness per metre of sheet width
// (the SS-0 index value is 182 kN/m at 2 %) by two strain measures, grip to grip (the requirement's)
// and on a rib gauge; fem/geogrid_tension.hpp and inputs/geogrid-tension.opts say why they differ.
#include <petscsys.h>

#include <cstdio>

#include "app/progress.hpp"
#include "app/study.hpp"
#include "app/summary.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_options.hpp"
#include "fem/fe_output.hpp"
#include "fem/geogrid_tension.hpp"
#include "fem/static_solve.hpp"
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "studies/common/sheet_count.hpp"

namespace fedem {

namespace {

struct TensionOptions {
  double strain = 0.02;  // grip to grip (-)
  bool allow_unconverged = false;
  std::string solver = "relaxation";
};

TensionOptions read_tension_options(MPI_Comm comm) {
  TensionOptions o;
  read_options(
      comm, "fedem geogrid tension study",
      {
          {"-tension_strain", "Imposed grip-to-grip strain of the sheet", "-", &o.strain,
           Range::open(0, 0.5)},
          {"-tension_allow_unconverged",
           "Report instead of failing when -fe_max_steps is reached (for timing runs)", &o.allow_unconverged},
          {"-tension_solver",
           "Equilibrium by explicit dynamic relaxation (the FE solver of the coupled studies) or by a "
           "direct sparse solve (MUMPS; the same linear problem, for refinement studies)",
           &o.solver,
           {"relaxation", "direct"}},
      });
  return o;
}

}  // namespace

void run_geogrid_tension_study(const StudyContext &ctx) {
  // 1. Options.
  const FeOptions fe = read_fe_options(ctx.comm);
  const TensionOptions t = read_tension_options(ctx.comm);
  const double strain = t.strain;
  const bool allow_unconverged = t.allow_unconverged;
  const std::string &solver = t.solver;
  if (ctx.help) return;
  check_leftover_options(ctx.comm);
  const std::string out_dir = with_sheet_count(ctx.out_dir, fe.grid_layers);
  make_out_dir(ctx.comm, out_dir);

  // 2. One sheet (the layer options do not apply: the test pulls a single sheet).
  RunSummary summary(ctx.comm, out_dir);
  double t0 = MPI_Wtime();
  const HexMesh serial = build_geogrid(fe.grid, fe.grid_top_z, "geogrid0");
  FeMesh mesh(ctx.comm, serial);
  FeModel model(mesh, {fe.grid_material}, fe.kinematics, fe.element);
  summary.phase("setup", MPI_Wtime() - t0);
  int ranks = 1;
  MPI_Comm_size(ctx.comm, &ranks);

  // 3. Grips, stable step, relaxation.
  t0 = MPI_Wtime();
  const TensionGrips grips = grip_for_tension(model, fe.grid, strain);
  DynamicRelaxation dr(model, fe.dr);
  dr.setup();
  summary.phase("stable_step", MPI_Wtime() - t0);
  if (!summary.rank())
    std::printf(
        "[tension] %lld %s bricks, %lld nodes, %d rank(s); lambda_max: Gershgorin %.4e, Lanczos %.4e 1/s^2 "
        "(%d its, %s); dt = %.4e s, mass scale %.4g\n",
        static_cast<long long>(mesh.global_cells()), hex8::element_name(model.element()),
        static_cast<long long>(mesh.global_nodes()), ranks, dr.eigen_unscaled().gershgorin,
        dr.eigen_unscaled().lanczos, dr.eigen_unscaled().iterations,
        dr.eigen_unscaled().converged ? "converged" : "NOT converged: Gershgorin used", dr.dt(),
        model.mass_scale());
  Progress progress(ctx.comm, "tension", 0, 5.0);  // runs to convergence: no known end
  PetscLogStage stage;
  FEDEM_PETSC(PetscLogStageRegister("FE relaxation", &stage));
  FEDEM_PETSC(PetscLogStagePush(stage));
  t0 = MPI_Wtime();
  DrResult r;
  if (solver == "direct") {
    solve_static_direct(model, model.displacement());
    model.refresh_local();
    r.converged = true;
    r.residual_ratio = dr.residual_ratio();
  } else {
    r = dr.solve([&](std::int64_t step, double ratio) {
      progress.update(step, step * dr.dt(), [ratio] { return ratio; });
    });
  }
  const double relax_seconds = MPI_Wtime() - t0;
  FEDEM_PETSC(PetscLogStagePop());
  progress.finish(r.steps, r.steps * dr.dt(), r.residual_ratio);

  // 4. Measurements and output.
  const double force = grip_force(model, grips);
  const double stiffness = force / (strain * grips.tributary_width);
  const double rib_strain = rib_gauge_strain(model, fe.grid);
  const double rib_stiffness = force / (rib_strain * grips.tributary_width);
  const double expected = expected_tension_stiffness(fe.grid, fe.grid_material.young);
  double output_seconds = 0;
  if (fe.output) {
    t0 = MPI_Wtime();
    FeOutput out(out_dir, "geogrid");
    out.write(model, r.steps * dr.dt(), r.steps);
    output_seconds = MPI_Wtime() - t0;
  }
  const double us_per_element_step =
      r.steps > 0 ? 1e6 * relax_seconds / (static_cast<double>(mesh.global_cells()) * r.steps) : 0.0;

  summary.phase("relaxation", relax_seconds);
  summary.phase("output", output_seconds);
  summary.phase(model.force_timer().name(), model.force_timer().seconds(), true);
  summary.phase(dr.update_timer().name(), dr.update_timer().seconds(), true);
  summary.set("study", "geogrid_tension");
  summary.set("strain", strain);
  summary.set("grip_length_m", grips.grip_length);
  summary.set("tributary_width_m", grips.tributary_width);
  summary.set("pull_force_N", force);
  summary.set("secant_stiffness_kN_per_m", stiffness / 1e3);
  summary.set("secant_stiffness_definition",
              "grip to grip: pull_force_N / (strain x tributary_width_m), strain = grip stretch / "
              "grip_length_m; the whole sheet, junctions included (the SS-0 index-test measure, the one "
              "required within 2 % of expected_stiffness_kN_per_m); mesh-dependent, +5.1 % (hex8) / +4.8 % "
              "(hex8_im) at 4/1/1 bricks per segment/width/thickness, +1.9 % / +1.6 % at 32/2/1, about "
              "+1.2 % converged");
  summary.set("rib_gauge_strain", rib_strain);
  summary.set("rib_secant_stiffness_kN_per_m", rib_stiffness / 1e3);
  summary.set("rib_secant_stiffness_definition",
              "rib gauge: pull_force_N / (rib_gauge_strain x tributary_width_m), rib_gauge_strain = mean "
              "strain of the longitudinal rib segments between junctions; the rib section alone, E A/pitch "
              "within 1 % at any mesh; below secant_stiffness_kN_per_m by the junctions' stiffening");
  summary.set("expected_stiffness_kN_per_m", expected / 1e3);
  summary.set("stiffness_error", stiffness / expected - 1);
  summary.set("rib_stiffness_error", rib_stiffness / expected - 1);
  summary.set("segment_elements", fe.grid.segment_elements);
  summary.set("width_elements", fe.grid.width_elements);
  summary.set("thickness_elements", fe.grid.thickness_elements);
  summary.set("elements", mesh.global_cells());
  summary.set("nodes", mesh.global_nodes());
  summary.set("dt", dr.dt());
  summary.set("dt_stable", dr.dt_stable());
  summary.set("lambda_max_gershgorin", dr.eigen_unscaled().gershgorin);
  summary.set("lambda_max_lanczos", dr.eigen_unscaled().lanczos);
  summary.set("lanczos_iterations", static_cast<std::int64_t>(dr.eigen_unscaled().iterations));
  summary.set("lanczos_converged", dr.eigen_unscaled().converged);
  summary.set("element", hex8::element_name(model.element()));
  summary.set("mass_scale", model.mass_scale());
  summary.set("solver", solver);
  summary.set("steps", r.steps);
  summary.set("converged", r.converged);
  summary.set("residual_ratio", r.residual_ratio);
  summary.set("damping_final", dr.damping());
  summary.set("us_per_element_step", us_per_element_step);
  // The stepping cost alone (internal force + update, no residual checks or progress lines).
  summary.set("us_per_element_step_kernels",
              r.steps > 0 ? 1e6 * (model.force_timer().seconds() + dr.update_timer().seconds()) /
                                (static_cast<double>(mesh.global_cells()) * r.steps)
                          : 0.0);
  summary.write();
  if (!summary.rank())
    std::printf(
        "[tension] %s after %lld steps (residual %.2e): pull %.3f N at %.2f %% strain, secant stiffness "
        "%.2f kN/m grip to grip (secant_stiffness_kN_per_m, %+.2f %% from E A/pitch = %.2f kN/m), "
        "%.2f kN/m on a rib gauge (rib_secant_stiffness_kN_per_m, %+.2f %%); %.3f us per element-step; "
        "%s/summary.json\n",
        r.converged ? "converged" : "NOT converged", static_cast<long long>(r.steps), r.residual_ratio, force,
        100 * strain, stiffness / 1e3, 100 * (stiffness / expected - 1), expected / 1e3, rib_stiffness / 1e3,
        100 * (rib_stiffness / expected - 1), us_per_element_step, out_dir.c_str());
  if (!r.converged && !allow_unconverged)
    throw Error("geogrid tension: dynamic relaxation did not converge in -fe_max_steps " +
                    std::to_string(fe.dr.max_steps) + " steps (residual ratio " +
                    std::to_string(r.residual_ratio) + ")",
                true);
}

}  // namespace fedem
