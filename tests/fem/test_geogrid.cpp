// The SS-0 sheet: uniaxial tension against E A / pitch (dynamic relaxation against the direct
// solve on the paper's mesh, the requirement on the deck's finer mesh), and the same loaded sheet
// giving the same bits (displacements, forces, masses, dt) at any number of ranks.
#include <gtest/gtest.h>

#include <cmath>

#include "fe_test_util.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/geogrid_mesh.hpp"
#include "fem/geogrid_tension.hpp"
#include "fem/static_solve.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

const hex8::Material kSS0{1.4e9, 0.3, 910};

// The mesh of inputs/geogrid-tension.opts (keep the two in step): 32 bricks per rib segment, 2
// across a rib, 1 through its thickness. Refinement study (tools/bench_fe_tension.sh, direct
// solve, grip-to-grip secant stiffness against E A/pitch = 183.84 kN/m), hex8: 4/1/1 (the paper's
// 1,951 bricks) +5.11 %, 16/4/1 +2.04 %, 32/2/1 +1.88 %, 32/8/1 +1.59 %, 64/8/1 +1.43 %,
// extrapolated +1.2 %; hex8_im 0.1-0.4 % lower at each; the thickness subdivision changes
// nothing; the rib-gauge value is within 1 % at every resolution.
constexpr int kDeckSegment = 32, kDeckWidth = 2, kDeckThickness = 1;

struct Tension {
  double grip_k = 0, rib_k = 0;  // N/m per metre of width
  std::int64_t steps = 0;        // dynamic-relaxation steps (0: direct solve)
  bool converged = false;
};

// One sheet pulled to 2 % strain, by dynamic relaxation (as the deck runs it) or by the direct
// static solve (the same linear problem, exactly).
Tension pull(MPI_Comm comm, const GeogridParams &p, bool relaxation,
             hex8::ElementType element = hex8::ElementType::hex8) {
  FeMesh mesh(comm, build_geogrid(p, 0.1, "g"));
  FeModel model(mesh, {kSS0}, hex8::Kinematics::small_strain, element);
  const double strain = 0.02;
  const TensionGrips grips = grip_for_tension(model, p, strain);
  Tension t;
  if (relaxation) {
    DrParams dp;
    dp.tolerance = 1e-7;
    DynamicRelaxation dr(model, dp);
    dr.setup();
    const DrResult r = dr.solve();
    t.steps = r.steps;
    t.converged = r.converged;
  } else {
    solve_static_direct(model, model.displacement());
    model.refresh_local();
    t.converged = true;
  }
  const double force = grip_force(model, grips);
  t.grip_k = force / (strain * grips.tributary_width);
  t.rib_k = force / (rib_gauge_strain(model, p) * grips.tributary_width);
  return t;
}

}  // namespace

TEST(Geogrid, UniaxialTensionStiffnessPerMetreWidth) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  GeogridParams paper;  // SS-0 defaults: 1951 bricks
  const double expected = expected_tension_stiffness(paper, kSS0.young);
  // E w t / pitch_y with the pitch from the 300 mm outer width: (300 - 3)/10 = 29.7 mm, so
  // 1.4e9 x 3e-3 x 1.3e-3 / 0.0297 = 183.84 kN/m (182.0 with the old 30 mm pitch of a sheet 3 mm too
  // wide). Exact arithmetic up to round-off.
  EXPECT_NEAR(expected, 1.4e9 * 3e-3 * 1.3e-3 / 0.0297, 1e-9 * expected);
  GeogridParams deck = paper;
  deck.segment_elements = kDeckSegment;
  deck.width_elements = kDeckWidth;
  deck.thickness_elements = kDeckThickness;

  const Tension dr = pull(comm, paper, true);
  const Tension direct = pull(comm, paper, false);
  const Tension fine = pull(comm, deck, false);
  const Tension dr_im = pull(comm, paper, true, hex8::ElementType::hex8_im);
  const Tension direct_im = pull(comm, paper, false, hex8::ElementType::hex8_im);
  if (rank_of(comm) == 0) {
    std::printf(
        "[tension] E A/pitch = %.2f kN/m; secant stiffness per metre width, grip to grip / rib gauge:\n",
        expected / 1e3);
    const std::pair<const char *, const Tension *> rows[5] = {{"1951 bricks, relaxation", &dr},
                                                              {"1951 bricks, direct    ", &direct},
                                                              {"deck mesh, direct     ", &fine},
                                                              {"1951 hex8_im, relaxation", &dr_im},
                                                              {"1951 hex8_im, direct   ", &direct_im}};
    for (const auto &[name, t] : rows)
      std::printf("[tension]   %s: %.2f kN/m (%+.2f %%) / %.2f kN/m (%+.2f %%), %lld DR steps\n", name,
                  t->grip_k / 1e3, 100 * (t->grip_k / expected - 1), t->rib_k / 1e3,
                  100 * (t->rib_k / expected - 1), static_cast<long long>(t->steps));
  }
  EXPECT_TRUE(dr.converged);
  // Dynamic relaxation reaches the static answer on the real sheet.
  EXPECT_NEAR(dr.grip_k, direct.grip_k, 1e-5 * direct.grip_k);
  EXPECT_NEAR(dr.rib_k, direct.rib_k, 1e-5 * direct.rib_k);
  // The requirement, at the deck's resolution: grip to grip within 2 % of E A/pitch.
  EXPECT_NEAR(fine.grip_k, expected, 0.02 * expected);
  // Junctions tied to transverse ribs stiffen the sheet (grip to grip above the rib gauge, which
  // reads the rib section alone); the coarse mesh overstates it, and refinement lowers the
  // stiffness (a displacement-driven FE solution converges from above).
  EXPECT_NEAR(direct.rib_k, expected, 0.01 * expected);
  EXPECT_NEAR(fine.rib_k, expected, 0.005 * expected);
  EXPECT_GT(fine.grip_k, fine.rib_k);
  EXPECT_GT(direct.grip_k, 1.04 * expected);
  EXPECT_LT(direct.grip_k, 1.06 * expected);
  EXPECT_LT(fine.grip_k, direct.grip_k - 0.02 * expected);
  // The incompatible-modes brick: dynamic relaxation reaches its direct answer too, and on the same
  // mesh it is softer than hex8 (the condensed stiffness is below the full one) yet still above
  // E A/pitch grip to grip (the junctions' stiffening is physical, not locking).
  EXPECT_TRUE(dr_im.converged);
  EXPECT_NEAR(dr_im.grip_k, direct_im.grip_k, 1e-5 * direct_im.grip_k);
  EXPECT_LT(direct_im.grip_k, direct.grip_k);
  EXPECT_GT(direct_im.grip_k, 1.02 * expected);
  EXPECT_NEAR(direct_im.rib_k, expected, 0.01 * expected);
}

namespace {

// What a run leaves behind, gathered by node id on every rank.
struct SheetRun {
  std::vector<double> u, f_int, f_ext, mass;
  double dt = 0, damping = 0, residual = 0, gershgorin = 0, lanczos = 0, total_mass = 0, area = 0;
};

// A sheet gripped at both ends under a downward pressure on its top faces, total-Lagrangian,
// advanced a fixed number of dynamic-relaxation steps (adaptive damping, so the run's path depends
// on its global sums).
SheetRun loaded_sheet(MPI_Comm comm, std::int64_t steps, bool shuffle) {
  const GeogridParams p;
  const HexMesh sheet = build_geogrid(p, 0.0, "g");
  FeMesh mesh(comm, shuffle ? shuffled_cells(sheet, 17) : sheet);
  FeModel model(mesh, {kSS0}, hex8::Kinematics::total_lagrangian);
  const double x_lo = p.x_min(), x_hi = p.x_max();
  fix_box(model, NodeBox{{-1, -1, -1}, {x_lo, 1, 1}});
  fix_box(model, NodeBox{{x_hi, -1, -1}, {2, 1, 1}});
  SheetRun r;
  r.area = add_traction_box(model, NodeBox{{-1, -1, 0.5 * p.rib_thickness}, {2, 1, 0.5 * p.rib_thickness}},
                            {0, 0, -2e3});
  add_load_box(model, NodeBox{{0.5, -1, -1}, {0.6, 1, 1}}, {0.5, 0.2, -1.0});
  DrParams dp;
  dp.max_steps = steps;
  dp.tolerance = 1e-300;  // run exactly `steps` steps
  DynamicRelaxation dr(model, dp);
  dr.setup();
  dr.solve();
  r.u = gather_by_id(model, model.displacement());
  r.f_int = gather_by_id(model, model.internal_force());
  r.f_ext = gather_by_id(model, model.external_force());
  r.mass = gather_by_id(model, model.physical_mass());
  r.dt = dr.dt();
  r.damping = dr.damping();
  r.residual = dr.last_residual_ratio();
  r.gershgorin = dr.eigen_unscaled().gershgorin;
  r.lanczos = dr.eigen_unscaled().lanczos;
  r.total_mass = model.total_physical_mass();
  return r;
}

}  // namespace

// The same run on this communicator, with the cells shuffled, and on one rank, with the cells in
// the generator's order, gives the same bits: every nodal sum is exact (FeModel), every global sum
// that steers the run is exact (DynamicRelaxation), and the Lanczos estimate is rounded to 30 bits
// (stable_step.hpp). With the old floating-point assembly the displacements differed by 1.2e-12
// (np = 2) and 5.7e-12 (np = 3) relative after these steps, and the test fails at every np.
TEST(Geogrid, SameDisplacementsAtAnyRankCount) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const std::int64_t steps = 3000;
  const SheetRun run = loaded_sheet(comm, steps, true);
  // The one-rank answer, computed by every rank on its own.
  const SheetRun ref = loaded_sheet(PETSC_COMM_SELF, steps, false);
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < run.u.size(); ++k) {
    diff = std::fmax(diff, std::fabs(run.u[k] - ref.u[k]));
    scale = std::fmax(scale, std::fabs(ref.u[k]));
  }
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (rank_of(comm) == 0)
    std::printf(
        "[ranks] %d rank(s) vs 1: %lld steps, dt %.17g vs %.17g s, max |u - u_1| = %.3e m of max |u| = %.3e "
        "m, damping %.17g vs %.17g 1/s\n",
        size, (long long)steps, run.dt, ref.dt, diff, scale, run.damping, ref.damping);
  EXPECT_GT(scale, 1e-4);  // the sheet has really moved (sagged) by then
  EXPECT_TRUE(same_bits(run.u, ref.u)) << "displacements";
  EXPECT_TRUE(same_bits(run.f_int, ref.f_int)) << "internal forces";
  EXPECT_TRUE(same_bits(run.f_ext, ref.f_ext)) << "external forces (traction and box load)";
  EXPECT_TRUE(same_bits(run.mass, ref.mass)) << "lumped masses";
  EXPECT_TRUE(
      same_bits({run.dt, run.damping, run.residual, run.gershgorin, run.lanczos, run.total_mass, run.area},
                {ref.dt, ref.damping, ref.residual, ref.gershgorin, ref.lanczos, ref.total_mass, ref.area}))
      << "dt, damping, residual ratio, Gershgorin, Lanczos, total mass, loaded area";
}

namespace {

// A strip of the SS-0 sheet (3 longitudinal ribs, 21 transverse, 760 mm long) clamped over its end
// faces and loaded by a uniform pressure on its top faces, small strain, direct solve: the mean
// deflection of the nodes within 10 mm of midspan on the top face.
double strip_sag(MPI_Comm comm, int seg, int width, int thick, hex8::ElementType element, double pressure) {
  GeogridParams p;
  p.longitudinal_ribs = 3;
  p.width = 2 * 0.0297 + p.rib_width;  // the SS-0 pitch
  p.segment_elements = seg;
  p.width_elements = width;
  p.thickness_elements = thick;
  FeMesh mesh(comm, build_geogrid(p, 0.0, "g"));
  FeModel model(mesh, {kSS0}, hex8::Kinematics::small_strain, element);
  fix_box(model, NodeBox{{-1, -1, -1}, {p.x_min(), 1, 1}});
  fix_box(model, NodeBox{{p.x_max(), -1, -1}, {2, 1, 1}});
  add_traction_box(model, NodeBox{{-1, -1, 0.5 * p.rib_thickness}, {2, 1, 0.5 * p.rib_thickness}},
                   {0, 0, -pressure});
  Vec u = model.create_global_vec();
  solve_static_direct(model, u);
  double s = 0, n = 0;
  const PetscScalar *a;
  VecGetArrayRead(u, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    const double *x = mesh.reference_position(v);
    if (mesh.owned(v) && std::fabs(x[0] - p.center_x) < 0.01 && x[2] > 0.5 * p.rib_thickness - 1e-9) {
      s += a[mesh.owned_dof(v) + 2];
      n += 1;
    }
  }
  VecRestoreArrayRead(u, &a);
  VecDestroy(&u);
  return -sum_over_ranks(comm, s) / sum_over_ranks(comm, n);
}

}  // namespace

// The sheet in bending at the paper's mesh (4 bricks per segment, 1 across, 1 through the 1.3 mm
// thickness: bricks 8.7 mm long, aspect 6.7): hex8 locks, 15 times too stiff (1 + (a/h)^2 /
// (2 (1 + nu)) = 18 for a beam); hex8_im is 3 % softer than converged. The reference is hex8_im at
// 16/2/2, which 8/2/2 matches to 1 %; hex8 with 8 times the bricks through the thickness and 8
// times along (32/2/4) still locks.
TEST(Geogrid, SheetBendingAtThePapersMesh) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const double q = 1;  // Pa: a linear problem, the ratios do not depend on it
  const double full = strip_sag(comm, 4, 1, 1, hex8::ElementType::hex8, q);
  const double im = strip_sag(comm, 4, 1, 1, hex8::ElementType::hex8_im, q);
  const double im8 = strip_sag(comm, 8, 2, 2, hex8::ElementType::hex8_im, q);
  const double ref = strip_sag(comm, 16, 2, 2, hex8::ElementType::hex8_im, q);
  const double full_fine = strip_sag(comm, 32, 2, 4, hex8::ElementType::hex8, q);
  if (rank_of(comm) == 0)
    std::printf(
        "[sheet bending] midspan sag under %.0f Pa, clamped 760 mm strip of 3 ribs (mm): hex8_im 4/1/1 %.4f, "
        "8/2/2 %.4f, 16/2/2 %.4f (reference); hex8 4/1/1 %.4f, 32/2/4 %.4f; over the reference: hex8_im "
        "4/1/1 %.4f, hex8 4/1/1 %.4f, hex8 32/2/4 %.4f\n",
        q, 1e3 * im, 1e3 * im8, 1e3 * ref, 1e3 * full, 1e3 * full_fine, im / ref, full / ref,
        full_fine / ref);
  EXPECT_NEAR(im8 / ref, 1.0, 0.01);  // hex8_im has converged
  EXPECT_NEAR(im / ref, 1.0, 0.05);
  EXPECT_LT(full / ref, 0.1);       // hex8 at the paper's mesh bends a small fraction of what it should
  EXPECT_LT(full_fine / ref, 0.9);  // and still locks with 32 times the bricks
}
