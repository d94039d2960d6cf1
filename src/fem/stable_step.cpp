#include "fem/stable_step.hpp"

#include <petscksp.h>

#include <cmath>
#include <cstdint>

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

// PCSHELL apply: y = M^-1 x (lumped, so pointwise).
PetscErrorCode apply_inverse_mass(PC pc, Vec x, Vec y) {
  PetscFunctionBeginUser;
  void *ctx = nullptr;
  PetscCall(PCShellGetContext(pc, &ctx));
  PetscCall(VecPointwiseDivide(y, x, static_cast<Vec>(ctx)));
  PetscFunctionReturn(0);
}

}  // namespace

double round_significant_bits(double x, int bits) {
  if (x == 0 || !std::isfinite(x)) return x;
  int e = 0;
  std::frexp(x, &e);  // |x| in [2^(e-1), 2^e)
  return std::ldexp(std::round(std::ldexp(x, bits - e)), e - bits);
}

EigenEstimate estimate_lambda_max(const FeModel &model, int iterations) {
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

  // Lanczos through CG. The right-hand side is pseudo-random by node id (the same vector at any
  // rank count, so dt does not depend on the partition) and zero on the constrained dofs, so the
  // Krylov space stays in the free subspace.
  Vec b = ratio, x = model.create_global_vec();
  const FeMesh &mesh = model.mesh();
  const auto &con = model.constrained();
  FEDEM_PETSC(VecGetArray(b, &r));
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    if (!mesh.owned(v)) continue;
    for (int i = 0; i < 3; ++i) {
      const PetscInt d = mesh.owned_dof(v) + i;
      r[d] = con[d] ? 0.0 : 0.5 + unit_hash(static_cast<std::uint64_t>(3 * mesh.node_id(v) + i));
    }
  }
  FEDEM_PETSC(VecRestoreArray(b, &r));

  KSP ksp;
  PC pc;
  FEDEM_PETSC(KSPCreate(model.comm(), &ksp));
  FEDEM_PETSC(KSPSetOptionsPrefix(ksp, "fe_eig_"));
  FEDEM_PETSC(KSPSetOperators(ksp, K, K));
  FEDEM_PETSC(KSPSetType(ksp, KSPCG));
  FEDEM_PETSC(KSPGetPC(ksp, &pc));
  FEDEM_PETSC(PCSetType(pc, PCSHELL));
  FEDEM_PETSC(PCShellSetContext(pc, model.mass()));
  FEDEM_PETSC(PCShellSetApply(pc, apply_inverse_mass));
  FEDEM_PETSC(PCShellSetName(pc, "inverse lumped mass"));
  // A fixed number of iterations: no convergence test is wanted, only the Lanczos coefficients.
  FEDEM_PETSC(KSPSetTolerances(ksp, 1e-300, 1e-300, PETSC_DEFAULT, iterations));
  FEDEM_PETSC(KSPSetNormType(ksp, KSP_NORM_PRECONDITIONED));
  FEDEM_PETSC(KSPSetComputeEigenvalues(ksp, PETSC_TRUE));
  FEDEM_PETSC(KSPSetErrorIfNotConverged(ksp, PETSC_FALSE));
  FEDEM_PETSC(KSPSetFromOptions(ksp));  // -fe_eig_ksp_max_it etc. tune the estimate
  FEDEM_PETSC(KSPSolve(ksp, b, x));
  PetscReal emax = 0, emin = 0;
  PetscInt its = 0;
  FEDEM_PETSC(KSPGetIterationNumber(ksp, &its));
  FEDEM_PETSC(KSPComputeExtremeSingularValues(ksp, &emax, &emin));
  // The Ritz values carry the rank-dependent rounding of PETSc's inner products (see the header).
  e.lanczos = round_significant_bits(emax, 30);
  e.lanczos_min = round_significant_bits(emin, 30);
  e.iterations = static_cast<int>(its);
  FEDEM_PETSC(KSPDestroy(&ksp));
  FEDEM_PETSC(VecDestroy(&x));
  FEDEM_PETSC(VecDestroy(&ratio));
  FEDEM_PETSC(MatDestroy(&K));
  return e;
}

}  // namespace fedem
