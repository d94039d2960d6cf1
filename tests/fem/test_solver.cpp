// The explicit solver: lambda_max estimates against a dense eigen-solve (both elements; the
// Gershgorin fallback of an unconverged Lanczos estimate), dynamic relaxation
// against the direct static solve, mass scaling, and total-Lagrangian membrane action.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <utility>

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

namespace {

// The largest eigenvalue of M^-1 K on the free dofs (x > 0) and the Gershgorin bound, from the
// serial mesh assembled densely with the element's stiffness (the condensed one for hex8_im).
std::pair<double, double> dense_lambda_max(const HexMesh &serial, hex8::ElementType element) {
  const int nn = static_cast<int>(serial.num_nodes()), nd = 3 * nn;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nd, nd);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(nd);
  const hex8::Lame lame = hex8::Lame::of(kGrid);
  for (std::int64_t c = 0; c < serial.num_cells(); ++c) {
    double X[8][3], Ke[24][24], me[8];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) X[a][i] = serial.coords[3 * serial.cells[8 * c + a] + i];
    hex8::Geometry g;
    EXPECT_TRUE(hex8::compute_geometry(X, g));
    if (element == hex8::ElementType::hex8_im) {
      hex8::IncompatibleModes im;
      EXPECT_TRUE(hex8::compute_incompatible_modes(X, g, lame, im));
      hex8::stiffness_im(g, im, lame, Ke);
    } else {
      hex8::stiffness(g, lame, Ke);
    }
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
  return {es.eigenvalues()(nf - 1), gersh};
}

class StableStep : public ::testing::TestWithParam<hex8::ElementType> {};

}  // namespace

// Both estimates on the operator the model applies (the condensed stiffness for hex8_im), against
// a dense eigen-solve: Gershgorin is Eq. 3 to round-off and above lambda_max; the Lanczos estimate
// converges (to its residual tolerance 1e-3) from below.
TEST_P(StableStep, EstimatesBracketTheDenseEigenvalue) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh serial = box_mesh(4, 2, 2, {0, 0, 0}, {0.04, 0.01, 0.005}, 0.25);
  FeMesh mesh(comm, serial);
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain, GetParam());
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  const EigenEstimate e = estimate_lambda_max(model, 200, 1e-3);
  const auto [lmax, gersh] = dense_lambda_max(serial, GetParam());
  if (rank_of(comm) == 0)
    std::printf(
        "[eig] %s: dense lambda_max %.6e, Lanczos %.6e (%d its, residual bound %.1e of it, %s, %.4f %% low), "
        "Gershgorin %.6e (dense %.6e), 1/s^2\n",
        hex8::element_name(GetParam()), lmax, e.lanczos, e.iterations, e.residual / e.lanczos,
        e.converged ? "converged" : "NOT converged", 100 * (1 - e.lanczos / lmax), e.gershgorin, gersh);
  EXPECT_GE(e.gershgorin, lmax);
  EXPECT_NEAR(e.gershgorin, gersh, 1e-10 * gersh);  // Eq. 3 exactly, not a looser element-wise bound
  EXPECT_GE(e.gershgorin, e.lanczos);
  EXPECT_TRUE(e.converged);
  EXPECT_EQ(e.lambda_max(), e.lanczos);
  EXPECT_LE(e.lanczos, lmax * (1 + 1e-8));
  // Converged: an eigenvalue lies within the residual bound, and here it is lambda_max.
  EXPECT_GE(e.lanczos, lmax - e.residual * (1 + 1e-6));
  EXPECT_GT(e.lanczos, (1 - 1e-3) * lmax);
}

INSTANTIATE_TEST_SUITE_P(Elements, StableStep,
                         ::testing::Values(hex8::ElementType::hex8, hex8::ElementType::hex8_im),
                         [](const auto &info) { return std::string(hex8::element_name(info.param)); });

// Too few Lanczos iterations: the estimate (below lambda_max) is not converged, so the step comes
// from the Gershgorin bound, said on stdout on rank 0, and is stable; the estimate itself is never
// used.
TEST(StableStep, UnconvergedLanczosFallsBackToGershgorin) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh serial = box_mesh(4, 2, 2, {0, 0, 0}, {0.04, 0.01, 0.005}, 0.25);
  FeMesh mesh(comm, serial);
  FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain, hex8::ElementType::hex8_im);
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  const double lmax = dense_lambda_max(serial, hex8::ElementType::hex8_im).first;
  const EigenEstimate few = estimate_lambda_max(model, 3, 1e-3);
  if (rank_of(comm) == 0)
    std::printf("[eig] 3 Lanczos iterations: %.6e (%.3f %% below lambda_max), residual bound %.1e of it\n",
                few.lanczos, 100 * (1 - few.lanczos / lmax), few.residual / few.lanczos);
  EXPECT_FALSE(few.converged);
  EXPECT_EQ(few.iterations, 3);
  EXPECT_GT(few.residual, 1e-3 * few.lanczos);
  EXPECT_LT(few.lanczos, lmax);  // from below: a step from it would be too large
  EXPECT_EQ(few.lambda_max(), few.gershgorin);
  DrParams p;
  p.lanczos_iterations = 3;
  DynamicRelaxation dr(model, p);
  ::testing::internal::CaptureStdout();
  dr.setup();
  std::fflush(stdout);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const double dt_gershgorin = p.dt_safety * 2 / std::sqrt(few.gershgorin);
  if (rank_of(comm) == 0) std::printf("%s", out.c_str());
  EXPECT_EQ(dr.dt(), dt_gershgorin);
  EXPECT_LT(dr.dt(), p.dt_safety * 2 / std::sqrt(lmax));  // below the true stable step
  if (rank_of(comm) == 0)
    EXPECT_NE(out.find("not converged after 3 iterations"), std::string::npos) << out;
  else
    EXPECT_EQ(out, "");
  // With enough iterations the same setup takes the (larger, converged) Lanczos step and says nothing.
  p.lanczos_iterations = 200;
  DynamicRelaxation dr2(model, p);
  ::testing::internal::CaptureStdout();
  dr2.setup();
  std::fflush(stdout);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_TRUE(dr2.eigen_unscaled().converged);
  EXPECT_GT(dr2.dt(), dr.dt());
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

// A load that fluctuates by +20 / -10 / -10 % from step to step about its mean (as grains
// rattling on a sheet make it), on a cantilever relaxed under the mean load: the residual of each
// step keeps a floor of about the fluctuation, the residual of forces averaged over
// -fe_residual_window steps falls far below it, and the structure stays at the static solution of
// the mean load either way.
TEST(DynamicRelaxation, AveragedResidualSeesThroughAFluctuatingLoad) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  auto run = [&](int window, double &floor, double &err) {
    FeMesh mesh(comm, box_mesh(12, 2, 2, {0, 0, 0}, {0.06, 0.01, 0.005}, 0.2));
    FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
    const NodeBox tip{{0.06, -1, -1}, {0.06, 1, 1}};
    const std::array<double, 3> mean{1.0, 0.5, -2.0};
    add_load_box(model, tip, mean);
    Vec ref = model.create_global_vec();
    solve_static_direct(model, ref);
    DrParams p;
    p.tolerance = 1e-8;
    p.max_steps = 400000;
    p.residual_window = window;
    DynamicRelaxation dr(model, p);
    dr.setup();
    EXPECT_TRUE(dr.solve().converged);  // under the mean load
    floor = HUGE_VAL;
    const double factor[3] = {1.2, 0.9, 0.9};
    for (int n = 0; n < 20000; ++n) {
      const double f = factor[n % 3];
      FEDEM_PETSC(VecZeroEntries(model.external_force()));
      add_load_box(model, tip, {f * mean[0], f * mean[1], f * mean[2]});
      dr.step();
      if (n >= 10000 && (dr.steps() - 1) % p.check_every == 0)
        floor = std::min(floor, dr.last_residual_ratio());
    }
    err = rel_diff(gather_by_id(model, model.displacement()), gather_by_id(model, ref));
    VecDestroy(&ref);
  };
  double floor0 = 0, err0 = 0, floor1 = 0, err1 = 0;
  run(0, floor0, err0);
  run(1000, floor1, err1);
  if (rank_of(comm) == 0)
    std::printf(
        "[dr, fluctuating load] lowest residual ratio of the last 10,000 steps: %.2e per step, %.2e "
        "averaged over 1,000 steps; |u - u_static| / |u_static|: %.2e, %.2e\n",
        floor0, floor1, err0, err1);
  EXPECT_GT(floor0, 1e-3);
  EXPECT_LT(floor1, 1e-2 * floor0);
  EXPECT_LT(err0, 1e-3);
  EXPECT_LT(err1, 1e-3);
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
  std::string what;
  try {
    dr.solve();
  } catch (const Error &e) {
    collective = e.collective();
    what = e.what();
    if (rank_of(comm) == 0) std::printf("[diverged] %s\n", e.what());
  }
  EXPECT_TRUE(collective);
  EXPECT_LT(dr.steps(), p.max_steps);
  // It names the element that diverged first (lowest id) and says what to change.
  EXPECT_NE(what.find("FE element "), std::string::npos) << what;
  EXPECT_NE(what.find("lower -fe_dt_safety"), std::string::npos) << what;
}

namespace {

// The same text on every rank (compared with rank 0's).
bool same_on_every_rank(MPI_Comm comm, const std::string &s) {
  int n = static_cast<int>(s.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  std::string root = s;
  root.resize(static_cast<std::size_t>(n));
  MPI_Bcast(root.data(), n, MPI_CHAR, 0, comm);
  int same = root == s, all = 0;
  MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, comm);
  return all == 1;
}

}  // namespace

TEST(DynamicRelaxation, InfiniteLoadStopsTheRunNamingTheNode) {
  // An infinite point load on the node at the free corner (6, 2, 2) of a 6 x 2 x 2 cantilever (node
  // id (2 x 3 + 2) x 7 + 6 = 62): the first residual check stops the run on every rank with one
  // line naming node 62 and what to check, whichever rank owns it.
  MPI_Comm comm = PETSC_COMM_WORLD;
  for (int route = 0; route < 2; ++route) {
    FeMesh mesh(comm, box_mesh(6, 2, 2, {0, 0, 0}, {0.03, 0.01, 0.01}));
    FeModel model(mesh, {kGrid}, hex8::Kinematics::small_strain);
    fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
    const NodeBox corner{{0.03, 0.01, 0.01}, {0.03, 0.01, 0.01}};
    if (route == 0) {
      EXPECT_EQ(add_load_box(model, corner, {HUGE_VAL, 0, 0}), 1);  // straight into P
    } else {
      // Through the exact assembly of forces given at local nodes (every rank that has the node).
      Vec f = model.create_local_vec();
      PetscScalar *a;
      VecGetArray(f, &a);
      for (PetscInt v : nodes_in_box(mesh, corner)) a[3 * v + 2] = -HUGE_VAL;
      VecRestoreArray(f, &a);
      model.add_external_force_local(f);
      VecDestroy(&f);
    }
    DrParams p;
    p.tolerance = 1e-300;
    p.max_steps = 1000;
    DynamicRelaxation dr(model, p);
    dr.setup();
    std::string what;
    bool collective = false;
    try {
      dr.solve();
    } catch (const Error &e) {
      what = e.what();
      collective = e.collective();
    }
    if (rank_of(comm) == 0) std::printf("[infinite load, route %d] %s\n", route, what.c_str());
    EXPECT_TRUE(collective);
    EXPECT_EQ(what.find("FE node 62 has a load that is not finite or beyond 4e12 N (FE step 0)"), 0u) << what;
    EXPECT_NE(what.find("check the loads applied to it"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);  // one line
    EXPECT_TRUE(same_on_every_rank(comm, what));
    EXPECT_LE(dr.steps(), p.check_every);
  }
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
