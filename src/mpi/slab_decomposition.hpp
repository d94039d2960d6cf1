// Slab decomposition of space along x.
//
// Ownership rule: rank k owns the points with bounds[k] <= x < bounds[k+1]; the first slab
// extends to -infinity and the last to +infinity, so every point has exactly one owner.
// Every slab is at least `min_width` wide (the ghost width of the caller), so that ghosts only
// ever come from the two neighbouring slabs; a configuration that cannot satisfy this (too many
// ranks for the domain) is a collective error naming the largest usable rank count.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <vector>

namespace fedem {

class SlabDecomposition {
 public:
  SlabDecomposition(MPI_Comm comm, double xlo, double xhi, double min_width);

  int owner(double x) const;
  double lo() const { return bounds_[rank_]; }
  double hi() const { return bounds_[rank_ + 1]; }
  const std::vector<double> &bounds() const { return bounds_; }
  int left() const { return rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL; }
  int right() const { return rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  double min_width() const { return min_width_; }
  double domain_lo() const { return xlo_; }
  double domain_hi() const { return xhi_; }

  // Moves the boundaries so that every slab carries about the same weight. `weights` is this
  // rank's share of a histogram of `weights.size()` equal bins over [domain_lo, domain_hi]; it is
  // summed over ranks (integers: the result is the same at any rank count). Returns the ratio
  // max/mean of the slab weights before balancing.
  double balance(const std::vector<std::int64_t> &weights);
  // Ratio max/mean of the slab weights that `weights` (same meaning as above) implies now.
  double imbalance(const std::vector<std::int64_t> &weights) const;

  void set_bounds(const std::vector<double> &bounds);

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  double xlo_, xhi_, min_width_;
  std::vector<double> bounds_;
};

}  // namespace fedem
