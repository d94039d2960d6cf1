// The 8-node trilinear hexahedron ("brick", model.md section 2) as pure kernels: inputs in, result
// out, no state. Node order is HexMesh's (VTK). 2x2x2 Gauss rule, isotropic linear elasticity;
// small-strain kinematics (the paper's) or total-Lagrangian St. Venant-Kirchhoff (large rotations,
// so that a sagging grid carries membrane tension). SI units throughout.
#pragma once

namespace fedem::hex8 {

struct Material {
  double young = 1.4e9;  // Pa
  double poisson = 0.3;  // -
  double density = 910;  // kg/m^3
  double lambda() const { return young * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
  double mu() const { return young / (2 * (1 + poisson)); }
};

// Lame constants of a material, computed once per element group.
struct Lame {
  double lambda = 0, mu = 0;
  static Lame of(const Material &m) { return {m.lambda(), m.mu()}; }
};

enum class Kinematics { small_strain, total_lagrangian };

// Reference-configuration geometry of one element at its 8 Gauss points; constant for both
// kinematics (total-Lagrangian integrates over the reference volume), so computed once.
struct Geometry {
  double dNdX[8][8][3];  // [gauss point][node][d/dX_i] (1/m)
  double wdetJ[8];       // Gauss weight times Jacobian determinant (m^3)
  double volume;         // m^3
  double min_detJ;       // smallest Jacobian determinant over the Gauss points (m^3 per unit ref volume)
};

// Shape functions and their reference derivatives at a point (xi, eta, zeta) in [-1, 1]^3.
void shape(const double xi[3], double N[8], double dN[8][3]);
// Fills g from the node coordinates X (m). Returns false if a Jacobian is not positive (inverted
// or degenerate element, or a node order that is not HexMesh's).
bool compute_geometry(const double X[8][3], Geometry &g);

// Internal nodal forces f (N) for the nodal displacements u (m).
void internal_force(const Geometry &g, const Lame &m, Kinematics k, const double u[8][3], double f[8][3]);
// Small-strain (and total-Lagrangian at u = 0) stiffness, row/column index 3*node + component (N/m).
void stiffness(const Geometry &g, const Lame &m, double K[24][24]);
// The largest entry of that stiffness in magnitude: its largest diagonal entry (the matrix is
// symmetric positive semi-definite, so |K_rc| <= sqrt(K_rr K_cc)), at a tenth of its cost (N/m).
double stiffness_max_entry(const Geometry &g, const Lame &m);
// Row-sum lumped mass per node: rho * integral of N_a (kg). Positive for every trilinear brick,
// and sums to rho * volume because the N_a sum to one.
void lumped_mass(const Geometry &g, double density, double m[8]);

// Gauss-point average of the Cauchy stress component sigma_xx and of the von Mises stress (Pa).
struct Stress {
  double sxx = 0, von_mises = 0;
};
Stress stress(const Geometry &g, const Lame &m, Kinematics k, const double u[8][3]);

// Cauchy stress at one Gauss point (symmetric 3x3, Pa); exposed for tests.
void gauss_stress(const Geometry &g, int gp, const Lame &m, Kinematics k, const double u[8][3],
                  double sigma[3][3]);

}  // namespace fedem::hex8
