// The static small-strain solution of K u = P with the constrained dofs at their prescribed
// values, by a sparse direct solver (KSPPREONLY + LU through MUMPS, which Debian's PETSc has): the
// reference the explicit solver is checked against, and the linear answer of a study.
#pragma once
#include "fem/fe_model.hpp"

namespace fedem {

// Collective. u (a global Vec of the model's layout) receives the solution.
void solve_static_direct(const FeModel &model, Vec u);

}  // namespace fedem
