// Small deterministic particle sets for the DEM tests (generated on rank 0 only; DemSystem
// distributes them).
#pragma once
#include <mpi.h>

#include <random>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem::test {

// Spheres on a jittered cubic lattice filling `box` with spacing `h`, radii uniform in
// [rmin, rmax] (rmax < h/2 so nothing overlaps), random velocities up to `vmax` per component.
inline std::vector<ParticleInit> lattice(MPI_Comm comm, Box box, double h, double rmin, double rmax,
                                         double vmax, unsigned seed = 12345) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<ParticleInit> out;
  if (rank != 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::int64_t id = 1;
  const double jitter = 0.5 * h - rmax;
  for (double x = box.lo.x + 0.5 * h; x < box.hi.x - 0.5 * h + 1e-12; x += h)
    for (double y = box.lo.y + 0.5 * h; y < box.hi.y - 0.5 * h + 1e-12; y += h)
      for (double z = box.lo.z + 0.5 * h; z < box.hi.z - 0.5 * h + 1e-12; z += h) {
        ParticleInit p;
        p.gid = id++;
        p.r = rmin + (rmax - rmin) * u(rng);
        p.x = {x + jitter * (2 * u(rng) - 1), y + jitter * (2 * u(rng) - 1), z + jitter * (2 * u(rng) - 1)};
        p.v = {vmax * (2 * u(rng) - 1), vmax * (2 * u(rng) - 1), vmax * (2 * u(rng) - 1)};
        out.push_back(p);
      }
  return out;
}

inline std::vector<Wall> box_walls(Box b, bool top = false) {
  std::vector<Wall> w;
  auto add = [&](const char *name, Vec3 p, Vec3 n) {
    Wall x;
    x.name = name;
    x.point = p;
    x.normal = n;
    w.push_back(x);
  };
  add("x0", b.lo, {1, 0, 0});
  add("x1", b.hi, {-1, 0, 0});
  add("y0", b.lo, {0, 1, 0});
  add("y1", b.hi, {0, -1, 0});
  add("z0", b.lo, {0, 0, 1});
  if (top) add("z1", b.hi, {0, 0, -1});
  return w;
}

}  // namespace fedem::test
