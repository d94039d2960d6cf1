// Clouds of non-overlapping spheres for the multilayer gravitational packing (a layer's particles
// before they fall): diameters from a normal distribution truncated at mean +- k SD, placed by
// random sequential addition in a box region.
//
// Deterministic: the generator is a counter-based hash of (seed, stream, draw) with its own
// normal transform (Box-Muller), not the standard library's distributions, whose algorithms are
// implementation-defined. The same parameters give the same cloud on any machine with IEEE
// doubles and the same libm, at any rank count (the cloud is made by one rank, or by every rank
// alike, and does not depend on the decomposition).
//
// Cost: O(N) expected. Diameters are drawn until the requested solid volume is reached, sorted
// largest first (large spheres placed first jam less), and each sphere tries random positions
// until it fits, checking only the 27 cells of a grid of cell size = the largest diameter.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

struct SizeDistribution {
  double mean_diameter = 10.2e-3;  // m
  double sd_diameter = 2.0e-3;     // m
  double truncate_sd = 2.0;        // diameters kept within mean +- truncate_sd * SD
  double min_diameter() const { return mean_diameter - truncate_sd * sd_diameter; }
  double max_diameter() const { return mean_diameter + truncate_sd * sd_diameter; }
  // Expected sphere volume of the truncated distribution (m^3), by quadrature.
  double mean_volume() const;
};

struct CloudParams {
  SizeDistribution sizes;
  Vec3 lo, hi;                     // box every sphere must lie inside (m)
  double solid_volume = 0;         // total sphere volume to place (m^3)
  std::uint64_t seed = 1;          // with `stream`, selects the random sequence
  std::uint64_t stream = 0;        // e.g. the layer number: layers of one seed differ
  std::int64_t first_id = 1;       // ids first_id, first_id + 1, ... in placement order
  int attempts_per_sphere = 2000;  // random positions tried before the cloud is declared too dense
};

struct CloudSphere {
  std::int64_t id;
  Vec3 x;
  double r;
};

// The cloud, or an error message (a one-line reason and its fix) in `error` and an empty vector.
std::vector<CloudSphere> make_cloud(const CloudParams &p, std::string &error);

// A reproducible uniform double in [0, 1) and a standard normal from (seed, stream, counter).
double cloud_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);

}  // namespace fedem
