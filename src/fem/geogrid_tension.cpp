#include "fem/geogrid_tension.hpp"

#include <cmath>

#include "fem/fe_boundary.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

TensionGrips grip_for_tension(FeModel &model, const GeogridParams &p, double strain) {
  TensionGrips g;
  g.x_lo = p.x_min();
  g.x_hi = p.x_max();
  g.grip_length = g.x_hi - g.x_lo;
  g.stretch = strain * g.grip_length;
  g.tributary_width = p.longitudinal_ribs * p.pitch_y();
  const double big = 1e3;
  fix_box(model, NodeBox{{-big, -big, -big}, {g.x_lo, big, big}});
  fix_box(model, NodeBox{{g.x_hi, -big, -big}, {big, big, big}}, kAllComponents, {g.stretch, 0, 0});
  const FeMesh &mesh = model.mesh();
  PetscScalar *u;
  FEDEM_PETSC(VecGetArray(model.displacement(), &u));
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v)) u[mesh.owned_dof(v)] = strain * (mesh.reference_position(v)[0] - g.x_lo);
  FEDEM_PETSC(VecRestoreArray(model.displacement(), &u));
  model.apply_constraints();
  return g;
}

double grip_force(FeModel &model, const TensionGrips &g) {
  model.compute_internal_force();
  const FeMesh &mesh = model.mesh();
  const double tol = 1e-9 * g.grip_length;
  const PetscScalar *f;
  FEDEM_PETSC(VecGetArrayRead(model.internal_force(), &f));
  // Fixed-point sum so that the reported force does not depend on the partition's summation
  // order; the bound is generous (1 GN).
  FixedPointSum sum(1e9);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v) && mesh.reference_position(v)[0] > g.x_hi - tol)
      sum.add(PetscRealPart(f[mesh.owned_dof(v)]));
  FEDEM_PETSC(VecRestoreArrayRead(model.internal_force(), &f));
  return sum.finish(model.comm());
}

double rib_gauge_strain(const FeModel &model, const GeogridParams &p) {
  // Sum of u_x over the nodes on every segment's end face minus those on its start face, over
  // (nodes per face x segments x segment length).
  const FeMesh &mesh = model.mesh();
  // Centre lines of the first transverse and the first longitudinal rib.
  const double hw = 0.5 * p.rib_width, x0 = p.x_min() + hw, y0 = p.y_min() + hw;
  const double px = p.pitch_x(), py = p.pitch_y(), tol = 1e-9 * p.length;
  const PetscScalar *u;
  FEDEM_PETSC(VecGetArrayRead(model.displacement(), &u));
  FixedPointSum du(1e3);
  std::int64_t start_nodes = 0;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    if (!mesh.owned(v)) continue;
    const double *x = mesh.reference_position(v);
    const double ry = (x[1] - y0) / py, rx = (x[0] - x0) / px;
    if (std::fabs(x[1] - (y0 + std::round(ry) * py)) > hw + tol) continue;  // not in a longitudinal rib
    const long j = std::lround(rx);
    const double off = x[0] - (x0 + j * px);
    const bool start = std::fabs(off - hw) < tol && j < p.transverse_ribs - 1;
    const bool end = std::fabs(off + hw) < tol && j > 0;
    if (start) {
      du.add(-PetscRealPart(u[mesh.owned_dof(v)]));
      ++start_nodes;
    }
    if (end) du.add(PetscRealPart(u[mesh.owned_dof(v)]));
  }
  FEDEM_PETSC(VecRestoreArrayRead(model.displacement(), &u));
  const std::int64_t n = global_sum(model.comm(), start_nodes);
  return n > 0 ? du.finish(model.comm()) / (static_cast<double>(n) * (px - p.rib_width)) : 0.0;
}

double expected_tension_stiffness(const GeogridParams &p, double young) {
  return young * p.rib_width * p.rib_thickness / p.pitch_y();
}

}  // namespace fedem
