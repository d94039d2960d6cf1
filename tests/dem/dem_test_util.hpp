// Small deterministic particle sets for the DEM tests (generated on rank 0 only; DemSystem
// distributes them).
#pragma once
#include <mpi.h>

#include <random>
#include <unordered_map>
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

// Random sequential addition: up to `n` non-overlapping spheres at random places in `box`, radii
// from a normal distribution truncated to [rmin, rmax] (a mixed-size, several-per-cell packing
// like the footing sand). Overlap checks use a cell hash, so the cost is O(n).
inline std::vector<ParticleInit> random_packing(MPI_Comm comm, Box box, int n, double rmean, double rsd,
                                                double rmin, double rmax, unsigned seed = 777) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<ParticleInit> out;
  if (rank != 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(rmean, rsd);
  const double h = 2 * rmax;
  std::unordered_map<long long, std::vector<int>> cells;
  auto key = [&](int a, int b, int c) { return (static_cast<long long>(a) * 4096 + b) * 4096 + c; };
  for (int attempt = 0; attempt < 50 * n && static_cast<int>(out.size()) < n; ++attempt) {
    double r = gauss(rng);
    if (r < rmin || r > rmax) continue;
    const Vec3 x{box.lo.x + r + (box.hi.x - box.lo.x - 2 * r) * u(rng),
                 box.lo.y + r + (box.hi.y - box.lo.y - 2 * r) * u(rng),
                 box.lo.z + r + (box.hi.z - box.lo.z - 2 * r) * u(rng)};
    const int cx = static_cast<int>((x.x - box.lo.x) / h), cy = static_cast<int>((x.y - box.lo.y) / h),
              cz = static_cast<int>((x.z - box.lo.z) / h);
    bool free = true;
    for (int dx = -1; dx <= 1 && free; ++dx)
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dz = -1; dz <= 1 && free; ++dz) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (int j : it->second)
            if (norm(out[j].x - x) < out[j].r + r) free = false;
        }
    if (!free) continue;
    ParticleInit p;
    p.gid = static_cast<std::int64_t>(out.size()) * 3 + 11;  // ids need not be dense
    p.r = r;
    p.x = x;
    cells[key(cx, cy, cz)].push_back(static_cast<int>(out.size()));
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
