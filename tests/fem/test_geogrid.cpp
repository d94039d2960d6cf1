// The SS-0 sheet: uniaxial tension against E A / pitch, and the same loaded sheet giving the same
// displacements at any number of ranks.
#include <gtest/gtest.h>

#include <cmath>

#include "fe_test_util.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/geogrid_mesh.hpp"
#include "fem/geogrid_tension.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {
const hex8::Material kSS0{1.4e9, 0.3, 910};
}

TEST(Geogrid, UniaxialTensionStiffnessPerMetreWidth) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const GeogridParams p;  // SS-0 defaults: 1951 bricks
  FeMesh mesh(comm, build_geogrid(p, 0.1, "g"));
  FeModel model(mesh, {kSS0}, hex8::Kinematics::small_strain);
  const double strain = 0.02;
  const TensionGrips grips = grip_for_tension(model, p, strain);
  DrParams dp;
  dp.tolerance = 1e-7;
  DynamicRelaxation dr(model, dp);
  dr.setup();
  const DrResult r = dr.solve();
  ASSERT_TRUE(r.converged);
  const double force = grip_force(model, grips);
  const double expected = expected_tension_stiffness(p, kSS0.young);
  const double grip_k = force / (strain * grips.tributary_width);
  const double rib_k = force / (rib_gauge_strain(model, p) * grips.tributary_width);
  if (rank_of(comm) == 0)
    std::printf(
        "[tension] %lld DR steps: pull %.3f N; stiffness per metre width %.2f kN/m on a rib gauge (%+.2f "
        "%%), "
        "%.2f kN/m grip to grip (%+.2f %%); E A/pitch = %.2f kN/m\n",
        (long long)r.steps, force, rib_k / 1e3, 100 * (rib_k / expected - 1), grip_k / 1e3,
        100 * (grip_k / expected - 1), expected / 1e3);
  EXPECT_NEAR(expected, 182e3, 0.5e3);
  EXPECT_NEAR(rib_k, expected, 0.02 * expected);
  // Junctions tied to transverse ribs stiffen the sheet: a few per cent above, never below.
  EXPECT_GT(grip_k, expected);
  EXPECT_LT(grip_k, 1.06 * expected);
}

namespace {

// A sheet gripped at both ends under a downward pressure on its top faces, total-Lagrangian,
// advanced a fixed number of dynamic-relaxation steps. Returns the displacements by node id.
std::vector<double> loaded_sheet(MPI_Comm comm, std::int64_t steps, double *dt) {
  const GeogridParams p;
  FeMesh mesh(comm, build_geogrid(p, 0.0, "g"));
  FeModel model(mesh, {kSS0}, hex8::Kinematics::total_lagrangian);
  const double x_lo = p.center_x - 0.5 * p.length - 0.5 * p.rib_width;
  const double x_hi = p.center_x + 0.5 * p.length + 0.5 * p.rib_width;
  fix_box(model, Box{{-1, -1, -1}, {x_lo, 1, 1}});
  fix_box(model, Box{{x_hi, -1, -1}, {2, 1, 1}});
  add_traction_box(model, Box{{-1, -1, 0.5 * p.rib_thickness}, {2, 1, 0.5 * p.rib_thickness}}, {0, 0, -2e3});
  add_load_box(model, Box{{0.5, -1, -1}, {0.6, 1, 1}}, {0.5, 0.2, -1.0});
  DrParams dp;
  dp.max_steps = steps;
  dp.tolerance = 1e-300;  // run exactly `steps` steps
  DynamicRelaxation dr(model, dp);
  dr.setup();
  dr.solve();
  *dt = dr.dt();
  return gather_by_id(model, model.displacement());
}

}  // namespace

TEST(Geogrid, SameDisplacementsAtAnyRankCount) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const std::int64_t steps = 3000;
  double dt = 0, dt_ref = 0;
  const std::vector<double> u = loaded_sheet(comm, steps, &dt);
  // The one-rank answer, computed by every rank on its own.
  const std::vector<double> ref = loaded_sheet(PETSC_COMM_SELF, steps, &dt_ref);
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    diff = std::fmax(diff, std::fabs(u[k] - ref[k]));
    scale = std::fmax(scale, std::fabs(ref[k]));
  }
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (rank_of(comm) == 0)
    std::printf(
        "[ranks] %d rank(s) vs 1: %lld steps, dt %.17g vs %.17g s, max |u - u_1| = %.3e m of max |u| = %.3e "
        "m "
        "(%.2e relative)\n",
        size, (long long)steps, dt, dt_ref, diff, scale, diff / scale);
  EXPECT_GT(scale, 1e-4);  // the sheet has really moved (sagged) by then
  EXPECT_LT(diff / scale, 1e-9);
  EXPECT_NEAR(dt, dt_ref, 1e-12 * dt_ref);
}
