#include "coupling/fe_supports.hpp"

#include <algorithm>
#include <limits>

#include "mpi/error.hpp"
#include "mpi/exact_sum.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

void clamp_x_ends(FeModel &model, double length) {
  const FeMesh &mesh = model.mesh();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    lo = std::min(lo, mesh.reference_position(v)[0]);
    hi = std::max(hi, mesh.reference_position(v)[0]);
  }
  lo = global_min(model.comm(), lo);
  hi = global_max(model.comm(), hi);
  const double tol = 1e-9 * std::max(1.0, hi - lo);
  std::vector<PetscInt> nodes;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    const double x = mesh.reference_position(v)[0];
    if (x <= lo + length + tol || x >= hi - length - tol) nodes.push_back(v);
  }
  model.constrain_local_nodes(nodes, {true, true, true}, {0.0, 0.0, 0.0});
}

double support_reaction(FeModel &model, int component) {
  model.compute_internal_force();
  const PetscScalar *fi, *p;
  FEDEM_PETSC(VecGetArrayRead(model.internal_force(), &fi));
  FEDEM_PETSC(VecGetArrayRead(model.external_force(), &p));
  ExactSum s;
  const std::vector<char> &fixed = model.constrained();
  for (std::size_t d = static_cast<std::size_t>(component); d < fixed.size(); d += 3)
    if (fixed[d]) s.add(PetscRealPart(fi[d]) - PetscRealPart(p[d]));
  FEDEM_PETSC(VecRestoreArrayRead(model.internal_force(), &fi));
  FEDEM_PETSC(VecRestoreArrayRead(model.external_force(), &p));
  return global_sum_value(model.comm(), s);
}

}  // namespace fedem
