// The explicit solver: lambda_max estimates against a dense eigen-solve, dynamic relaxation
// against the direct static solve, mass scaling, and total-Lagrangian membrane action.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "fe_test_util.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/stable_step.hpp"
#include "fem/static_solve.hpp"
#include "mpi/error.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

const hex8::Material kGrid{1.4e9, 0.3, 910};

// Relative max-norm difference of two nodal fields gathered by id.
double rel_diff(const std::vector<double> &a, const std::vector<double> &b) {
  double d = 0, s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d = std::fmax(d, std::fabs(a[k] - b[k]));
    s = std::fmax(s, std::fabs(b[k]));
  }
  return d / s;
}

}  // namespace

TEST(StableStep, EstimatesBracketTheDenseEigenvalue) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh serial = box_mesh(4, 2, 2, {0, 0, 0}, {0.04, 0.01, 0.005}, 0.25);
  FeMesh mesh(comm, serial);
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  const EigenEstimate e = estimate_lambda_max(model, 40);

  // The same problem assembled densely from the serial mesh, on every rank.
  const int nn = static_cast<int>(serial.num_nodes()), nd = 3 * nn;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nd, nd);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(nd);
  const hex8::Lame lame = hex8::Lame::of(kGrid);
  for (std::int64_t c = 0; c < serial.num_cells(); ++c) {
    double X[8][3], Ke[24][24], me[8];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) X[a][i] = serial.coords[3 * serial.cells[8 * c + a] + i];
    hex8::Geometry g;
    ASSERT_TRUE(hex8::compute_geometry(X, g));
    hex8::stiffness(g, lame, Ke);
    hex8::lumped_mass(g, kGrid.density, me);
    for (int a = 0; a < 8; ++a) {
      const int na = static_cast<int>(serial.cells[8 * c + a]);
      for (int i = 0; i < 3; ++i) {
        M(3 * na + i) += me[a];
        for (int b = 0; b < 8; ++b)
          for (int j = 0; j < 3; ++j)
            K(3 * na + i, 3 * serial.cells[8 * c + b] + j) += Ke[3 * a + i][3 * b + j];
      }
    }
  }
  std::vector<int> free;
  for (int n = 0; n < nn; ++n)
    if (serial.coords[3 * n] > 1e-12)
      for (int i = 0; i < 3; ++i) free.push_back(3 * n + i);
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd A(nf, nf);
  double gersh = 0;
  for (int r = 0; r < nf; ++r) {
    double row = 0;
    for (int c = 0; c < nf; ++c) {
      A(r, c) = K(free[r], free[c]) / std::sqrt(M(free[r]) * M(free[c]));
      row += std::fabs(K(free[r], free[c]));
    }
    gersh = std::fmax(gersh, row / M(free[r]));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
  const double lmax = es.eigenvalues()(nf - 1);
  if (rank_of(comm) == 0)
    std::printf(
        "[eig] %d free dofs: dense lambda_max %.6e, PETSc Lanczos %.6e (%d its, %.3f %% low), Gershgorin "
        "%.6e (dense %.6e), 1/s^2\n",
        nf, lmax, e.lanczos, e.iterations, 100 * (1 - e.lanczos / lmax), e.gershgorin, gersh);
  EXPECT_GE(e.gershgorin, lmax);
  EXPECT_NEAR(e.gershgorin, gersh, 1e-10 * gersh);  // Eq. 3 exactly, not a looser element-wise bound
  EXPECT_GE(e.gershgorin, e.lanczos);
  EXPECT_LE(e.lanczos, lmax * (1 + 1e-8));
  EXPECT_GT(e.lanczos, 0.95 * lmax);
}

TEST(DynamicRelaxation, ConvergesToTheDirectStaticSolution) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  FeMesh mesh(comm, box_mesh(12, 2, 2, {0, 0, 0}, {0.06, 0.01, 0.005}, 0.2));
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  add_load_box(model, NodeBox{{0.06, -1, -1}, {0.06, 1, 1}}, {1.0, 0.5, -2.0});
  Vec ref = model.create_global_vec();
  solve_static_direct(model, ref);
  DrParams p;
  p.tolerance = 1e-10;
  p.max_steps = 400000;
  DynamicRelaxation dr(model, p);
  dr.setup();
  const DrResult r = dr.solve();
  const double err = rel_diff(gather_by_id(model, model.displacement()), gather_by_id(model, ref));
  if (rank_of(comm) == 0)
    std::printf(
        "[dr] %lld steps of dt %.3e s (stable %.3e s), residual ratio %.2e, |u - u_direct|/|u_direct| = "
        "%.2e\n",
        (long long)r.steps, dr.dt(), dr.dt_stable(), r.residual_ratio, err);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(err, 1e-6);
  VecDestroy(&ref);
}

TEST(DynamicRelaxation, MassScalingMakesARequestedStepStable) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  FeMesh mesh(comm, box_mesh(8, 2, 1, {0, 0, 0}, {0.04, 0.01, 0.002}));
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  add_load_box(model, NodeBox{{0.04, -1, -1}, {0.04, 1, 1}}, {0, 0, -0.1});
  DrParams p;
  p.tolerance = 1e-8;
  p.max_steps = 200000;
  DynamicRelaxation plain(model, p);
  plain.setup();
  const double dt0 = plain.dt_stable();
  // A step 20 times the physical stable step (as n DE steps would ask): "auto" scales the masses
  // by (20 / safety)^2 so that it is stable.
  p.mass_scaling = MassScaling::automatic;
  DynamicRelaxation scaled(model, p);
  const double target = 20 * dt0;
  scaled.setup(target);
  EXPECT_DOUBLE_EQ(scaled.dt(), target);
  EXPECT_NEAR(model.mass_scale(), std::pow(20 / p.dt_safety, 2), 1e-9 * model.mass_scale());
  EXPECT_GE(p.dt_safety * scaled.dt_stable(), target * (1 - 1e-12));
  const DrResult r = scaled.solve();
  Vec ref = model.create_global_vec();
  solve_static_direct(model, ref);
  const double err = rel_diff(gather_by_id(model, model.displacement()), gather_by_id(model, ref));
  if (rank_of(comm) == 0)
    std::printf("[mass scaling] dt %.3e s = 20 x physical stable step, mass x %.1f: %lld steps, error %.2e\n",
                scaled.dt(), model.mass_scale(), (long long)r.steps, err);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(err, 1e-5);
  // A given factor s: masses times s, stable step times sqrt(s).
  p.mass_scaling = MassScaling::factor;
  p.mass_factor = 4;
  DynamicRelaxation factor(model, p);
  factor.setup();
  EXPECT_DOUBLE_EQ(model.mass_scale(), 4.0);
  EXPECT_NEAR(factor.dt_stable(), 2 * dt0, 1e-9 * dt0);
  EXPECT_NEAR(factor.dt(), p.dt_safety * 2 * dt0, 1e-9 * dt0);
  // Without scaling the same step is refused, collectively.
  p.mass_scaling = MassScaling::none;
  DynamicRelaxation refused(model, p);
  EXPECT_THROW(refused.setup(target), Error);
  VecDestroy(&ref);
}

TEST(DynamicRelaxation, DivergenceIsACollectiveError) {
  // A step 1.6 times the stable one, undamped: the highest mode grows until the nodal forces leave
  // the exact sums' range (4e12 N), and the next check stops the run on every rank alike.
  MPI_Comm comm = PETSC_COMM_WORLD;
  FeMesh mesh(comm, box_mesh(6, 2, 2, {0, 0, 0}, {0.03, 0.01, 0.01}, 0.2));
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  add_load_box(model, NodeBox{{0.03, -1, -1}, {0.03, 1, 1}}, {0, 0, -1.0});
  DrParams p;
  p.dt_safety = 1.6;
  p.damping_mode = DampingMode::fixed;
  p.damping = 0;
  p.tolerance = 1e-300;
  p.max_steps = 200000;
  DynamicRelaxation dr(model, p);
  dr.setup();
  bool collective = false;
  try {
    dr.solve();
  } catch (const Error &e) {
    collective = e.collective();
    if (rank_of(comm) == 0) std::printf("[diverged] %s\n", e.what());
  }
  EXPECT_TRUE(collective);
  EXPECT_LT(dr.steps(), p.max_steps);
}

TEST(TotalLagrangian, ClampedStripCarriesMembraneTension) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const double L = 0.1, b = 0.01, h = 0.001, E = 1.4e9;
  const int nx = 20;
  const hex8::Material mat{E, 0.0, 1000};
  // Load for a small-strain midspan deflection of 5 thicknesses (far into membrane action),
  // scaled from a linear solve because one brick through the depth is much too stiff in bending.
  double q = 1.0;
  {
    FeMesh mesh(comm, box_mesh(nx, 1, 1, {0, 0, 0}, {L, b, h}));
    FeModel model(mesh, {mat}, hex8::Kinematics::small_strain);
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
    fix_box(model, NodeBox{{L, -1, -1}, {2, 1, 1}});
    model.add_body_force({0, 0, -q / (b * h * mat.density)});
    Vec u = model.create_global_vec();
    solve_static_direct(model, u);
    const std::vector<double> ud = gather_by_id(model, u);
    q *= 5 * h / -ud[3 * (nx / 2) + 2];  // node id nx/2: x = L/2, y = 0, z = 0
    VecDestroy(&u);
  }
  double mid[2], sxx_mid[2], membrane_estimate = 0;
  for (int k = 0; k < 2; ++k) {
    const hex8::Kinematics kin = k == 0 ? hex8::Kinematics::small_strain : hex8::Kinematics::total_lagrangian;
    FeMesh mesh(comm, box_mesh(nx, 1, 1, {0, 0, 0}, {L, b, h}));
    FeModel model(mesh, {mat}, kin);
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
    fix_box(model, NodeBox{{L, -1, -1}, {2, 1, 1}});
    model.add_body_force({0, 0, -q / (b * h * mat.density)});
    DrParams p;
    p.tolerance = 1e-7;
    p.max_steps = 300000;
    DynamicRelaxation dr(model, p);
    dr.setup();
    const DrResult r = dr.solve();
    EXPECT_TRUE(r.converged) << "kinematics " << k << " residual " << r.residual_ratio;
    // Midspan deflection (mean of the nodes at x = L/2) and mean Sxx of the two middle bricks.
    const std::vector<double> u = gather_by_id(model, model.displacement());
    double s = 0, n = 0;
    for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
      if (mesh.owned(v) && std::fabs(mesh.reference_position(v)[0] - L / 2) < 1e-9) {
        s += u[3 * mesh.node_id(v) + 2];
        n += 1;
      }
    mid[k] = -sum_over_ranks(comm, s) / sum_over_ranks(comm, n);
    const auto st = model.element_stress();
    double ss = 0, cnt = 0;
    for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
      double xc = 0;
      for (int a = 0; a < 8; ++a) xc += 0.125 * mesh.reference_position(mesh.cell_nodes(c)[a])[0];
      if (std::fabs(xc - L / 2) < L / nx) {
        ss += st[c].sxx;
        cnt += 1;
      }
    }
    sxx_mid[k] = sum_over_ranks(comm, ss) / sum_over_ranks(comm, cnt);
    if (k == 1) {
      // Membrane strain of the deflected shape, (1/2L) integral w'^2 dx, from the bottom-edge nodes
      // at y = 0 (ends clamped, so the axial displacements integrate to zero).
      std::vector<double> w(nx + 1, 0.0);
      const double dx = L / nx;
      for (std::size_t id = 0; id < u.size() / 3; ++id) {
        const int i = static_cast<int>(id % (nx + 1));
        if (id / (nx + 1) == 0) w[i] = u[3 * id + 2];  // first row: y = 0, z = 0
      }
      double integral = 0;
      for (int i = 0; i < nx; ++i) integral += std::pow((w[i + 1] - w[i]) / dx, 2) * dx;
      membrane_estimate = E * integral / (2 * L);
    }
    if (rank_of(comm) == 0)
      std::printf("[membrane] %s: %lld DR steps, midspan deflection %.4e m, midspan mean Sxx %.4e Pa\n",
                  k == 0 ? "small strain     " : "total-Lagrangian", (long long)r.steps, mid[k], sxx_mid[k]);
  }
  if (rank_of(comm) == 0) std::printf("[membrane] E/(2L) int w'^2 dx = %.4e Pa\n", membrane_estimate);
  EXPECT_LT(mid[1], 0.75 * mid[0]);  // membrane action carries a third of the load at this deflection
  EXPECT_GT(sxx_mid[1], 0.0);        // in tension
  EXPECT_NEAR(sxx_mid[1], membrane_estimate, 0.05 * membrane_estimate);
  EXPECT_LT(std::fabs(sxx_mid[0]), 1e-3 * sxx_mid[1]);  // small strain: no membrane force
}
