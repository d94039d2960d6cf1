// Exact sums of doubles, independent of the order of the terms and of how they are split over
// ranks: every term is rounded (towards -infinity) to a multiple of 2^-60 and accumulated as a
// 128-bit fixed-point number held in two int64 words,
//   value = hi * 2^-20 + lo * 2^-60,   lo in [0, 2^40) after normalize(),
// each term adding floor(x 2^20) to hi and its 40-bit remainder to lo, whose carry goes into hi
// at once (add() normalises: any number of terms). The words of several partial sums add with
// plain integer sums (MPI_Allreduce with MPI_SUM, or SfWordSum over a PetscSF) and the result is
// the same bits however the terms were grouped: P normalised lo words sum below P 2^40 (no
// overflow below 2^23 ranks or leaves), and sum_over_ranks (mpi/reduce.hpp) normalises after.
//
// Range: the total must lie in [-2^43, 2^43) (+-8.8e12 in the caller's unit); each term within
// +-kMaxTerm. Partial sums may leave the range: hi is added modulo 2^64 (unsigned arithmetic,
// never signed overflow), so any grouping comes back to the exact total when that total is in
// range. Resolution 2^-60 = 8.7e-19.
//
// A term that is not finite or beyond kMaxTerm is not added (casting it to an integer would be
// undefined): callers test exact_sum_accepts() and report it (FeModel, Coupling do).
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
  static constexpr int kLoBits = 40;
  static constexpr std::int64_t kLoMask = (std::int64_t{1} << kLoBits) - 1;

  void add(double x) {
    if (!(std::fabs(x) <= kMaxTerm)) return;  // NaN fails too: see the header comment
    const double s = x * 0x1p20;              // exact: a power of two; |s| < 2^62
    const double h = std::floor(s);
    // s - h in [0, 1) exactly, so the remainder is below 2^40 and l below 2^41.
    const std::int64_t l = lo + static_cast<std::int64_t>((s - h) * 0x1p40);
    hi = wrapping_add(hi, static_cast<std::int64_t>(h) + (l >> kLoBits));
    lo = l & kLoMask;
  }
  void add(const ExactSum &o) {
    hi = wrapping_add(hi, o.hi);
    lo += o.lo;
    normalize();
  }
  // Carries lo's bits above 2^40 into hi (after an integer reduction of several sums' words).
  void normalize() {
    hi = wrapping_add(hi, lo >> kLoBits);  // arithmetic shift: floor(lo / 2^40)
    lo &= kLoMask;
  }
  // The sum, correctly rounded to a double (lo need not be normalised).
  double value() const {
    const __int128 total = static_cast<__int128>(hi) * (static_cast<__int128>(1) << kLoBits) + lo;
    return static_cast<double>(total) * 0x1p-60;
  }
  // a + b modulo 2^64 (unsigned arithmetic is defined to wrap; signed overflow is not).
  static std::int64_t wrapping_add(std::int64_t a, std::int64_t b) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
  }
};

static_assert(sizeof(ExactSum) == 2 * sizeof(std::int64_t), "ExactSum is reduced as two int64");

// Whether x can be added (finite and within range).
inline bool exact_sum_accepts(double x) {
  return std::fabs(x) <= ExactSum::kMaxTerm;  // false for NaN
}

}  // namespace fedem
