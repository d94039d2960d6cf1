// The assembled small-strain stiffness matrix K of the active elements (a parallel AIJ matrix
// preallocated by the DM's FE adjacency), for the stable-step estimates and the direct static
// solve. The explicit solver never needs it.
#pragma once
#include <petscmat.h>

#include "fem/fe_model.hpp"

namespace fedem {

// Collective. The caller destroys the matrix.
Mat assemble_stiffness(const FeModel &model);

// Collective. Zeroes the rows and columns of the model's constrained dofs and puts `diag` on their
// diagonal. With x (prescribed values at the constrained dofs) and b given, b is corrected so that
// K u = b keeps the prescribed values (MatZeroRowsColumns).
void eliminate_constrained(const FeModel &model, Mat K, double diag, Vec x = nullptr, Vec b = nullptr);

}  // namespace fedem
