#include "dem/box_porosity.hpp"

#include <cmath>

#include "dem/sphere_box_volume.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

PorositySums::PorositySums(const BoxGrid &grid) : solid(grid.count()), particles(grid.count(), 0) {
  // A box holds about 2^20 units: far inside ExactSum's range, resolution 2^-80 of a box.
  unit_exponent = 20 - std::ilogb(grid.volume());
}

void add_sphere(const BoxGrid &grid, Vec3 c, double r, PorositySums &s) {
  int first[3], last[3];
  const double pc[3] = {c.x, c.y, c.z};
  for (int k = 0; k < 3; ++k)
    if (!grid.span(k, pc[k] - r, pc[k] + r, first[k], last[k])) return;
  for (int z = first[2]; z <= last[2]; ++z)
    for (int y = first[1]; y <= last[1]; ++y)
      for (int x = first[0]; x <= last[0]; ++x) {
        const std::size_t box = grid.index(x, y, z);
        const double v = sphere_box_volume(c, r, grid.box(box));
        if (v <= 0.0) continue;
        s.solid[box].add(std::ldexp(v, s.unit_exponent));  // exact scaling
        ++s.particles[box];
      }
}

std::vector<BoxPorosity> box_porosity_from_sums(const BoxGrid &grid, const PorositySums &s) {
  std::vector<BoxPorosity> out(grid.count());
  const double vbox = grid.volume();
  for (std::size_t b = 0; b < out.size(); ++b) {
    out[b].solid_volume = std::ldexp(s.solid[b].value(), -s.unit_exponent);
    out[b].porosity = 1.0 - out[b].solid_volume / vbox;
    out[b].particles = s.particles[b];
  }
  return out;
}

std::vector<BoxPorosity> box_porosity(MPI_Comm comm, const BoxGrid &grid, const Vec3 *x, const double *r,
                                      std::size_t n) {
  PorositySums s(grid);
  for (std::size_t i = 0; i < n; ++i) add_sphere(grid, x[i], r[i], s);
  sum_over_ranks(comm, s.solid.data(), static_cast<int>(s.solid.size()));
  MPI_Allreduce(MPI_IN_PLACE, s.particles.data(), static_cast<int>(s.particles.size()), MPI_INT64_T, MPI_SUM,
                comm);
  return box_porosity_from_sums(grid, s);
}

}  // namespace fedem
