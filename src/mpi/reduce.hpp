// Global reductions whose result does not depend on the number of ranks or on the order of the
// terms (needed so that a run's decisions are bitwise the same at any np).
#pragma once
#include <mpi.h>

#include <cstdint>

namespace fedem {

double global_max(MPI_Comm comm, double v);
double global_min(MPI_Comm comm, double v);
std::int64_t global_sum(MPI_Comm comm, std::int64_t v);

// Accumulates terms locally in fixed point against a scale agreed beforehand (`bound` is an upper
// bound of the sum of |terms| over all ranks). Exact, associative, so any order gives the same
// bits; finish() sums over ranks.
class FixedPointSum {
 public:
  explicit FixedPointSum(double bound);
  void add(double v) { acc_ += static_cast<std::int64_t>(v * scale_ + (v >= 0 ? 0.5 : -0.5)); }
  double finish(MPI_Comm comm) const;

 private:
  double scale_;
  std::int64_t acc_ = 0;
};

}  // namespace fedem
