#include "mpi/reduce.hpp"

#include <algorithm>
#include <cmath>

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
  MPI_Allreduce(MPI_IN_PLACE, reinterpret_cast<std::int64_t *>(s), 2 * n, MPI_INT64_T, MPI_SUM, comm);
}

void max_over_ranks(MPI_Comm comm, double *v, int n) {
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, comm);
}

FixedPointSum::FixedPointSum(double bound) {
  // 2^61 leaves head room for rounding of every term.
  int e = 0;
  std::frexp(std::max(bound, 1e-300), &e);  // bound < 2^e
  scale_ = std::ldexp(1.0, 61 - e);
}

double FixedPointSum::finish(MPI_Comm comm) const {
  std::int64_t total = acc_;
  MPI_Allreduce(&acc_, &total, 1, MPI_INT64_T, MPI_SUM, comm);
  return static_cast<double>(total) / scale_;
}

}  // namespace fedem
