// Verification against exact answers: the patch test on a distorted mesh, and cantilever and
// simply supported strips of bricks against Timoshenko beam theory under mesh refinement.
#include <gtest/gtest.h>

#include <cmath>

#include "fe_test_util.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/static_solve.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

const hex8::Material kSteelLike{2.0e11, 0.3, 7800};

}  // namespace

TEST(Verification, PatchTestOnDistortedMesh) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  FeMesh mesh(comm, box_mesh(4, 3, 3, {0, 0, 0}, {0.04, 0.03, 0.03}, 0.3));
  FeModel model(mesh, {kSteelLike}, hex8::Kinematics::small_strain);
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
        "[patch] distorted 4x3x3: max nodal error %.2e (relative), Sxx error %.2e, interior force %.2e\n",
        err, serr, fint);
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(serr, 1e-9);
  EXPECT_LT(fint, 1e-10);
  VecDestroy(&u);
}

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
