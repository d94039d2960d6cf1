// Exact sums of doubles, independent of the order of the terms and of how they are split over
// ranks: every term is rounded (towards -infinity) to a multiple of 2^-60 and accumulated as a
// 128-bit fixed-point number held in two int64 words,
//   value = hi * 2^-20 + lo * 2^-60,   each term adding floor(x 2^20) to hi and its 40-bit
//   remainder to lo,
// so that the words of several partial sums add with plain integer MPI_SUM (MPI_Allreduce or a
// PetscSF reduction on MPI_INT64_T) and the result is the same bits however the terms were
// grouped. Range |sum| < 2^42 (4.4e12) in the caller's unit; resolution 8.7e-19; at most 2^23
// terms per lo word before it could overflow (checked in debug builds only by the range of hi).
//
// Used where a sum decides a run's path or feeds the state (nodal forces from interface facets,
// FE assembly), so that results are bitwise the same at any rank count.
#pragma once
#include <cmath>
#include <cstdint>

namespace fedem {

struct ExactSum {
  std::int64_t hi = 0, lo = 0;

  // The largest |term| accepted (terms beyond it, or not finite, are the caller's error).
  static constexpr double kMaxTerm = 4.0e12;

  void add(double x) {
    const double s = x * 0x1p20;  // exact: a power of two
    const double h = std::floor(s);
    hi += static_cast<std::int64_t>(h);
    lo += static_cast<std::int64_t>((s - h) * 0x1p40);  // s - h in [0, 1) exactly
  }
  void add(const ExactSum &o) {
    hi += o.hi;
    lo += o.lo;
  }
  // The sum, correctly rounded to a double.
  double value() const {
    const __int128 total = static_cast<__int128>(hi) * (static_cast<__int128>(1) << 40) + lo;
    return static_cast<double>(total) * 0x1p-60;
  }
};

static_assert(sizeof(ExactSum) == 2 * sizeof(std::int64_t), "ExactSum is reduced as two int64");

// Whether x can be added (finite and within range).
inline bool exact_sum_accepts(double x) {
  return std::fabs(x) <= ExactSum::kMaxTerm;  // false for NaN
}

}  // namespace fedem
