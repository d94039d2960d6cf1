// Global reductions whose result does not depend on the number of ranks or on the order of the
// terms (needed so that a run's decisions are bitwise the same at any np).
#pragma once
#include <mpi.h>

#include <cmath>
#include <cstdint>

#include "mpi/exact_sum.hpp"

namespace fedem {

double global_max(MPI_Comm comm, double v);
double global_min(MPI_Comm comm, double v);
std::int64_t global_sum(MPI_Comm comm, std::int64_t v);

// Collective: s[k] = the sum of s[k] over the ranks (one MPI_Allreduce of 2n integer words: exact,
// the same bits however the terms were spread over the ranks).
void sum_over_ranks(MPI_Comm comm, ExactSum *s, int n);
// Collective: the exact global sum of one ExactSum, as a double.
inline double global_sum_value(MPI_Comm comm, ExactSum s) {
  sum_over_ranks(comm, &s, 1);
  return s.value();
}
// Collective: v[k] = the max of v[k] over the ranks (one MPI_Allreduce; NaN must not be passed).
void max_over_ranks(MPI_Comm comm, double *v, int n);

// Accumulates terms locally in fixed point against a scale agreed beforehand (`bound` is an upper
// bound of the sum of |terms| over all ranks). Exact, associative, so any order gives the same
// bits; finish() sums over ranks.
//
// A term that is not finite, or that would carry the sum beyond the bound, is never converted to
// an integer (that would be undefined behaviour): add() records it, and finish() throws a
// collective fedem::Error on every rank naming `what` (a NaN or infinite state has no sum).
class FixedPointSum {
 public:
  explicit FixedPointSum(double bound, const char *what = "a fixed-point sum");
  void add(double v) {
    const double s = v * scale_;
    // |s| <= 2^61 for any term within the bound; the test is false for NaN.
    if (!(std::fabs(s) <= 0x1p61)) {
      bad_ = true;
      return;
    }
    bad_ |= __builtin_add_overflow(acc_, static_cast<std::int64_t>(s + (v >= 0 ? 0.5 : -0.5)), &acc_);
  }
  // Collective. Throws a collective Error if any rank met a bad term.
  double finish(MPI_Comm comm) const;

 private:
  double scale_;
  const char *what_;
  std::int64_t acc_ = 0;
  bool bad_ = false;
};

}  // namespace fedem
