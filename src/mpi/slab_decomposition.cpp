#include "mpi/slab_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mpi/error.hpp"

namespace fedem {

SlabDecomposition::SlabDecomposition(MPI_Comm comm, double xlo, double xhi, double min_width)
    : comm_(comm), xlo_(xlo), xhi_(xhi), min_width_(min_width) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  if (!(xhi > xlo)) throw Error("slab decomposition: empty domain along x", true);
  const double width = (xhi - xlo) / size_;
  if (size_ > 1 && width < min_width) {
    const int usable = std::max(1, static_cast<int>(std::floor((xhi - xlo) / min_width)));
    throw Error("too many ranks: " + std::to_string(size_) + " slabs of " + std::to_string(width) +
                    " m along x are thinner than the ghost width " + std::to_string(min_width) +
                    " m; run with at most " + std::to_string(usable) + " ranks",
                true);
  }
  bounds_.resize(size_ + 1);
  for (int k = 0; k <= size_; ++k) bounds_[k] = xlo + width * k;
  bounds_.front() = -std::numeric_limits<double>::infinity();
  bounds_.back() = std::numeric_limits<double>::infinity();
}

int SlabDecomposition::owner(double x) const {
  // upper_bound over the interior bounds: the number of interior bounds <= x is the owner.
  auto it = std::upper_bound(bounds_.begin() + 1, bounds_.end() - 1, x);
  return static_cast<int>(it - (bounds_.begin() + 1));
}

void SlabDecomposition::set_bounds(const std::vector<double> &bounds) {
  bounds_ = bounds;
  bounds_.front() = -std::numeric_limits<double>::infinity();
  bounds_.back() = std::numeric_limits<double>::infinity();
}

static std::vector<std::int64_t> summed(MPI_Comm comm, const std::vector<std::int64_t> &w) {
  std::vector<std::int64_t> g(w.size(), 0);
  MPI_Allreduce(w.data(), g.data(), static_cast<int>(w.size()), MPI_INT64_T, MPI_SUM, comm);
  return g;
}

double SlabDecomposition::imbalance(const std::vector<std::int64_t> &weights) const {
  const auto g = summed(comm_, weights);
  const double h = (xhi_ - xlo_) / g.size();
  std::vector<double> per_slab(size_, 0.0);
  double total = 0;
  for (size_t b = 0; b < g.size(); ++b) {
    per_slab[owner(xlo_ + (b + 0.5) * h)] += g[b];
    total += g[b];
  }
  if (total <= 0) return 1.0;
  return *std::max_element(per_slab.begin(), per_slab.end()) / (total / size_);
}

double SlabDecomposition::balance(const std::vector<std::int64_t> &weights) {
  const double before = imbalance(weights);
  if (size_ == 1) return before;
  const auto g = summed(comm_, weights);
  const size_t nb = g.size();
  const double h = (xhi_ - xlo_) / nb;
  double total = 0;
  for (auto v : g) total += static_cast<double>(v);
  if (total <= 0) return before;
  std::vector<double> nb_bounds(size_ + 1);
  nb_bounds[0] = xlo_;
  nb_bounds[size_] = xhi_;
  // Walk the cumulative weight; place boundary k where it reaches k/size of the total
  // (interpolated inside the bin), then enforce the minimum width from both ends.
  double cum = 0;
  size_t b = 0;
  for (int k = 1; k < size_; ++k) {
    const double target = total * k / size_;
    while (b < nb && cum + g[b] < target) cum += g[b++];
    const double frac = (b < nb && g[b] > 0) ? (target - cum) / g[b] : 0.0;
    nb_bounds[k] = xlo_ + (b + std::min(1.0, std::max(0.0, frac))) * h;
  }
  for (int k = 1; k < size_; ++k) nb_bounds[k] = std::max(nb_bounds[k], nb_bounds[k - 1] + min_width_);
  for (int k = size_ - 1; k >= 1; --k) nb_bounds[k] = std::min(nb_bounds[k], nb_bounds[k + 1] - min_width_);
  set_bounds(nb_bounds);
  return before;
}

}  // namespace fedem
