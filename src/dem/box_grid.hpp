// A regular grid of equal axis-aligned boxes tiling a region: the measurement boxes of the
// Love-Weber stress and the porosity (docs/model.md section 4). Box (i, j, k) spans
// [lo + (i, j, k) * size, lo + (i + 1, j + 1, k + 1) * size]; boxes are numbered with x fastest,
// then y, then z.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "dem/dem_system.hpp"

namespace fedem {

struct BoxGrid {
  Vec3 lo;               // corner of box (0, 0, 0), m
  Vec3 size;             // edges of one box, m
  int n[3] = {0, 0, 0};  // boxes along x, y, z

  std::size_t count() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i; }
  void cell(std::size_t index, int &i, int &j, int &k) const {
    i = static_cast<int>(index % n[0]);
    j = static_cast<int>(index / n[0] % n[1]);
    k = static_cast<int>(index / (static_cast<std::size_t>(n[0]) * n[1]));
  }
  double volume() const { return size.x * size.y * size.z; }  // of one box, m^3
  Box box(std::size_t index) const {
    int i, j, k;
    cell(index, i, j, k);
    // Both faces from their index, so that neighbours share a face to the bit.
    return {{lo.x + i * size.x, lo.y + j * size.y, lo.z + k * size.z},
            {lo.x + (i + 1) * size.x, lo.y + (j + 1) * size.y, lo.z + (k + 1) * size.z}};
  }
  Vec3 centre(std::size_t index) const {
    const Box b = box(index);
    return 0.5 * (b.lo + b.hi);
  }
  // The boxes along `axis` that [a, b] (a <= b, m) may overlap, clamped to the grid: [first,
  // last], widened by one box where a or b lies within round-off of a face (the caller tests
  // against the boxes' faces); false if none.
  bool span(int axis, double a, double b, int &first, int &last) const {
    const double o = axis == 0 ? lo.x : axis == 1 ? lo.y : lo.z;
    const double s = axis == 0 ? size.x : axis == 1 ? size.y : size.z;
    const double fa = std::floor((a - o) / s - 1e-9), fb = std::floor((b - o) / s + 1e-9);
    if (fb < 0 || fa >= n[axis]) return false;
    first = static_cast<int>(std::max(fa, 0.0));
    last = static_cast<int>(std::min(fb, static_cast<double>(n[axis] - 1)));
    return true;
  }
};

// The grid of boxes of edges `size` tiling `region`. Returns "" or what is wrong: a box edge that
// is not positive, or that does not divide the region's extent into whole boxes (within 1e-9 of
// the extent: region and box sizes are typed in millimetres).
inline std::string make_box_grid(const Box &region, Vec3 size, BoxGrid &out) {
  const double extent[3] = {region.hi.x - region.lo.x, region.hi.y - region.lo.y, region.hi.z - region.lo.z};
  const double edge[3] = {size.x, size.y, size.z};
  const char *axis = "xyz";
  out = BoxGrid{};
  out.lo = region.lo;
  out.size = size;
  for (int a = 0; a < 3; ++a) {
    if (!(extent[a] > 0)) return std::string("the region is empty along ") + axis[a];
    if (!(edge[a] > 0)) return std::string("the box edge along ") + axis[a] + " must be > 0";
    const double q = extent[a] / edge[a];
    const double whole = std::round(q);
    if (whole < 1 || std::fabs(whole * edge[a] - extent[a]) > 1e-9 * extent[a]) {
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    "the box edge %.9g m does not divide the %.9g m along %c into whole boxes", edge[a],
                    extent[a], axis[a]);
      return msg;
    }
    out.n[a] = static_cast<int>(whole);
  }
  return "";
}

inline bool inside_half_open(const Box &b, Vec3 p) {
  return p.x >= b.lo.x && p.x < b.hi.x && p.y >= b.lo.y && p.y < b.hi.y && p.z >= b.lo.z && p.z < b.hi.z;
}

}  // namespace fedem
