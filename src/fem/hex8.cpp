#include "fem/hex8.hpp"

#include <cmath>

namespace fedem::hex8 {

namespace {

constexpr double kNodeSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                    {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

// The 2x2x2 Gauss points (weights are all 1), in the same sign pattern as the nodes.
struct GaussTable {
  double N[8][8];      // [gp][node]
  double dN[8][8][3];  // [gp][node][d/dxi]
  GaussTable() {
    const double q = 1.0 / std::sqrt(3.0);
    for (int g = 0; g < 8; ++g) {
      const double xi[3] = {q * kNodeSign[g][0], q * kNodeSign[g][1], q * kNodeSign[g][2]};
      shape(xi, N[g], dN[g]);
    }
  }
};
const GaussTable &gauss() {
  static const GaussTable t;
  return t;
}

// Displacement gradient H_ij = du_i/dX_j at a Gauss point.
inline void gradient(const Geometry &g, int gp, const double u[8][3], double H[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) H[i][j] = 0;
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H[i][j] += u[a][i] * g.dNdX[gp][a][j];
}

// Stress from a symmetric strain E by Hooke's law: lambda tr(E) I + 2 mu E.
inline void hooke(const Lame &m, const double E[3][3], double S[3][3]) {
  const double tr = E[0][0] + E[1][1] + E[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S[i][j] = 2 * m.mu * E[i][j] + (i == j ? m.lambda * tr : 0.0);
}

// Strain measure and the stress that works on dN/dX: small strain gives (eps, sigma, P = sigma);
// total-Lagrangian gives Green-Lagrange E, second Piola-Kirchhoff S and P = F S (first PK).
inline void first_piola(const Lame &m, Kinematics k, const double H[3][3], double P[3][3], double S[3][3]) {
  double E[3][3];
  if (k == Kinematics::small_strain) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) E[i][j] = 0.5 * (H[i][j] + H[j][i]);
    hooke(m, E, S);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P[i][j] = S[i][j];
    return;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double hh = 0;
      for (int l = 0; l < 3; ++l) hh += H[l][i] * H[l][j];
      E[i][j] = 0.5 * (H[i][j] + H[j][i] + hh);
    }
  hooke(m, E, S);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double p = S[i][j];  // (I + H) S
      for (int l = 0; l < 3; ++l) p += H[i][l] * S[l][j];
      P[i][j] = p;
    }
}

}  // namespace

void shape(const double xi[3], double N[8], double dN[8][3]) {
  for (int a = 0; a < 8; ++a) {
    const double s0 = 1 + kNodeSign[a][0] * xi[0], s1 = 1 + kNodeSign[a][1] * xi[1],
                 s2 = 1 + kNodeSign[a][2] * xi[2];
    N[a] = 0.125 * s0 * s1 * s2;
    dN[a][0] = 0.125 * kNodeSign[a][0] * s1 * s2;
    dN[a][1] = 0.125 * kNodeSign[a][1] * s0 * s2;
    dN[a][2] = 0.125 * kNodeSign[a][2] * s0 * s1;
  }
}

bool compute_geometry(const double X[8][3], Geometry &g) {
  const GaussTable &t = gauss();
  bool ok = true;
  g.volume = 0;
  g.min_detJ = HUGE_VAL;
  for (int gp = 0; gp < 8; ++gp) {
    double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // J_ij = dX_i/dxi_j
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J[i][j] += X[a][i] * t.dN[gp][a][j];
    const double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1], c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2],
                 c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
    const double det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
    g.min_detJ = std::fmin(g.min_detJ, det);
    if (!(det > 0)) ok = false;
    const double inv = 1.0 / det;
    // Ji = J^-1 = adj(J)/det, so Ji[j][i] = dxi_j/dX_i = cofactor_ij / det.
    double Ji[3][3];
    Ji[0][0] = c00 * inv;
    Ji[1][0] = c01 * inv;
    Ji[2][0] = c02 * inv;
    Ji[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) * inv;
    Ji[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) * inv;
    Ji[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) * inv;
    Ji[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) * inv;
    Ji[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) * inv;
    Ji[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) * inv;
    // dN/dX_i = sum_j dN/dxi_j * dxi_j/dX_i.
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        g.dNdX[gp][a][i] = t.dN[gp][a][0] * Ji[0][i] + t.dN[gp][a][1] * Ji[1][i] + t.dN[gp][a][2] * Ji[2][i];
    g.wdetJ[gp] = det;
    g.volume += det;
  }
  return ok;
}

void internal_force(const Geometry &g, const Lame &m, Kinematics k, const double u[8][3], double f[8][3]) {
  for (int a = 0; a < 8; ++a) f[a][0] = f[a][1] = f[a][2] = 0;
  for (int gp = 0; gp < 8; ++gp) {
    double H[3][3], P[3][3], S[3][3];
    gradient(g, gp, u, H);
    first_piola(m, k, H, P, S);
    const double w = g.wdetJ[gp];
    for (int a = 0; a < 8; ++a) {
      const double *d = g.dNdX[gp][a];
      for (int i = 0; i < 3; ++i) f[a][i] += w * (P[i][0] * d[0] + P[i][1] * d[1] + P[i][2] * d[2]);
    }
  }
}

void stiffness(const Geometry &g, const Lame &m, double K[24][24]) {
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) K[r][c] = 0;
  for (int gp = 0; gp < 8; ++gp) {
    const double w = g.wdetJ[gp];
    for (int a = 0; a < 8; ++a) {
      const double *da = g.dNdX[gp][a];
      for (int b = 0; b < 8; ++b) {
        const double *db = g.dNdX[gp][b];
        const double dot = da[0] * db[0] + da[1] * db[1] + da[2] * db[2];
        // K_(ai)(bj) = lambda da_i db_j + mu (da_k db_k delta_ij + da_j db_i)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            K[3 * a + i][3 * b + j] +=
                w * (m.lambda * da[i] * db[j] + m.mu * (da[j] * db[i] + (i == j ? dot : 0.0)));
      }
    }
  }
}

double stiffness_max_entry(const Geometry &g, const Lame &m) {
  // K_(ai)(ai) = sum over Gauss points of w ((lambda + mu) da_i^2 + mu |da|^2).
  double top = 0;
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) {
      double k = 0;
      for (int gp = 0; gp < 8; ++gp) {
        const double *d = g.dNdX[gp][a];
        k += g.wdetJ[gp] *
             ((m.lambda + m.mu) * d[i] * d[i] + m.mu * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      }
      top = std::fmax(top, k);
    }
  return top;
}

void lumped_mass(const Geometry &g, double density, double mass[8]) {
  const GaussTable &t = gauss();
  for (int a = 0; a < 8; ++a) {
    double s = 0;
    for (int gp = 0; gp < 8; ++gp) s += t.N[gp][a] * g.wdetJ[gp];
    mass[a] = density * s;
  }
}

void gauss_stress(const Geometry &g, int gp, const Lame &m, Kinematics k, const double u[8][3],
                  double sigma[3][3]) {
  double H[3][3], P[3][3], S[3][3];
  gradient(g, gp, u, H);
  first_piola(m, k, H, P, S);
  if (k == Kinematics::small_strain) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) sigma[i][j] = S[i][j];
    return;
  }
  // Cauchy stress sigma = F S F^T / det F = P F^T / det F.
  double F[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F[i][j] = H[i][j] + (i == j ? 1.0 : 0.0);
  const double J = F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
                   F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
                   F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int l = 0; l < 3; ++l) s += P[i][l] * F[j][l];
      sigma[i][j] = s / J;
    }
}

namespace {

// Adds the weighted Sxx and von Mises stress of one Gauss point's Cauchy stress s.
inline void accumulate(Stress &out, const double s[3][3], double w) {
  const double d01 = s[0][0] - s[1][1], d12 = s[1][1] - s[2][2], d20 = s[2][2] - s[0][0];
  const double vm = std::sqrt(0.5 * (d01 * d01 + d12 * d12 + d20 * d20) +
                              3 * (s[0][1] * s[0][1] + s[1][2] * s[1][2] + s[2][0] * s[2][0]));
  out.sxx += w * s[0][0];
  out.von_mises += w * vm;
}

}  // namespace

Stress stress(const Geometry &g, const Lame &m, Kinematics k, const double u[8][3]) {
  Stress out;
  for (int gp = 0; gp < 8; ++gp) {
    double s[3][3];
    gauss_stress(g, gp, m, k, u, s);
    accumulate(out, s, g.wdetJ[gp] / g.volume);
  }
  return out;
}

// --- hex8_im ---

const char *element_name(ElementType t) {
  return t == ElementType::hex8_im ? "hex8_im" : "hex8";
}

namespace {

// The (i, j) entry of the isotropic stiffness block between a test gradient a (component i) and a
// trial gradient b (component j): lambda a_i b_j + mu (a_j b_i + delta_ij a.b).
inline double block(const Lame &m, const double a[3], const double b[3], int i, int j) {
  return m.lambda * a[i] * b[j] +
         m.mu * (a[j] * b[i] + (i == j ? a[0] * b[0] + a[1] * b[1] + a[2] * b[2] : 0.0));
}

// Compatible (trilinear) stress at each Gauss point, and the modes' load r = Kau u:
// r_(k,i) = sum_gp sum_j sigma_ij(gp) sign_k(gp) c_kj.
inline void compatible_stress(const Geometry &g, const IncompatibleModes &im, const Lame &m,
                              const double u[8][3], double sc[8][3][3], double r[9]) {
  double S[3][3][3] = {};  // S_k = sum_gp sign_k(gp) sigma(gp)
  for (int gp = 0; gp < 8; ++gp) {
    double H[3][3], E[3][3];
    gradient(g, gp, u, H);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) E[i][j] = 0.5 * (H[i][j] + H[j][i]);
    hooke(m, E, sc[gp]);
    for (int k = 0; k < 3; ++k) {
      const double sg = kNodeSign[gp][k];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) S[k][i][j] += sg * sc[gp][i][j];
    }
  }
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i)
      r[3 * k + i] = S[k][i][0] * im.c[k][0] + S[k][i][1] * im.c[k][1] + S[k][i][2] * im.c[k][2];
}

// alpha = -Kaa^-1 r.
inline void solve_modes(const IncompatibleModes &im, const double r[9], double alpha[9]) {
  for (int p = 0; p < 9; ++p) {
    double a = 0;
    for (int q = 0; q < 9; ++q) a += im.kaa_inv[p][q] * r[q];
    alpha[p] = -a;
  }
}

// det J(gp) times the modes' stress at gp: Hooke's law of the symmetric part of
// sum_k sign_k(gp) alpha_(k,.) (x) c_k (the modes' displacement gradient times det J(gp)).
inline void mode_stress(const Lame &m, const double A[3][3][3], int gp, double st[3][3]) {
  double H[3][3], E[3][3];
  const double s0 = kNodeSign[gp][0], s1 = kNodeSign[gp][1], s2 = kNodeSign[gp][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) H[i][j] = s0 * A[0][i][j] + s1 * A[1][i][j] + s2 * A[2][i][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) E[i][j] = 0.5 * (H[i][j] + H[j][i]);
  hooke(m, E, st);
}

// The inverse of a symmetric positive definite 9 x 9 matrix by Cholesky (a = L L^T, then the
// columns of L^-T L^-1); false if a is not positive definite.
bool invert_spd9(const double a[9][9], double inv[9][9]) {
  double L[9][9] = {};
  for (int j = 0; j < 9; ++j) {
    double d = a[j][j];
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0)) return false;
    L[j][j] = std::sqrt(d);
    for (int i = j + 1; i < 9; ++i) {
      double s = a[i][j];
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      L[i][j] = s / L[j][j];
    }
  }
  for (int c = 0; c < 9; ++c) {
    double y[9];
    for (int i = 0; i < 9; ++i) {  // L y = e_c
      double s = i == c ? 1.0 : 0.0;
      for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
      y[i] = s / L[i][i];
    }
    for (int i = 8; i >= 0; --i) {  // L^T x = y
      double s = y[i];
      for (int k = i + 1; k < 9; ++k) s -= L[k][i] * inv[k][c];
      inv[i][c] = s / L[i][i];
    }
  }
  return true;
}

// A_k,ij = alpha_(k,i) c_kj.
inline void mode_gradients(const IncompatibleModes &im, const double alpha[9], double A[3][3][3]) {
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A[k][i][j] = alpha[3 * k + i] * im.c[k][j];
}

}  // namespace

bool compute_incompatible_modes(const double X[8][3], const Geometry &g, const Lame &m,
                                IncompatibleModes &im) {
  // Centre Jacobian J0_ij = dX_i/dxi_j (dN_a/dxi_j = sign_aj / 8 at the centre) and its inverse.
  double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[i][j] += 0.125 * X[a][i] * kNodeSign[a][j];
  const double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1], c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2],
               c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  const double det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
  if (!(det > 0)) return false;
  double Ji[3][3];  // Ji[k][j] = dxi_k/dX_j
  Ji[0][0] = c00 / det;
  Ji[1][0] = c01 / det;
  Ji[2][0] = c02 / det;
  Ji[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) / det;
  Ji[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) / det;
  Ji[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) / det;
  Ji[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) / det;
  Ji[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) / det;
  Ji[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) / det;
  // d(1 - xi_k^2)/dxi_k = -2 xi_k = -+2/sqrt(3) at the Gauss points.
  const double two_q = 2.0 / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) im.c[k][j] = -two_q * det * Ji[k][j];
  // Kaa_(k,i)(l,j) = sum_gp det J(gp) G_k.D.G_l = sum_gp sign_k sign_l / det J(gp) block(c_k, c_l).
  double kaa[9][9] = {}, inv[9][9];
  for (int gp = 0; gp < 8; ++gp) {
    const double inv = 1.0 / g.wdetJ[gp];
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        const double w = kNodeSign[gp][k] * kNodeSign[gp][l] * inv;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) kaa[3 * k + i][3 * l + j] += w * block(m, im.c[k], im.c[l], i, j);
      }
  }
  if (!invert_spd9(kaa, inv)) return false;
  for (int p = 0; p < 9; ++p)
    for (int q = 0; q < 9; ++q) im.kaa_inv[p][q] = 0.5 * (inv[p][q] + inv[q][p]);  // exactly symmetric
  return true;
}

void mode_amplitudes(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3],
                     double alpha[9]) {
  double sc[8][3][3], r[9];
  compatible_stress(g, im, m, u, sc, r);
  solve_modes(im, r, alpha);
}

void internal_force_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3],
                       double f[8][3]) {
  double sc[8][3][3], r[9], alpha[9], A[3][3][3];
  compatible_stress(g, im, m, u, sc, r);
  solve_modes(im, r, alpha);
  mode_gradients(im, alpha, A);
  for (int a = 0; a < 8; ++a) f[a][0] = f[a][1] = f[a][2] = 0;
  for (int gp = 0; gp < 8; ++gp) {
    // det J (sigma_compatible + sigma_modes): the modes' part comes with det J already.
    double P[3][3];
    mode_stress(m, A, gp, P);
    const double w = g.wdetJ[gp];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P[i][j] += w * sc[gp][i][j];
    for (int a = 0; a < 8; ++a) {
      const double *d = g.dNdX[gp][a];
      for (int i = 0; i < 3; ++i) f[a][i] += P[i][0] * d[0] + P[i][1] * d[1] + P[i][2] * d[2];
    }
  }
}

void stiffness_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, double K[24][24]) {
  stiffness(g, m, K);
  // Kua_(a,i)(k,j) = sum_gp sign_k(gp) block(dN_a(gp), c_k).
  double kua[24][9] = {};
  for (int gp = 0; gp < 8; ++gp)
    for (int a = 0; a < 8; ++a)
      for (int k = 0; k < 3; ++k) {
        const double sg = kNodeSign[gp][k];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            kua[3 * a + i][3 * k + j] += sg * block(m, g.dNdX[gp][a], im.c[k], i, j);
      }
  // K_c = Kuu - Kua Kaa^-1 Kau, the upper triangle computed and mirrored (exactly symmetric).
  double t[24][9];
  for (int r = 0; r < 24; ++r)
    for (int q = 0; q < 9; ++q) {
      double s = 0;
      for (int p = 0; p < 9; ++p) s += kua[r][p] * im.kaa_inv[p][q];
      t[r][q] = s;
    }
  for (int r = 0; r < 24; ++r)
    for (int c = r; c < 24; ++c) {
      double s = 0;
      for (int q = 0; q < 9; ++q) s += t[r][q] * kua[c][q];
      K[r][c] -= s;
      K[c][r] = K[r][c];
    }
}

double stiffness_max_entry_im(const Geometry &g, const IncompatibleModes &im, const Lame &m) {
  double K[24][24];
  stiffness_im(g, im, m, K);
  double top = 0;
  for (int r = 0; r < 24; ++r) top = std::fmax(top, K[r][r]);
  return top;
}

void gauss_stress_im(const Geometry &g, const IncompatibleModes &im, int gp, const Lame &m,
                     const double u[8][3], double sigma[3][3]) {
  double sc[8][3][3], r[9], alpha[9], A[3][3][3], st[3][3];
  compatible_stress(g, im, m, u, sc, r);
  solve_modes(im, r, alpha);
  mode_gradients(im, alpha, A);
  mode_stress(m, A, gp, st);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) sigma[i][j] = sc[gp][i][j] + st[i][j] / g.wdetJ[gp];
}

Stress stress_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3]) {
  double sc[8][3][3], r[9], alpha[9], A[3][3][3];
  compatible_stress(g, im, m, u, sc, r);
  solve_modes(im, r, alpha);
  mode_gradients(im, alpha, A);
  Stress out;
  for (int gp = 0; gp < 8; ++gp) {
    double st[3][3], s[3][3];
    mode_stress(m, A, gp, st);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s[i][j] = sc[gp][i][j] + st[i][j] / g.wdetJ[gp];
    accumulate(out, s, g.wdetJ[gp] / g.volume);
  }
  return out;
}

}  // namespace fedem::hex8
