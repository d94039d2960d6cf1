// Supports of the FE bodies in the coupled studies and their tests: a strip clamped at its two
// ends, and the reaction the supports carry (collective; the sum is exact, so the result is the
// same bits at any rank count).
#pragma once
#include "fem/fe_model.hpp"

namespace fedem {

// Fixes every FE node within `length` (m) of the mesh's lowest or highest x (all components, at
// zero displacement): a strip clamped at its two ends.
void clamp_x_ends(FeModel &model, double length);

// Support reaction along `component` (0, 1, 2 = x, y, z): the sum over the constrained dofs of
// f_int - P for the current displacement (N). Computes the internal force.
double support_reaction(FeModel &model, int component);

}  // namespace fedem
