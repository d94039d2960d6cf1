// Largest eigenvalue of M^-1 K for the explicit step dt_FE_max = 2/sqrt(lambda_max) (Eq. 2-3),
// on the free dofs (constrained rows and columns removed), with the model's current masses and the
// stiffness the model applies (FeModel::element_stiffness: the condensed one for hex8_im):
//   - Gershgorin bound (Eq. 3) max_i sum_j |K_ij| / M_ii from the assembled K: never below lambda_max;
//   - a Lanczos estimate: Lanczos on M^-1/2 K M^-1/2 from a pseudo-random start vector. Its largest
//     Ritz value theta approaches lambda_max from below. After every 5 iterations the Ritz pair's
//     residual bound rho = beta_m |s_m| (beta_m the last off-diagonal, s_m the last component of
//     the Ritz vector in the tridiagonal's eigenbasis; ||A y - theta y|| = rho, so an eigenvalue
//     lies within rho of theta) is compared with tolerance x theta; the run stops when it is
//     below (converged) or after max_iterations (not converged).
// lambda_max() is what a step may be taken from: theta when converged, otherwise the Gershgorin
// bound, which is always above lambda_max (a smaller, safe step; DynamicRelaxation says so on
// stdout). A step is never taken from an unconverged estimate.
//
// Rank-count independence. K is assembled with exact sums (StiffnessSums::exact) and the row sums
// |K_ij| are exact sums too, so the Gershgorin bound has the same bits at any rank count. The
// Lanczos inner products are PETSc's (partial sums per rank, then MPI_SUM of doubles): the Ritz
// values and residual bounds differ in the last bits between rank counts, so they are rounded to
// 30 significant bits (round_significant_bits) before they are used or compared. A difference of
// 1e-15 relative then changes a rounded value (or the convergence verdict) only if it straddles a
// rounding boundary, about once in 10^6 (the relative step is 2^-30 = 9.3e-10), and dt, the mass
// scaling and the initial damping, which derive from these, are then identical.
#pragma once
#include "fem/fe_model.hpp"

namespace fedem {

// x rounded to the nearest number with `bits` significant bits (x itself if 0 or not finite).
double round_significant_bits(double x, int bits);

struct EigenEstimate {
  double gershgorin = 0;   // 1/s^2 (exact sums)
  double lanczos = 0;      // largest Ritz value, 1/s^2 (30 significant bits)
  double lanczos_min = 0;  // smallest Ritz value seen (a rough upper bound of lambda_min), 1/s^2 (30 bits)
  double residual = 0;     // residual bound rho of the largest Ritz pair, 1/s^2 (30 bits)
  double tolerance = 0;    // the relative tolerance on rho / lanczos the run was given
  int iterations = 0;
  bool converged = false;  // residual <= tolerance x lanczos
  // The value a stable step may be computed from (1/s^2): never an unconverged estimate.
  double lambda_max() const { return converged ? lanczos : gershgorin; }
};

// Collective.
EigenEstimate estimate_lambda_max(const FeModel &model, int max_iterations = 200, double tolerance = 1e-3);

}  // namespace fedem
