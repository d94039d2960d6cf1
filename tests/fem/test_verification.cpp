// Verification against exact answers: the patch test on a distorted mesh (both elements),
// cantilever and simply supported strips of bricks against Timoshenko beam theory under mesh
// refinement, and a slender cantilever one brick thick (a rib) where hex8_im bends right and hex8
// locks.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "fe_test_util.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/static_solve.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

const hex8::Material kSteelLike{2.0e11, 0.3, 7800};

}  // namespace

// Both elements: hex8_im passes through the det J0 / det J scaling of its modes' derivatives.
class PatchTest : public ::testing::TestWithParam<hex8::ElementType> {};

TEST_P(PatchTest, OnDistortedMesh) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  FeMesh mesh(comm, box_mesh(4, 3, 3, {0, 0, 0}, {0.04, 0.03, 0.03}, 0.3));
  FeModel model(mesh, {kSteelLike}, hex8::Kinematics::small_strain, GetParam());
  const double A[3][3] = {{1e-3, 2e-4, -3e-4}, {5e-4, -2e-3, 1e-4}, {-1e-4, 3e-4, 4e-4}};
  auto linear = [&](const double *x) {
    std::array<double, 3> u;
    for (int i = 0; i < 3; ++i) u[i] = 1e-6 * (i + 1) + A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    return u;
  };
  // Boundary nodes take the linear field (one collective call for all of them: each rank names
  // its own, a different number per rank); the interior is solved for.
  std::vector<PetscInt> boundary;
  std::vector<std::array<double, 3>> values;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    const double *x = mesh.reference_position(v);
    const bool on = std::fabs(x[0]) < 1e-12 || std::fabs(x[0] - 0.04) < 1e-12 || std::fabs(x[1]) < 1e-12 ||
                    std::fabs(x[1] - 0.03) < 1e-12 || std::fabs(x[2]) < 1e-12 ||
                    std::fabs(x[2] - 0.03) < 1e-12;
    if (on) {
      boundary.push_back(v);
      values.push_back(linear(x));
    }
  }
  model.constrain_local_nodes(boundary, kAllComponents, values);
  // 4x3x3 bricks: 5 x 4 x 4 nodes, of which 3 x 2 x 2 are interior.
  std::int64_t fixed_local = 0;
  for (char c : model.constrained()) fixed_local += c;
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, double(fixed_local)), 3.0 * (5 * 4 * 4 - 3 * 2 * 2));
  Vec u = model.create_global_vec();
  solve_static_direct(model, u);
  double err = 0, scale = 0;
  const PetscScalar *a;
  VecGetArrayRead(u, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v)) {
      const auto ue = linear(mesh.reference_position(v));
      for (int i = 0; i < 3; ++i) {
        err = std::fmax(err, std::fabs(a[mesh.owned_dof(v) + i] - ue[i]));
        scale = std::fmax(scale, std::fabs(ue[i]));
      }
    }
  VecRestoreArrayRead(u, &a);
  err = max_over_ranks(comm, err) / max_over_ranks(comm, scale);
  // Element stresses are the constant exact stress.
  VecCopy(u, model.displacement());
  model.refresh_local();
  const hex8::Lame m = hex8::Lame::of(kSteelLike);
  const double tr = A[0][0] + A[1][1] + A[2][2];
  const double sxx = 2 * m.mu * A[0][0] + m.lambda * tr;
  double serr = 0;
  for (const auto &s : model.element_stress())
    serr = std::fmax(serr, std::fabs(s.sxx - sxx) / std::fabs(sxx));
  serr = max_over_ranks(comm, serr);
  // Internal forces at interior nodes vanish for the exact field.
  model.compute_internal_force();
  double fmax = 0, fint = 0;
  VecGetArrayRead(model.internal_force(), &a);
  for (std::size_t d = 0; d < model.constrained().size(); ++d) {
    fmax = std::fmax(fmax, std::fabs(a[d]));
    if (!model.constrained()[d]) fint = std::fmax(fint, std::fabs(a[d]));
  }
  VecRestoreArrayRead(model.internal_force(), &a);
  fint = max_over_ranks(comm, fint) / max_over_ranks(comm, fmax);
  if (rank_of(comm) == 0)
    std::printf(
        "[patch] %s, distorted 4x3x3: max nodal error %.2e (relative), Sxx error %.2e, interior force %.2e\n",
        hex8::element_name(GetParam()), err, serr, fint);
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(serr, 1e-9);
  EXPECT_LT(fint, 1e-10);
  VecDestroy(&u);
}

INSTANTIATE_TEST_SUITE_P(Elements, PatchTest,
                         ::testing::Values(hex8::ElementType::hex8, hex8::ElementType::hex8_im),
                         [](const auto &info) { return std::string(hex8::element_name(info.param)); });

namespace {

// Deflection (m) of the strip: the mean uz of the owned nodes at x = x_probe, z = z_probe.
double probe_uz(const FeModel &model, Vec u, double x_probe, double z_probe) {
  const FeMesh &mesh = model.mesh();
  double s = 0, n = 0;
  const PetscScalar *a;
  VecGetArrayRead(u, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    const double *x = mesh.reference_position(v);
    if (mesh.owned(v) && std::fabs(x[0] - x_probe) < 1e-9 && std::fabs(x[2] - z_probe) < 1e-9) {
      s += a[mesh.owned_dof(v) + 2];
      n += 1;
    }
  }
  VecRestoreArrayRead(u, &a);
  return sum_over_ranks(model.comm(), s) / sum_over_ranks(model.comm(), n);
}

// Strip L x b x h along x, nu = 0 (so the 3D and beam answers share their assumptions).
struct Strip {
  double L = 0.2, b = 0.01, h = 0.01, E = 2e11, P = 100.0;
  double I() const { return b * h * h * h / 12; }
  double GA_shear() const { return (5.0 / 6.0) * E / 2 * b * h; }  // kappa G A, G = E/2 at nu = 0
};

}  // namespace

TEST(Verification, CantileverConvergesToBeamTheory) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Strip s;
  const double exact = s.P * s.L * s.L * s.L / (3 * s.E * s.I()) + s.P * s.L / s.GA_shear();
  const int nz_list[4] = {2, 4, 8, 16};  // even, so nodes lie on the neutral plane
  std::vector<double> errors;
  for (int nz : nz_list) {
    const int nx = 10 * nz, ny = 1;
    FeMesh mesh(comm, box_mesh(nx, ny, nz, {0, 0, 0}, {s.L, s.b, s.h}));
    FeModel model(mesh, {hex8::Material{s.E, 0.0, 7800}}, hex8::Kinematics::small_strain);
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
    // Tip shear P on the end face as a uniform traction.
    add_traction_box(model, NodeBox{{s.L, -1, -1}, {s.L, 1, 1}}, {0, 0, -s.P / (s.b * s.h)});
    Vec u = model.create_global_vec();
    solve_static_direct(model, u);
    const double tip = -probe_uz(model, u, s.L, s.h / 2);
    errors.push_back(std::fabs(tip - exact) / exact);
    if (rank_of(comm) == 0)
      std::printf("[cantilever] %3d x %d x %d bricks: tip %.6e m, beam theory %.6e m, error %.3f %%\n", nx,
                  ny, nz, tip, exact, 100 * errors.back());
    VecDestroy(&u);
  }
  // Fully integrated bricks lock in bending (error ~ (element length / depth)^2 x const at a
  // fixed aspect ratio of 10 here): second-order convergence, 1.5 % at 16 bricks through the depth.
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], 0.4 * errors[k - 1]);
  EXPECT_LT(errors.back(), 0.015);
}

TEST(Verification, SimplySupportedStripConvergesToBeamTheory) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Strip s;
  const double q = s.P / s.L;  // N/m, as a body force
  const double exact = 5 * q * std::pow(s.L, 4) / (384 * s.E * s.I()) + q * s.L * s.L / (8 * s.GA_shear());
  const int nz_list[4] = {2, 4, 8, 16};
  std::vector<double> errors;
  for (int nz : nz_list) {
    const int nx = 10 * nz, ny = 1;
    FeMesh mesh(comm, box_mesh(nx, ny, nz, {0, 0, 0}, {s.L, s.b, s.h}));
    hex8::Material mat{s.E, 0.0, 1.0};
    FeModel model(mesh, {mat}, hex8::Kinematics::small_strain);
    // End sections held vertically (uz = 0 on both end faces, free to rotate); one end also
    // holds ux at the neutral axis, and y is held at one line so the strip cannot slide.
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}}, {false, false, true});
    fix_box(model, NodeBox{{s.L, -1, -1}, {s.L, 1, 1}}, {false, false, true});
    fix_box(model, NodeBox{{-1, -1, s.h / 2}, {0, 1, s.h / 2}}, {true, true, false});
    // Body force so that the load per length is q (density 1 kg/m^3, acceleration q/A).
    model.add_body_force({0, 0, -q / (s.b * s.h)});
    Vec u = model.create_global_vec();
    solve_static_direct(model, u);
    const double mid = -probe_uz(model, u, s.L / 2, s.h / 2);
    errors.push_back(std::fabs(mid - exact) / exact);
    if (rank_of(comm) == 0)
      std::printf(
          "[simply supported] %3d x %d x %2d bricks: midspan %.6e m, beam theory %.6e m, error %.3f %%\n", nx,
          ny, nz, mid, exact, 100 * errors.back());
    VecDestroy(&u);
  }
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], 0.4 * errors[k - 1]);
  EXPECT_LT(errors.back(), 0.015);
}

namespace {

// A cantilever one brick thick and one brick wide, a rib's section (3 mm wide, 1.3 mm thick), of
// `n` bricks each 10 times longer than thick, clamped at x = 0, centred on y = z = 0.
struct SlenderCantilever {
  double b = 3e-3, h = 1.3e-3, a = 13e-3, E = 1.4e9;
  int n = 10;
  double L() const { return n * a; }
  double I() const { return b * h * h * h / 12; }
  HexMesh mesh() const { return box_mesh(n, 1, 1, {0, -b / 2, -h / 2}, {L(), b / 2, h / 2}); }
};

// The exact field of pure bending about y with curvature kappa (sigma_xx = -E kappa z, no other
// stress): u = (-kappa x z, nu kappa y z, kappa/2 (x^2 + nu (z^2 - y^2))).
std::array<double, 3> pure_bending(double kappa, double nu, const double *x) {
  return {-kappa * x[0] * x[2], nu * kappa * x[1] * x[2],
          0.5 * kappa * (x[0] * x[0] + nu * (x[2] * x[2] - x[1] * x[1]))};
}

// Tip shear P (uniform traction on the end face), clamped root, nu = 0 (so that the 3D clamp and
// the beam share their assumptions: with nu = 0.3 the clamp's restraint of the cross-section's
// Poisson contraction stiffens a rib this short by another 1.4 % at 10 bricks, 6 % at 2, an effect
// of the boundary condition, not of the element). Mean tip uz over Timoshenko's answer.
double tip_load_ratio(MPI_Comm comm, const SlenderCantilever &s, hex8::ElementType element) {
  const double P = 0.01, A = s.b * s.h, L = s.L(), G = s.E / 2;
  FeMesh mesh(comm, s.mesh());
  FeModel model(mesh, {hex8::Material{s.E, 0.0, 910}}, hex8::Kinematics::small_strain, element);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  add_traction_box(model, NodeBox{{L, -1, -1}, {L, 1, 1}}, {0, 0, -P / A});
  Vec u = model.create_global_vec();
  solve_static_direct(model, u);
  const double beam = P * L * L * L / (3 * s.E * s.I()) + P * L / (5.0 / 6.0 * G * A);
  const double tip = -(probe_uz(model, u, L, -s.h / 2) + probe_uz(model, u, L, s.h / 2)) / 2;
  VecDestroy(&u);
  return tip / beam;
}

// End moment M = E I kappa as the consistent nodal forces of sigma_xx = -E kappa z on the end face
// (one brick across: -+E kappa b h^2/24 at each corner), the root held at the exact field (u_x = 0
// there; the cross-section deforms by Poisson's ratio as in the exact field), nu = 0.3. Returns
// the worst nodal |u - exact| over the exact tip deflection, and the mean tip uz over the exact.
std::pair<double, double> end_moment(MPI_Comm comm, const SlenderCantilever &s, hex8::ElementType element) {
  const double nu = 0.3, kappa = 0.2, L = s.L();  // 1/m: a tip deflection of 1.7 mm at n = 10
  FeMesh mesh(comm, s.mesh());
  FeModel model(mesh, {hex8::Material{s.E, nu, 910}}, hex8::Kinematics::small_strain, element);
  std::vector<PetscInt> root;
  std::vector<std::array<double, 3>> values;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.reference_position(v)[0] < 1e-12) {
      root.push_back(v);
      values.push_back(pure_bending(kappa, nu, mesh.reference_position(v)));
    }
  model.constrain_local_nodes(root, kAllComponents, values);
  const double edge = s.E * kappa * s.b * s.h * s.h / 12;  // per edge of two corner nodes
  add_load_box(model, NodeBox{{L, -1, s.h / 2}, {L, 1, s.h / 2}}, {-edge, 0, 0});
  add_load_box(model, NodeBox{{L, -1, -s.h / 2}, {L, 1, -s.h / 2}}, {edge, 0, 0});
  Vec u = model.create_global_vec();
  solve_static_direct(model, u);
  const double corner[3] = {L, s.b / 2, s.h / 2};  // every tip corner has the same exact uz
  const double tip = pure_bending(kappa, nu, corner)[2];
  double err = 0;
  const PetscScalar *a;
  VecGetArrayRead(u, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v)) {
      const auto ue = pure_bending(kappa, nu, mesh.reference_position(v));
      for (int i = 0; i < 3; ++i) err = std::fmax(err, std::fabs(a[mesh.owned_dof(v) + i] - ue[i]));
    }
  VecRestoreArrayRead(u, &a);
  const double mean_tip = (probe_uz(model, u, L, -s.h / 2) + probe_uz(model, u, L, s.h / 2)) / 2;
  VecDestroy(&u);
  return {max_over_ranks(comm, err) / tip, mean_tip / tip};
}

}  // namespace

// A rib-like cantilever one brick thick, bricks of aspect ratio 10 (length / thickness): hex8_im
// is within 2 % of beam theory under a tip load from 4 bricks on (second-order convergence under
// the linearly varying moment) and exact (round-off) under a pure end moment at any count; the
// fully integrated brick on the same mesh locks (it bends 2 % of what it should), so a mix-up of
// the two elements fails here.
TEST(Verification, SlenderCantileverOneBrickThick) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  SlenderCantilever s;
  const int counts[3] = {2, 4, 10};
  double im_tip[3], full_tip[3], im_err[3], im_moment[3], full_moment[3];
  for (int k = 0; k < 3; ++k) {
    s.n = counts[k];
    im_tip[k] = tip_load_ratio(comm, s, hex8::ElementType::hex8_im);
    full_tip[k] = tip_load_ratio(comm, s, hex8::ElementType::hex8);
    std::tie(im_err[k], im_moment[k]) = end_moment(comm, s, hex8::ElementType::hex8_im);
    full_moment[k] = end_moment(comm, s, hex8::ElementType::hex8).second;
    if (rank_of(comm) == 0)
      std::printf(
          "[slender cantilever] %2d bricks of %.0f x %.1f x %.1f mm (aspect 10): tip load / beam theory: "
          "hex8_im %.4f, hex8 %.4f; end moment tip / exact: hex8_im %.10f (worst nodal error %.1e), hex8 "
          "%.4f\n",
          s.n, 1e3 * s.a, 1e3 * s.b, 1e3 * s.h, im_tip[k], full_tip[k], im_moment[k], im_err[k],
          full_moment[k]);
  }
  EXPECT_GT(std::fabs(1 - im_tip[0]), 3.5 * std::fabs(1 - im_tip[1]));  // second order: 6.3 % -> 1.6 %
  for (int k = 0; k < 3; ++k) {
    if (counts[k] >= 4) {
      EXPECT_NEAR(im_tip[k], 1.0, 0.02) << counts[k] << " bricks";
    }
    // Exact for a constant moment on rectangular bricks: the nodal error is the round-off of the
    // direct solve, whose condition number grows with the slenderness (measured 2e-11 to 6e-9
    // relative at np 1 and 2, depending on MUMPS' ordering); an element that only converged
    // would be off by about the tip-load error, 1e-3 or more.
    EXPECT_LT(im_err[k], 1e-7) << counts[k] << " bricks";
    // hex8 locks: the parasitic shear makes it 1 + (a/h)^2 / (2 (1 + nu)) times too stiff in
    // bending at aspect a/h = 10: 51 at nu = 0 (0.0196 measured), 39.5 at nu = 0.3 (0.0254).
    EXPECT_LT(full_tip[k], 0.05) << counts[k] << " bricks";
    EXPECT_LT(full_moment[k], 0.05) << counts[k] << " bricks";
  }
}
