#include "coupling/facet_grid.hpp"

#include <algorithm>
#include <cmath>

#include "mpi/error.hpp"

namespace fedem {

namespace {

void facet_box(const Triangle &t, double margin, Vec3 &lo, Vec3 &hi) {
  lo = {std::min({t.a.x, t.b.x, t.c.x}) - margin, std::min({t.a.y, t.b.y, t.c.y}) - margin,
        std::min({t.a.z, t.b.z, t.c.z}) - margin};
  hi = {std::max({t.a.x, t.b.x, t.c.x}) + margin, std::max({t.a.y, t.b.y, t.c.y}) + margin,
        std::max({t.a.z, t.b.z, t.c.z}) + margin};
}

}  // namespace

void FacetGrid::build(const InterfaceFacets &facets, double margin, double cell) {
  if (!(cell > 0) || !(margin >= 0)) throw Error("FacetGrid: the cell edge must be > 0 and the margin >= 0");
  start_.clear();
  items_.clear();
  n_[0] = n_[1] = n_[2] = 0;
  const std::size_t nf = facets.num_facets();
  if (nf == 0) return;
  Vec3 hi;
  facets.bounds(lo_, hi);
  lo_ = lo_ - Vec3{margin, margin, margin};
  hi = hi + Vec3{margin, margin, margin};
  const double extent[3] = {hi.x - lo_.x, hi.y - lo_.y, hi.z - lo_.z};
  const double max_cells = 8.0 * static_cast<double>(nf) + 4096.0;
  cell_ = cell;
  for (;;) {
    double total = 1;
    for (int d = 0; d < 3; ++d) {
      n_[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent[d] / cell_)));
      total *= static_cast<double>(n_[d]);
    }
    if (total <= max_cells) break;
    cell_ *= 1.26;  // about 2^(1/3): halves the cell count per round
  }
  inv_cell_ = 1.0 / cell_;
  const std::size_t ncell = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
  start_.assign(ncell + 1, 0);
  auto range = [&](std::size_t f, std::int64_t lo_i[3], std::int64_t hi_i[3]) {
    Vec3 blo, bhi;
    facet_box(facets.triangle(f), margin, blo, bhi);
    const double l[3] = {blo.x - lo_.x, blo.y - lo_.y, blo.z - lo_.z};
    const double h[3] = {bhi.x - lo_.x, bhi.y - lo_.y, bhi.z - lo_.z};
    for (int d = 0; d < 3; ++d) {
      lo_i[d] =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(l[d] * inv_cell_)), 0, n_[d] - 1);
      hi_i[d] =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(h[d] * inv_cell_)), 0, n_[d] - 1);
    }
  };
  auto for_cells = [&](std::size_t f, auto &&visit) {
    std::int64_t a[3], b[3];
    range(f, a, b);
    for (std::int64_t k = a[2]; k <= b[2]; ++k)
      for (std::int64_t j = a[1]; j <= b[1]; ++j)
        for (std::int64_t i = a[0]; i <= b[0]; ++i)
          visit(static_cast<std::size_t>((k * n_[1] + j) * n_[0] + i));
  };
  for (std::size_t f = 0; f < nf; ++f) for_cells(f, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[ncell]);
  std::vector<std::uint64_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
    for_cells(f, [&](std::size_t c) { items_[fill[c]++] = static_cast<std::uint32_t>(f); });
}

bool FacetGrid::cell_of(Vec3 x, std::int64_t &c) const {
  if (start_.empty()) return false;
  const double r[3] = {(x.x - lo_.x) * inv_cell_, (x.y - lo_.y) * inv_cell_, (x.z - lo_.z) * inv_cell_};
  std::int64_t i[3];
  for (int d = 0; d < 3; ++d) {
    if (!(r[d] >= 0) || r[d] >= static_cast<double>(n_[d])) return false;
    i[d] = static_cast<std::int64_t>(r[d]);
  }
  c = (i[2] * n_[1] + i[1]) * n_[0] + i[0];
  return true;
}

FacetGrid::Range FacetGrid::candidates(Vec3 x) const {
  std::int64_t c = 0;
  if (!cell_of(x, c)) return {nullptr, nullptr};
  const std::uint32_t *base = items_.data();
  return {base + start_[c], base + start_[c + 1]};
}

}  // namespace fedem
