// The hex8 kernels on single elements: shape functions, geometry, constant-strain exactness,
// stiffness consistency and rigid-body modes, lumped mass, and total-Lagrangian objectivity.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "fem/hex8.hpp"

using namespace fedem;

namespace {

// A distorted brick (positive Jacobian everywhere) in VTK node order.
void distorted(double X[8][3]) {
  const double base[8][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {0, 1, 1}};
  const double shift[8][3] = {{0.1, 0.05, 0},     {0, 0.1, -0.05}, {0.2, -0.1, 0.1},  {-0.1, 0, 0.05},
                              {0.05, -0.05, 0.1}, {-0.1, 0.1, 0},  {0.1, 0.05, -0.1}, {0, -0.1, 0.2}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) X[a][i] = 1e-2 * (base[a][i] + shift[a][i]);
}

const hex8::Material kMat{1.4e9, 0.3, 910};

}  // namespace

TEST(Hex8, ShapeFunctionsPartitionUnity) {
  const double pts[3][3] = {{0.1, -0.7, 0.3}, {1, 1, 1}, {-0.5, 0.5, 0}};
  for (const auto &p : pts) {
    double N[8], dN[8][3], s = 0, ds[3] = {0, 0, 0};
    hex8::shape(p, N, dN);
    for (int a = 0; a < 8; ++a) {
      s += N[a];
      for (int i = 0; i < 3; ++i) ds[i] += dN[a][i];
    }
    EXPECT_NEAR(s, 1.0, 1e-15);
    for (double d : ds) EXPECT_NEAR(d, 0.0, 1e-15);
  }
}

TEST(Hex8, GeometryOfDistortedBrick) {
  double X[8][3];
  distorted(X);
  hex8::Geometry g;
  ASSERT_TRUE(hex8::compute_geometry(X, g));
  // Linear fields are differentiated exactly: grad of X_i is e_i.
  for (int gp = 0; gp < 8; ++gp)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double d = 0;
        for (int a = 0; a < 8; ++a) d += X[a][i] * g.dNdX[gp][a][j];
        EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-12);
      }
  // An inverted node order is refused.
  double Y[8][3];
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) Y[a][i] = X[(a + 4) % 8][i];
  hex8::Geometry bad;
  EXPECT_FALSE(hex8::compute_geometry(Y, bad));
}

TEST(Hex8, ConstantStrainIsExact) {
  double X[8][3], u[8][3], f[8][3];
  distorted(X);
  hex8::Geometry g;
  ASSERT_TRUE(hex8::compute_geometry(X, g));
  const double A[3][3] = {{1e-3, 2e-4, -3e-4}, {5e-4, -2e-3, 1e-4}, {-1e-4, 3e-4, 4e-4}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) u[a][i] = 1e-5 + A[i][0] * X[a][0] + A[i][1] * X[a][1] + A[i][2] * X[a][2];
  const hex8::Lame m = hex8::Lame::of(kMat);
  double eps[3][3], sig[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) eps[i][j] = 0.5 * (A[i][j] + A[j][i]);
  const double tr = eps[0][0] + eps[1][1] + eps[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) sig[i][j] = 2 * m.mu * eps[i][j] + (i == j ? m.lambda * tr : 0);
  for (int gp = 0; gp < 8; ++gp) {
    double s[3][3];
    hex8::gauss_stress(g, gp, m, hex8::Kinematics::small_strain, u, s);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(s[i][j], sig[i][j], 1e-9 * kMat.young * 1e-3);
  }
  // Internal forces of a constant stress balance: they sum to zero.
  hex8::internal_force(g, m, hex8::Kinematics::small_strain, u, f);
  for (int i = 0; i < 3; ++i) {
    double s = 0, scale = 0;
    for (int a = 0; a < 8; ++a) {
      s += f[a][i];
      scale += std::fabs(f[a][i]);
    }
    EXPECT_LT(std::fabs(s), 1e-12 * scale);
  }
}

TEST(Hex8, StiffnessMatchesInternalForceAndHasSixRigidModes) {
  double X[8][3], u[8][3], f[8][3], K[24][24];
  distorted(X);
  hex8::Geometry g;
  ASSERT_TRUE(hex8::compute_geometry(X, g));
  const hex8::Lame m = hex8::Lame::of(kMat);
  hex8::stiffness(g, m, K);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) u[a][i] = 1e-6 * std::sin(1.3 * a + 2.1 * i);
  hex8::internal_force(g, m, hex8::Kinematics::small_strain, u, f);
  Eigen::Matrix<double, 24, 24> Km;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) Km(r, c) = K[r][c];
  EXPECT_LT((Km - Km.transpose()).norm(), 1e-12 * Km.norm());
  for (int r = 0; r < 24; ++r) {
    double ku = 0;
    for (int c = 0; c < 24; ++c) ku += K[r][c] * u[c / 3][c % 3];
    EXPECT_NEAR(ku, f[r / 3][r % 3], 1e-10 * Km.norm() * 1e-6);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> es(Km);
  const auto ev = es.eigenvalues();
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::fabs(ev(k)), 1e-10 * ev(23));
  EXPECT_GT(ev(6), 1e-6 * ev(23));  // full integration: no spurious zero-energy mode
  // The largest entry, as the exact assembly's grid takes it, is the largest |K_rc|.
  double top = 0;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) top = std::fmax(top, std::fabs(K[r][c]));
  EXPECT_NEAR(hex8::stiffness_max_entry(g, m), top, 1e-14 * top);
}

TEST(Hex8, LumpedMassSumsToElementMass) {
  double X[8][3], mass[8];
  distorted(X);
  hex8::Geometry g;
  ASSERT_TRUE(hex8::compute_geometry(X, g));
  hex8::lumped_mass(g, kMat.density, mass);
  double s = 0;
  for (double x : mass) {
    EXPECT_GT(x, 0);
    s += x;
  }
  EXPECT_NEAR(s, kMat.density * g.volume, 1e-13 * s);
}

TEST(Hex8, TotalLagrangianRigidRotationIsStressFree) {
  double X[8][3], u[8][3], f[8][3];
  distorted(X);
  hex8::Geometry g;
  ASSERT_TRUE(hex8::compute_geometry(X, g));
  const hex8::Lame m = hex8::Lame::of(kMat);
  // 90 degrees about the axis (1, 1, 1)/sqrt(3), plus a translation.
  const double c = 0, s = 1, k = 1 / std::sqrt(3.0);
  const double R[3][3] = {{c + k * k * (1 - c), k * k * (1 - c) - k * s, k * k * (1 - c) + k * s},
                          {k * k * (1 - c) + k * s, c + k * k * (1 - c), k * k * (1 - c) - k * s},
                          {k * k * (1 - c) - k * s, k * k * (1 - c) + k * s, c + k * k * (1 - c)}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      u[a][i] = 0.3 + R[i][0] * X[a][0] + R[i][1] * X[a][1] + R[i][2] * X[a][2] - X[a][i];
  double max_tl = 0, max_ss = 0;
  for (int gp = 0; gp < 8; ++gp) {
    double st[3][3], ss[3][3];
    hex8::gauss_stress(g, gp, m, hex8::Kinematics::total_lagrangian, u, st);
    hex8::gauss_stress(g, gp, m, hex8::Kinematics::small_strain, u, ss);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        max_tl = std::fmax(max_tl, std::fabs(st[i][j]));
        max_ss = std::fmax(max_ss, std::fabs(ss[i][j]));
      }
  }
  std::printf(
      "[hex8] 90 deg rotation: max |stress| total-Lagrangian %.3e Pa, small-strain %.3e Pa (E = %.2e Pa)\n",
      max_tl, max_ss, kMat.young);
  EXPECT_LT(max_tl, 1e-12 * kMat.young);
  EXPECT_GT(max_ss, 0.1 * kMat.young);  // small strain mistakes the rotation for a huge strain
  hex8::internal_force(g, m, hex8::Kinematics::total_lagrangian, u, f);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(f[a][i]), 1e-12 * kMat.young * 1e-4);
}
