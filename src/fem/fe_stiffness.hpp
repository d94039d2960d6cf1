// The assembled small-strain stiffness matrix K of the active elements (a parallel AIJ matrix
// preallocated by the DM's FE adjacency), for the stable-step estimates and the direct static
// solve. The explicit solver never needs it.
#pragma once
#include <petscmat.h>

#include "fem/fe_model.hpp"

namespace fedem {

// How the element entries are added into K.
//   as_computed: as they come (the direct solve's K); PETSc adds them in the order of this rank's
//     cells, then the other ranks' contributions to its rows, so the last bits depend on the
//     partition.
//   exact: each element entry is first rounded to a multiple of 2^(e-44), with 2^e above the
//     largest |entry| of any active element (a global max, the same at any rank count). An
//     assembled entry, a sum of up to 2^9 such multiples, is then exact in double whatever the
//     order, so K has the same bits at any rank count; each entry moves by at most 2^-45 of the
//     largest element entry. For the stable-step estimates (Eq. 3 and Lanczos).
enum class StiffnessSums { as_computed, exact };

// Collective. The caller destroys the matrix. grid (if given) receives the multiple that the
// entries were rounded to (0 for as_computed).
Mat assemble_stiffness(const FeModel &model, StiffnessSums sums = StiffnessSums::as_computed,
                       double *grid = nullptr);

// Collective. Zeroes the rows and columns of the model's constrained dofs and puts `diag` on their
// diagonal. With x (prescribed values at the constrained dofs) and b given, b is corrected so that
// K u = b keeps the prescribed values (MatZeroRowsColumns).
void eliminate_constrained(const FeModel &model, Mat K, double diag, Vec x = nullptr, Vec b = nullptr);

}  // namespace fedem
