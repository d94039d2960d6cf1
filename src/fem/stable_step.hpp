// Largest eigenvalue of M^-1 K for the explicit step dt_FE_max = 2/sqrt(lambda_max) (Eq. 2-3),
// on the free dofs (constrained rows and columns removed), with the model's current masses:
//   - Gershgorin bound (Eq. 3) max_i sum_j |K_ij| / M_ii from the assembled K: never below lambda_max;
//   - an iterative estimate: CG on K preconditioned by M^-1 with a random right-hand side; the
//     Lanczos tridiagonal of that run (KSPComputeExtremeSingularValues) gives Ritz values of
//     M^-1 K, the largest converging from below to lambda_max within a few tens of iterations.
//
// Rank-count independence. K is assembled with exact sums (StiffnessSums::exact) and the row sums
// |K_ij| are exact sums too, so the Gershgorin bound has the same bits at any rank count. The
// Krylov run's inner products are PETSc's (partial sums per rank, then MPI_SUM of doubles): its
// Ritz values differ in the last bits between rank counts, so they are rounded to 30 significant
// bits (round_significant_bits). A difference of 1e-15 relative then changes the rounded value
// only if it straddles a rounding boundary, about once in 10^6 (the relative step is 2^-30 =
// 9.3e-10; the estimate is a few percent below lambda_max anyway), and dt, the mass scaling and
// the initial damping, which derive from these, are then identical.
#pragma once
#include "fem/fe_model.hpp"

namespace fedem {

// x rounded to the nearest number with `bits` significant bits (x itself if 0 or not finite).
double round_significant_bits(double x, int bits);

struct EigenEstimate {
  double gershgorin = 0;   // 1/s^2 (exact sums)
  double lanczos = 0;      // 1/s^2 (30 significant bits)
  double lanczos_min = 0;  // smallest Ritz value seen (a rough upper bound of lambda_min), 1/s^2 (30 bits)
  int iterations = 0;
};

// Collective.
EigenEstimate estimate_lambda_max(const FeModel &model, int iterations = 40);

}  // namespace fedem
