#include "fem/stable_step.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "fem/fe_stiffness.hpp"
#include "mpi/error.hpp"

namespace fedem {

namespace {

// A number in [0, 1) from an integer (splitmix64 finaliser).
double unit_hash(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// The largest and smallest eigenvalue of the Lanczos tridiagonal (diagonal alpha, off-diagonal
// beta[0..m-2]) and the residual bound beta[m-1] |s_m| of the largest (s: its unit eigenvector).
struct RitzValues {
  double top = 0, bottom = 0, residual = 0;
};
RitzValues ritz_values(const std::vector<double> &alpha, const std::vector<double> &beta) {
  const Eigen::Index n = static_cast<Eigen::Index>(alpha.size());
  Eigen::VectorXd diag(n), sub(std::max<Eigen::Index>(n - 1, 0));
  for (Eigen::Index k = 0; k < n; ++k) diag(k) = alpha[k];
  for (Eigen::Index k = 0; k + 1 < n; ++k) sub(k) = beta[k];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  es.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
  RitzValues r;
  r.top = es.eigenvalues()(n - 1);  // ascending
  r.bottom = es.eigenvalues()(0);
  r.residual = beta[n - 1] * std::fabs(es.eigenvectors()(n - 1, n - 1));
  return r;
}

}  // namespace

double round_significant_bits(double x, int bits) {
  if (x == 0 || !std::isfinite(x)) return x;
  int e = 0;
  std::frexp(x, &e);  // |x| in [2^(e-1), 2^e)
  return std::ldexp(std::round(std::ldexp(x, bits - e)), e - bits);
}

EigenEstimate estimate_lambda_max(const FeModel &model, int max_iterations, double tolerance) {
  EigenEstimate e;
  double grid = 0;
  Mat K = assemble_stiffness(model, StiffnessSums::exact, &grid);
  eliminate_constrained(model, K, 0.0);

  // Gershgorin over the owned rows (a zeroed row gives 0, so constrained dofs drop out). A row's
  // columns come in PETSc's global numbering, which depends on the partition, so |K_ij| are added
  // exactly: multiples of `grid` below 2^53 grid each (2^9 element terms of at most 2^44 grid),
  // in a unit that takes 2^10 of them.
  const double unit = exact_unit(grid * 0x1p63);
  Vec ratio = model.create_global_vec();
  PetscInt rstart, rend;
  FEDEM_PETSC(MatGetOwnershipRange(K, &rstart, &rend));
  const PetscScalar *m;
  PetscScalar *r;
  FEDEM_PETSC(VecGetArrayRead(model.mass(), &m));
  FEDEM_PETSC(VecGetArray(ratio, &r));
  for (PetscInt row = rstart; row < rend; ++row) {
    PetscInt ncols;
    const PetscScalar *vals;
    FEDEM_PETSC(MatGetRow(K, row, &ncols, nullptr, &vals));
    ExactSum s;
    for (PetscInt k = 0; k < ncols; ++k) s.add(std::fabs(PetscRealPart(vals[k])) * unit);
    FEDEM_PETSC(MatRestoreRow(K, row, &ncols, nullptr, &vals));
    r[row - rstart] = to_double(s) / unit / PetscRealPart(m[row - rstart]);
  }
  FEDEM_PETSC(VecRestoreArray(ratio, &r));
  FEDEM_PETSC(VecRestoreArrayRead(model.mass(), &m));
  PetscReal gmax;
  FEDEM_PETSC(VecMax(ratio, nullptr, &gmax));
  e.gershgorin = gmax;

  // Lanczos on A = D K D, D = M^-1/2 on the free dofs and 0 on the constrained ones (so the
  // Krylov space stays in the free subspace). The start vector is pseudo-random by node id (the
  // same vector at any rank count, so dt does not depend on the partition).
  Vec q = ratio, d = model.create_global_vec(), w = model.create_global_vec(), t = model.create_global_vec(),
      q_prev = model.create_global_vec();
  const FeMesh &mesh = model.mesh();
  const auto &con = model.constrained();
  PetscScalar *da;
  FEDEM_PETSC(VecGetArrayRead(model.mass(), &m));
  FEDEM_PETSC(VecGetArray(d, &da));
  FEDEM_PETSC(VecGetArray(q, &r));
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    if (!mesh.owned(v)) continue;
    for (int i = 0; i < 3; ++i) {
      const PetscInt k = mesh.owned_dof(v) + i;
      r[k] = con[k] ? 0.0 : 0.5 + unit_hash(static_cast<std::uint64_t>(3 * mesh.node_id(v) + i));
      da[k] = con[k] ? 0.0 : 1 / std::sqrt(PetscRealPart(m[k]));
    }
  }
  FEDEM_PETSC(VecRestoreArray(q, &r));
  FEDEM_PETSC(VecRestoreArray(d, &da));
  FEDEM_PETSC(VecRestoreArrayRead(model.mass(), &m));
  PetscReal qn = 0;
  FEDEM_PETSC(VecNormalize(q, &qn));
  e.tolerance = tolerance;
  std::vector<double> alpha, beta;
  const int its = std::max(2, max_iterations);
  for (int j = 0; j < its && qn > 0; ++j) {
    FEDEM_PETSC(VecPointwiseMult(t, d, q));
    FEDEM_PETSC(MatMult(K, t, w));
    FEDEM_PETSC(VecPointwiseMult(w, d, w));
    if (j > 0) FEDEM_PETSC(VecAXPY(w, -beta.back(), q_prev));
    PetscScalar a = 0;
    FEDEM_PETSC(VecDot(w, q, &a));
    FEDEM_PETSC(VecAXPY(w, -a, q));
    PetscReal b = 0;
    FEDEM_PETSC(VecNorm(w, NORM_2, &b));
    alpha.push_back(PetscRealPart(a));
    beta.push_back(b);
    e.iterations = j + 1;
    const bool last = j + 1 == its || !(b > 0);
    if ((j + 1) % 5 == 0 || last) {
      const RitzValues rv = ritz_values(alpha, beta);
      e.lanczos = round_significant_bits(rv.top, 30);
      e.lanczos_min = round_significant_bits(rv.bottom, 30);
      e.residual = round_significant_bits(rv.residual, 30);
      e.converged = e.lanczos > 0 && e.residual <= tolerance * e.lanczos;
      if (e.converged) break;
    }
    if (last) break;
    std::swap(q_prev, q);
    FEDEM_PETSC(VecCopy(w, q));
    FEDEM_PETSC(VecScale(q, 1 / b));
  }
  for (Vec *x : {&d, &w, &t, &q_prev}) FEDEM_PETSC(VecDestroy(x));
  ratio = q;  // the swaps may have exchanged the two
  FEDEM_PETSC(VecDestroy(&ratio));
  FEDEM_PETSC(MatDestroy(&K));
  return e;
}

}  // namespace fedem
