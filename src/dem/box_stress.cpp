#include "dem/box_stress.hpp"

#include <algorithm>
#include <utility>

#include "mpi/reduce.hpp"

namespace fedem {

double segment_fraction_in_box(Vec3 a, Vec3 b, const Box &box) {
  const double p[3] = {a.x, a.y, a.z}, d[3] = {b.x - a.x, b.y - a.y, b.z - a.z};
  const double lo[3] = {box.lo.x, box.lo.y, box.lo.z}, hi[3] = {box.hi.x, box.hi.y, box.hi.z};
  double t0 = 0.0, t1 = 1.0;  // Liang-Barsky clipping
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < lo[k] || p[k] >= hi[k]) return 0.0;
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return 0.0;
  }
  return t1 - t0;
}

void add_bar(const BoxGrid &grid, Vec3 a, Vec3 b, Vec3 f, StressSums &s) {
  int first[3], last[3];
  const double pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z};
  for (int k = 0; k < 3; ++k)
    if (!grid.span(k, std::min(pa[k], pb[k]), std::max(pa[k], pb[k]), first[k], last[k])) return;
  const Vec3 l = b - a;
  const double li[3] = {l.x, l.y, l.z}, fj[3] = {f.x, f.y, f.z};
  for (int z = first[2]; z <= last[2]; ++z)
    for (int y = first[1]; y <= last[1]; ++y)
      for (int x = first[0]; x <= last[0]; ++x) {
        const std::size_t box = grid.index(x, y, z);
        const double w = segment_fraction_in_box(a, b, grid.box(box));
        if (w <= 0.0) continue;
        ExactSum *out = &s.lf[9 * box];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) out[3 * i + j].add((w * li[i]) * fj[j]);
        ++s.contacts[box];
      }
}

StressSums stress_sums(const BoxGrid &grid, const ContactSet &c) {
  StressSums s(grid.count());
  for (const PairContact &p : c.pairs) add_bar(grid, p.xa, p.xb, p.force_on_b(), s);
  for (const BoundaryContact &b : c.boundary) add_bar(grid, b.point, b.centre, b.force, s);
  return s;
}

std::vector<BoxStress> box_stress_from_sums(const BoxGrid &grid, const StressSums &s) {
  std::vector<BoxStress> out(grid.count());
  const double inv_v = 1.0 / grid.volume();
  for (std::size_t b = 0; b < out.size(); ++b) {
    out[b].contacts = s.contacts[b];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[b].sigma[i][j] = s.lf[9 * b + 3 * i + j].value() * inv_v;
  }
  return out;
}

std::vector<BoxStress> reduce_box_stress(MPI_Comm comm, const BoxGrid &grid, StressSums s) {
  sum_over_ranks(comm, s.lf.data(), static_cast<int>(s.lf.size()));
  MPI_Allreduce(MPI_IN_PLACE, s.contacts.data(), static_cast<int>(s.contacts.size()), MPI_INT64_T, MPI_SUM,
                comm);
  return box_stress_from_sums(grid, s);
}

}  // namespace fedem
