// Candidate search for particle-facet contacts: facets binned into a uniform cell grid by their
// bounding boxes grown by a margin (the largest particle radius plus the neighbour skin, m). A
// particle's candidates are the facets binned in the one cell holding its centre: every facet
// closer than `margin` to the centre is among them (its grown box contains the centre). Building is
// O(facets * cells per facet) with a counting sort into flat arrays (no per-cell containers);
// a query is O(candidates). With the cell edge about the facet size, a facet covers a few cells and
// a cell holds a few facets, so candidates per particle stay O(1) and the whole search is O(N + M),
// never O(N * M).
#pragma once
#include <cstdint>
#include <vector>

#include "coupling/interface_facets.hpp"

namespace fedem {

class FacetGrid {
 public:
  // margin and cell in m (cell > 0). The cell edge is enlarged if the grid would otherwise have
  // more than 8 cells per facet plus 4096, so memory stays O(facets) whatever the caller asks.
  void build(const InterfaceFacets &facets, double margin, double cell);

  // Facets whose grown boxes may contain x: [begin, end) of local facet indices, each once,
  // ascending. Empty outside the grid.
  struct Range {
    const std::uint32_t *begin_, *end_;
    const std::uint32_t *begin() const { return begin_; }
    const std::uint32_t *end() const { return end_; }
    std::size_t size() const { return static_cast<std::size_t>(end_ - begin_); }
  };
  Range candidates(Vec3 x) const;

  double cell() const { return cell_; }
  std::size_t num_cells() const { return start_.empty() ? 0 : start_.size() - 1; }
  std::size_t num_entries() const { return items_.size(); }

 private:
  bool cell_of(Vec3 x, std::int64_t &c) const;

  Vec3 lo_;
  double cell_ = 0, inv_cell_ = 0;
  std::int64_t n_[3] = {0, 0, 0};
  std::vector<std::uint64_t> start_;  // CSR offsets, one per cell plus one
  std::vector<std::uint32_t> items_;
};

}  // namespace fedem
