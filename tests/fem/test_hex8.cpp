// The hex8 kernels on single elements: shape functions, geometry, constant-strain exactness,
// stiffness consistency and rigid-body modes, lumped mass, and total-Lagrangian objectivity; the
// incompatible-modes brick's condensed stiffness, constant strain on a distorted brick and pure
// bending.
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

// --- hex8_im: Wilson-Taylor incompatible modes ---

namespace {

struct ImElement {
  hex8::Geometry g;
  hex8::IncompatibleModes im;
};

ImElement im_element(const double X[8][3], const hex8::Lame &m) {
  ImElement e;
  EXPECT_TRUE(hex8::compute_geometry(X, e.g));
  EXPECT_TRUE(hex8::compute_incompatible_modes(X, e.g, m, e.im));
  return e;
}

// A rectangular brick a x b x c centred at the origin.
void rectangular(double a, double b, double c, double X[8][3]) {
  const double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int n = 0; n < 8; ++n) {
    X[n][0] = 0.5 * a * s[n][0];
    X[n][1] = 0.5 * b * s[n][1];
    X[n][2] = 0.5 * c * s[n][2];
  }
}

}  // namespace

TEST(Hex8Im, CondensedStiffnessMatchesInternalForceAndHasSixRigidModes) {
  double X[8][3], u[8][3], f[8][3], K[24][24], K8[24][24];
  distorted(X);
  const hex8::Lame m = hex8::Lame::of(kMat);
  const ImElement e = im_element(X, m);
  hex8::stiffness_im(e.g, e.im, m, K);
  hex8::stiffness(e.g, m, K8);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) u[a][i] = 1e-6 * std::sin(1.3 * a + 2.1 * i);
  hex8::internal_force_im(e.g, e.im, m, u, f);
  Eigen::Matrix<double, 24, 24> Km, K8m;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) Km(r, c) = K[r][c], K8m(r, c) = K8[r][c];
  EXPECT_EQ((Km - Km.transpose()).norm(), 0.0);  // mirrored: exactly symmetric
  // The force kernel applies K_c (round-off of the condensation: 1e-10 of the largest term).
  for (int r = 0; r < 24; ++r) {
    double ku = 0;
    for (int c = 0; c < 24; ++c) ku += K[r][c] * u[c / 3][c % 3];
    EXPECT_NEAR(ku, f[r / 3][r % 3], 1e-10 * Km.norm() * 1e-6);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> es(Km), es8(K8m);
  const auto ev = es.eigenvalues(), ev8 = es8.eigenvalues();
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::fabs(ev(k)), 1e-10 * ev(23));
  EXPECT_GT(ev(6), 1e-6 * ev(23));  // condensation adds no zero-energy mode
  // Condensation only softens: K8 - K_c = Kua Kaa^-1 Kau is positive semi-definite, so every
  // eigenvalue is at most the full brick's (Courant-Fischer), the largest included.
  for (int k = 0; k < 24; ++k) EXPECT_LE(ev(k), ev8(k) * (1 + 1e-12));
  // The exact assembly's grid takes the largest diagonal entry: it is the largest |K_rc|.
  double top = 0;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) top = std::fmax(top, std::fabs(K[r][c]));
  EXPECT_EQ(hex8::stiffness_max_entry_im(e.g, e.im, m), top);
}

TEST(Hex8Im, ConstantStrainIsExactOnADistortedBrick) {
  // The patch-test condition at element level: with the centre-Jacobian derivatives scaled by
  // det J0 / det J, the modes' strains integrate to zero, a constant strain excites no mode
  // (alpha = 0 to round-off) and the stress is the exact constant one.
  double X[8][3], u[8][3];
  distorted(X);
  const hex8::Lame m = hex8::Lame::of(kMat);
  const ImElement e = im_element(X, m);
  const double A[3][3] = {{1e-3, 2e-4, -3e-4}, {5e-4, -2e-3, 1e-4}, {-1e-4, 3e-4, 4e-4}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) u[a][i] = 1e-5 + A[i][0] * X[a][0] + A[i][1] * X[a][1] + A[i][2] * X[a][2];
  double alpha[9];
  hex8::mode_amplitudes(e.g, e.im, m, u, alpha);
  // A mode driven by a strain of 1e-3 over the 2 cm brick would have an amplitude of about 1e-5 m;
  // here the modes stay at round-off, below 1e-12 of that.
  double worst_alpha = 0;
  for (double x : alpha) worst_alpha = std::fmax(worst_alpha, std::fabs(x));
  std::printf("[hex8_im] constant strain on a distorted brick: max |alpha| = %.2e m\n", worst_alpha);
  EXPECT_LT(worst_alpha, 1e-17);
  double eps[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) eps[i][j] = 0.5 * (A[i][j] + A[j][i]);
  const double tr = eps[0][0] + eps[1][1] + eps[2][2];
  for (int gp = 0; gp < 8; ++gp) {
    double s[3][3];
    hex8::gauss_stress_im(e.g, e.im, gp, m, u, s);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(s[i][j], 2 * m.mu * eps[i][j] + (i == j ? m.lambda * tr : 0), 1e-9 * kMat.young * 1e-3);
  }
  // Without the det J0 / det J scaling the modes' strains do not integrate to zero on this brick:
  // the check above is not trivially true. (Sum over the Gauss points of det J x gradient is
  // sign_k c_k summed: zero by construction; the unscaled gradient would be c_k / det J0.)
  const double sign_xi[8] = {-1, 1, 1, -1, -1, 1, 1, -1};  // xi of the Gauss points, in node order
  double unscaled = 0;
  for (int gp = 0; gp < 8; ++gp) unscaled += sign_xi[gp] * e.g.wdetJ[gp];
  EXPECT_GT(std::fabs(unscaled), 1e-3 * e.g.volume);
}

TEST(Hex8Im, PureBendingIsExactOnARectangularBrick) {
  // The exact 3D field of pure bending about y with curvature kappa (sigma_xx = -E kappa z, all
  // other stresses zero): u = (-kappa x z, nu kappa y z, kappa/2 (x^2 + nu (z^2 - y^2))). Its
  // quadratic terms are the modes': the condensed brick reproduces the stress exactly; the full
  // brick adds a parasitic shear (locking).
  double X[8][3], u[8][3];
  const double a = 10e-3, b = 3e-3, c = 1.3e-3, kappa = 0.5, nu = kMat.poisson;  // rib-like, aspect 7.7
  rectangular(a, b, c, X);
  const hex8::Lame m = hex8::Lame::of(kMat);
  const ImElement e = im_element(X, m);
  for (int n = 0; n < 8; ++n) {
    const double x = X[n][0], y = X[n][1], z = X[n][2];
    u[n][0] = -kappa * x * z;
    u[n][1] = nu * kappa * y * z;
    u[n][2] = 0.5 * kappa * (x * x + nu * (z * z - y * y));
  }
  const double q = 1 / std::sqrt(3.0);
  double worst_im = 0, shear_full = 0;
  for (int gp = 0; gp < 8; ++gp) {
    const double z = 0.5 * c * q * ((gp == 0 || gp == 1 || gp == 2 || gp == 3) ? -1 : 1);
    double s[3][3], s8[3][3];
    hex8::gauss_stress_im(e.g, e.im, gp, m, u, s);
    hex8::gauss_stress(e.g, gp, m, hex8::Kinematics::small_strain, u, s8);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        worst_im =
            std::fmax(worst_im, std::fabs(s[i][j] - (i == 0 && j == 0 ? -kMat.young * kappa * z : 0.0)));
    shear_full = std::fmax(shear_full, std::fabs(s8[0][2]));
  }
  const double peak = kMat.young * kappa * 0.5 * c;
  std::printf(
      "[hex8_im] pure bending: worst stress error %.2e of the peak %.3e Pa; full brick's shear %.2e\n",
      worst_im / peak, peak, shear_full / peak);
  EXPECT_LT(worst_im, 1e-10 * peak);  // round-off of the condensation
  EXPECT_GT(shear_full, 0.5 * peak);  // the full brick's parasitic shear: a / c times the bending stress
  // The condensed element's strain energy is that of the exact field, 1/2 E I kappa^2 a; the full
  // brick stores more (it is stiffer). f = K_c u, energy = u.f / 2.
  double f[8][3], f8[8][3], w_im = 0, w_full = 0;
  hex8::internal_force_im(e.g, e.im, m, u, f);
  hex8::internal_force(e.g, m, hex8::Kinematics::small_strain, u, f8);
  for (int n = 0; n < 8; ++n)
    for (int i = 0; i < 3; ++i) w_im += 0.5 * u[n][i] * f[n][i], w_full += 0.5 * u[n][i] * f8[n][i];
  const double w_exact = 0.5 * kMat.young * (b * c * c * c / 12) * kappa * kappa * a;
  EXPECT_NEAR(w_im, w_exact, 1e-10 * w_exact);
  EXPECT_GT(w_full, 10 * w_exact);
}
