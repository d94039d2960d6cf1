// Fabric of the particle contacts (docs/model.md section 4, Eq. 13): Phi_ij = (1/Nc) sum n_i n_j over
// the Nc contacts of a region (n the unit branch vector), its principal values, and the
// contact-orientation histograms (rose diagrams) in the xz, yz and xy planes.
//
// A contact belongs to the region when its contact point (the middle of the overlap, on the line of
// centres) lies in the region, half-open [lo, hi) along each axis, so that the boxes of a grid
// share no contact. Only particle-particle contacts count (walls, bodies and facets are not part of
// the soil's fabric).
//
// Rose histograms: the contact normal's projection onto the plane (its first axis towards its
// second: x to z, y to z, x to y) makes an angle theta in [0, 180) degrees (a contact has no sign:
// n and -n are the same line); bin k holds the contacts with theta in [k, k + 1) * 180/bins
// degrees. A normal perpendicular to the plane (projection shorter than 1e-9) has no angle there
// and is left out of that plane's histogram.
//
// Rank-count independence: the six sums are exact (ExactSum), the histograms integer counts, so the
// tensor and its eigen-decomposition are the same bits at any np.
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

#include "dem/measured_contacts.hpp"
#include "mpi/exact_sum.hpp"

namespace fedem {

enum RosePlane { kRoseXZ = 0, kRoseYZ = 1, kRoseXY = 2 };

// What a rank contributes: sum n_i n_j (xx, yy, zz, xy, xz, yz), the count, the histograms.
struct FabricSums {
  ExactSum nn[6];
  std::int64_t contacts = 0;
  int bins = 0;
  std::vector<std::int64_t> rose;  // [plane * bins + bin]
};

struct Fabric {
  std::int64_t contacts = 0;
  double phi[3][3] = {};                // Eq. 13 (-); zero without contacts
  std::array<double, 3> eigenvalues{};  // descending
  std::array<Vec3, 3> eigenvectors{};   // unit; the largest |component| made positive
  int bins = 0;
  std::vector<std::int64_t> rose;  // [plane * bins + bin], counts
};

// Pure: the sums of the contacts whose contact point lies in `region`.
FabricSums fabric_sums(const std::vector<PairContact> &contacts, const Box &region, int bins);
// Pure: the same for bare unit normals (no region test): the kernel of fabric_sums.
void add_normal(Vec3 n, FabricSums &s);
// Pure: the tensor, its eigen-decomposition and the histograms from summed sums.
Fabric fabric_from_sums(const FabricSums &s);
// Collective: sums every rank's contribution (exactly) and evaluates it.
Fabric reduce_fabric(MPI_Comm comm, FabricSums s);

// Angle of the projection of n onto a rose plane, degrees in [0, 180); false if n is (nearly)
// perpendicular to the plane.
bool rose_angle(Vec3 n, RosePlane plane, double &degrees);

}  // namespace fedem
