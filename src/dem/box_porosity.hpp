// Porosity of the boxes of a grid (docs/model.md section 4): n = 1 - V_solid / V_box, with V_solid the
// exact volume of the sphere parts inside the box (sphere_box_volume.hpp), each owned particle
// counted once. The few overlaps between touching spheres (of the order of 1e-3 of a radius) are
// counted twice, as a solid fraction from sphere volumes always does.
//
// Rank-count independence: the per-box volumes are summed exactly (ExactSum in a power-of-two unit
// of the box volume: resolution 2^-80 of it), so every porosity is the same bits at any np.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "dem/box_grid.hpp"
#include "mpi/exact_sum.hpp"

namespace fedem {

struct PorositySums {
  std::vector<ExactSum> solid;          // per box, in units of 2^-unit_exponent m^3
  std::vector<std::int64_t> particles;  // spheres with a part in the box
  int unit_exponent = 0;
  explicit PorositySums(const BoxGrid &grid);
};

// Pure: adds the parts of one sphere to the boxes it reaches.
void add_sphere(const BoxGrid &grid, Vec3 centre, double r, PorositySums &s);

struct BoxPorosity {
  double solid_volume = 0;  // m^3
  double porosity = 1;      // -
  std::int64_t particles = 0;
};

// Pure: the porosities from (summed) sums.
std::vector<BoxPorosity> box_porosity_from_sums(const BoxGrid &grid, const PorositySums &s);
// Collective: the porosities of the spheres x[0..n), r[0..n) of every rank (each sphere on one rank).
std::vector<BoxPorosity> box_porosity(MPI_Comm comm, const BoxGrid &grid, const Vec3 *x, const double *r,
                                      std::size_t n);

}  // namespace fedem
