#include "fem/static_solve.hpp"

#include <petscksp.h>

#include "fem/fe_stiffness.hpp"
#include "mpi/error.hpp"

namespace fedem {

void solve_static_direct(const FeModel &model, Vec u) {
  Mat K = assemble_stiffness(model);
  Vec b = model.create_global_vec(), x = model.create_global_vec();
  FEDEM_PETSC(VecCopy(model.external_force(), b));
  PetscScalar *xa;
  FEDEM_PETSC(VecGetArray(x, &xa));
  const auto &con = model.constrained();
  const auto &pre = model.prescribed();
  for (std::size_t d = 0; d < con.size(); ++d) xa[d] = con[d] ? pre[d] : 0.0;
  FEDEM_PETSC(VecRestoreArray(x, &xa));
  eliminate_constrained(model, K, 1.0, x, b);

  KSP ksp;
  PC pc;
  FEDEM_PETSC(KSPCreate(model.comm(), &ksp));
  FEDEM_PETSC(KSPSetOptionsPrefix(ksp, "fe_direct_"));
  FEDEM_PETSC(KSPSetOperators(ksp, K, K));
  FEDEM_PETSC(KSPSetType(ksp, KSPPREONLY));
  FEDEM_PETSC(KSPGetPC(ksp, &pc));
  FEDEM_PETSC(PCSetType(pc, PCLU));
  FEDEM_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  FEDEM_PETSC(KSPSetErrorIfNotConverged(ksp, PETSC_TRUE));
  FEDEM_PETSC(KSPSetFromOptions(ksp));  // -fe_direct_ksp_* / -fe_direct_pc_* tune it
  FEDEM_PETSC(KSPSolve(ksp, b, u));
  FEDEM_PETSC(KSPDestroy(&ksp));
  FEDEM_PETSC(VecDestroy(&x));
  FEDEM_PETSC(VecDestroy(&b));
  FEDEM_PETSC(MatDestroy(&K));
}

}  // namespace fedem
