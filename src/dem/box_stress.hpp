// Love-Weber average stress in the boxes of a grid (docs/model.md section 4, Eq. 14):
//   sigma_ij = (1/V) sum_c w_c l_i f_j,   compression positive,
// with, for a particle pair, l = xB - xA (the branch vector) and f the contact force on B; for a
// particle against a wall (a rigid body, an interface facet), l = x_particle - x_contact (from the
// contact point to the centre) and f the force on the particle. Both give l.f > 0 in compression.
//
// Contacts straddling a box face: each contact is a bar along l that carries f (the bar is the
// contact's share of the two particles' internal stress fields), and w_c is the fraction of the
// bar's length inside the box (the segment clipped to the box). So the boxes of a grid share a
// straddling contact in proportion and their stresses add up to the stress of their union: a grid
// of boxes measures the same total whatever its box size, and a box whose height is not a
// multiple of the particle size has no spurious jumps. In a static packing under a uniform load the
// clipped sum equals the load exactly (tests/dem/test_love_weber.cpp). A bar lying in a face plane
// (zero extent along that axis) belongs to the box above the face (half-open, as the fabric's
// contact points).
//
// Boundary contacts: the walls' contacts enter as bars from the contact point to the particle
// centre, so a box that touches a wall measures the wall's load too (without them the rows of
// boxes along a wall would lose about r/box height of their stress). Rigid bodies (their faces are
// walls) and interface facets (ExternalInteraction::contacts) enter the same way.
//
// The full tensor is kept (l_i f_j is not symmetric contact by contact; its sum is, to the degree
// that the particles are in moment equilibrium). Rank-count independence: the per-box sums are
// exact (ExactSum, N m), so every box's tensor is the same bits at any np.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "dem/box_grid.hpp"
#include "dem/measured_contacts.hpp"
#include "mpi/exact_sum.hpp"

namespace fedem {

// Fraction of the segment [a, b] inside `box` (0 to 1): the segment clipped to the box. Along an
// axis where the segment has no extent, the box is half-open [lo, hi).
double segment_fraction_in_box(Vec3 a, Vec3 b, const Box &box);

struct StressSums {
  std::vector<ExactSum> lf;            // [box * 9 + 3 i + j]: sum w l_i f_j, N m
  std::vector<std::int64_t> contacts;  // bars with a part in the box
  explicit StressSums(std::size_t boxes = 0) : lf(9 * boxes), contacts(boxes, 0) {}
};

// Pure: adds the bar from `a` to `b` carrying `f` (l = b - a; f as in the header) to the boxes
// it crosses.
void add_bar(const BoxGrid &grid, Vec3 a, Vec3 b, Vec3 f, StressSums &s);
// Pure: every contact of `c` (pairs and boundary contacts).
StressSums stress_sums(const BoxGrid &grid, const ContactSet &c);

struct BoxStress {
  double sigma[3][3] = {};  // Pa, compression positive
  std::int64_t contacts = 0;
};

// Pure: the stresses from (summed) sums.
std::vector<BoxStress> box_stress_from_sums(const BoxGrid &grid, const StressSums &s);
// Collective: sums every rank's contribution (exactly) and evaluates it.
std::vector<BoxStress> reduce_box_stress(MPI_Comm comm, const BoxGrid &grid, StressSums s);

}  // namespace fedem
