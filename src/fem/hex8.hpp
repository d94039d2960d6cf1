// The 8-node trilinear hexahedron ("brick", docs/model.md section 2) as pure kernels: inputs in, result
// out, no state. Node order is HexMesh's (VTK). 2x2x2 Gauss rule, isotropic linear elasticity;
// small-strain kinematics (the paper's) or total-Lagrangian St. Venant-Kirchhoff (large rotations,
// so that a sagging grid carries membrane tension). SI units throughout.
//
// Two elements share the geometry, the mass and the Gauss rule:
//   hex8     the fully integrated trilinear brick (the paper's). Slender bricks lock in bending:
//            a rib one brick thick with segments 7 times longer than thick is far too stiff.
//   hex8_im  Wilson-Taylor incompatible modes: nine internal displacement modes, (1 - xi^2),
//            (1 - eta^2), (1 - zeta^2) in each component, added to the trilinear field and condensed
//            out element by element (they are internal: no mass, no coupling to neighbours, in
//            static equilibrium with the nodal displacements at every instant). A rectangular
//            brick then bends exactly under a constant moment. Taylor, Beresford and Wilson's fix
//            for distorted elements: the modes' derivatives are taken with the centre Jacobian J0
//            and scaled by det J0 / det J, so that their strains integrate to zero over any brick
//            and a constant strain state is reproduced exactly (the patch test). The modes'
//            amplitudes follow from the nodal displacements by alpha = -Kaa^-1 Kau u (Kaa, 9 x 9,
//            stored per element with its inverse); internal force and stresses include the modes'
//            strains. Small strain only (a total-Lagrangian version would need an element-level
//            Newton solve for alpha each step, state carried between steps).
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
enum class ElementType { hex8, hex8_im };
const char *element_name(ElementType t);  // "hex8", "hex8_im"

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

// --- hex8_im: the incompatible modes (small strain) ---
// Per element: the modes' gradient basis and the inverse of their stiffness. Mode k (1 - xi_k^2)
// in component i has, at Gauss point gp, the gradient sign_k(gp) c[k] / det J(gp) (1/m), with
// c[k][j] = -2/sqrt(3) det J0 (J0^-1)_kj and sign_k(gp) = -+1 the sign of the point's xi_k: the
// Gauss-point values of det J(gp) x gradient sum to zero (the patch-test condition). Internal
// dof (k, i) has index 3k + i.
struct IncompatibleModes {
  double c[3][3];        // m^2
  double kaa_inv[9][9];  // inverse of the modes' stiffness Kaa (m/N)
};
// From the node coordinates X (m), their Geometry and the material. Returns false if J0 is not
// positive or Kaa is not positive definite (a degenerate brick).
bool compute_incompatible_modes(const double X[8][3], const Geometry &g, const Lame &m,
                                IncompatibleModes &im);
// The modes' amplitudes alpha (m) for the nodal displacements u: alpha = -Kaa^-1 Kau u.
void mode_amplitudes(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3],
                     double alpha[9]);
// Internal nodal forces of the condensed element, K_c u with K_c = Kuu - Kua Kaa^-1 Kau (N).
void internal_force_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3],
                       double f[8][3]);
// The condensed stiffness K_c (N/m), the operator internal_force_im applies.
void stiffness_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, double K[24][24]);
// Its largest entry in magnitude, its largest diagonal entry (K_c is symmetric positive
// semi-definite), computed from K_c itself (N/m).
double stiffness_max_entry_im(const Geometry &g, const IncompatibleModes &im, const Lame &m);
// Stress at one Gauss point and the Gauss-point averages, incompatible strains included (Pa).
void gauss_stress_im(const Geometry &g, const IncompatibleModes &im, int gp, const Lame &m,
                     const double u[8][3], double sigma[3][3]);
Stress stress_im(const Geometry &g, const IncompatibleModes &im, const Lame &m, const double u[8][3]);

}  // namespace fedem::hex8
