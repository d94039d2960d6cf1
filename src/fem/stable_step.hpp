// Largest eigenvalue of M^-1 K for the explicit step dt_FE_max = 2/sqrt(lambda_max) (Eq. 2-3),
// on the free dofs (constrained rows and columns removed), with the model's current masses:
//   - Gershgorin bound (Eq. 3) max_i sum_j |K_ij| / M_ii from the assembled K: never below lambda_max;
//   - an iterative estimate: CG on K preconditioned by M^-1 with a random right-hand side; the
//     Lanczos tridiagonal of that run (KSPComputeExtremeSingularValues) gives Ritz values of
//     M^-1 K, the largest converging from below to lambda_max within a few tens of iterations.
#pragma once
#include "fem/fe_model.hpp"

namespace fedem {

struct EigenEstimate {
  double gershgorin = 0;   // 1/s^2
  double lanczos = 0;      // 1/s^2
  double lanczos_min = 0;  // smallest Ritz value seen (a rough upper bound of lambda_min), 1/s^2
  int iterations = 0;
};

// Collective.
EigenEstimate estimate_lambda_max(const FeModel &model, int iterations = 40);

}  // namespace fedem
