#include "fem/fe_stiffness.hpp"

#include <cmath>
#include <vector>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

Mat assemble_stiffness(const FeModel &model, StiffnessSums sums, double *grid) {
  const FeMesh &mesh = model.mesh();
  double Ke[24][24];
  // exact: the largest element entry (a diagonal one) sets the grid the entries are rounded to. The
  // computed entries may exceed it by an ulp or two; the grid leaves room for that (a rounded
  // entry stays below 2^45 grid, so 2^8 of them still add exactly).
  double step = 0, inv_step = 0;
  if (sums == StiffnessSums::exact) {
    double top = 0;
    for (PetscInt c = 0; c < mesh.num_cells(); ++c)
      if (model.cell_active(c)) top = std::fmax(top, model.element_stiffness_max_entry(c));
    top = global_max(model.comm(), top);
    int e = 0;
    std::frexp(top, &e);  // top < 2^e
    step = top > 0 ? std::ldexp(1.0, e - 44) : 0.0;
    inv_step = top > 0 ? std::ldexp(1.0, 44 - e) : 0.0;
  }
  if (grid) *grid = step;
  Mat K;
  FEDEM_PETSC(DMCreateMatrix(mesh.dm(), &K));
  FEDEM_PETSC(MatZeroEntries(K));
  PetscInt rows[24];
  PetscScalar values[24 * 24];
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    if (!model.cell_active(c)) continue;
    model.element_stiffness(c, Ke);
    const PetscInt *n = mesh.cell_nodes(c);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) rows[3 * a + i] = mesh.global_dof(n[a]) + i;
    if (sums == StiffnessSums::exact)
      for (int r = 0; r < 24; ++r)
        for (int q = 0; q < 24; ++q) values[24 * r + q] = std::nearbyint(Ke[r][q] * inv_step) * step;
    else
      for (int r = 0; r < 24; ++r)
        for (int q = 0; q < 24; ++q) values[24 * r + q] = Ke[r][q];
    FEDEM_PETSC(MatSetValues(K, 24, rows, 24, rows, values, ADD_VALUES));
  }
  FEDEM_PETSC(MatAssemblyBegin(K, MAT_FINAL_ASSEMBLY));
  FEDEM_PETSC(MatAssemblyEnd(K, MAT_FINAL_ASSEMBLY));
  FEDEM_PETSC(MatSetOption(K, MAT_SYMMETRIC, PETSC_TRUE));
  return K;
}

void eliminate_constrained(const FeModel &model, Mat K, double diag, Vec x, Vec b) {
  PetscInt rstart;
  FEDEM_PETSC(MatGetOwnershipRange(K, &rstart, nullptr));
  std::vector<PetscInt> rows;
  const auto &con = model.constrained();
  for (std::size_t d = 0; d < con.size(); ++d)
    if (con[d]) rows.push_back(rstart + static_cast<PetscInt>(d));
  FEDEM_PETSC(MatZeroRowsColumns(K, static_cast<PetscInt>(rows.size()), rows.data(), diag, x, b));
}

}  // namespace fedem
