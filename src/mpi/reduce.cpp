#include "mpi/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mpi/error.hpp"

namespace fedem {

double global_max(MPI_Comm comm, double v) {
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, comm);
  return r;
}

double global_min(MPI_Comm comm, double v) {
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, comm);
  return r;
}

std::int64_t global_sum(MPI_Comm comm, std::int64_t v) {
  std::int64_t r = v;
  MPI_Allreduce(&v, &r, 1, MPI_INT64_T, MPI_SUM, comm);
  return r;
}

void sum_over_ranks(MPI_Comm comm, ExactSum *s, int n) {
  // Unsigned words: the sum of the hi words wraps modulo 2^64 (defined, unlike signed overflow)
  // and comes back to the exact total when it is in range; the lo words, normalised below 2^40
  // on every rank, cannot overflow. Then each sum carries its lo into hi again.
  for (int k = 0; k < n; ++k) s[k].normalize();
  MPI_Allreduce(MPI_IN_PLACE, reinterpret_cast<std::uint64_t *>(s), 2 * n, MPI_UINT64_T, MPI_SUM, comm);
  for (int k = 0; k < n; ++k) s[k].normalize();
}

void max_over_ranks(MPI_Comm comm, double *v, int n) {
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, comm);
}

FixedPointSum::FixedPointSum(double bound, const char *what) : what_(what) {
  // 2^61 leaves head room for rounding of every term.
  int e = 0;
  bad_ = !std::isfinite(bound);
  std::frexp(bad_ ? 1.0 : std::max(bound, 1e-300), &e);  // bound < 2^e
  scale_ = std::ldexp(1.0, 61 - e);
}

double FixedPointSum::finish(MPI_Comm comm) const {
  // [sum, ranks with a bad term]: one reduction. Every |partial| is below 2^61 + n/2 and the
  // total below the bound's 2^61, so the sum cannot overflow when no rank saw a bad term.
  std::int64_t local[2] = {acc_, bad_ ? 1 : 0}, total[2] = {0, 0};
  MPI_Allreduce(local, total, 2, MPI_INT64_T, MPI_SUM, comm);
  if (total[1] > 0)
    throw Error(std::string(what_) + ": a term on " + std::to_string(total[1]) +
                    " rank(s) is not finite (NaN or infinite) or beyond the sum's bound: the state it sums "
                    "has diverged (a time step too large for the stiffness?)",
                true);
  return static_cast<double>(total[0]) / scale_;
}

}  // namespace fedem
