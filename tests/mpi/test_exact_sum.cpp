// ExactSum (mpi/exact_sum.hpp): the same words for the same terms in any order and however they are
// split over the ranks (integer MPI_SUM of the words); value() against exact and long-double
// references; negative terms, zero, sub-resolution terms, the range, 10^8 terms (the carry of lo
// into hi) and reductions whose partial sums overflow on the way.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "mpi/exact_sum.hpp"
#include "mpi/reduce.hpp"

using fedem::ExactSum;

namespace {

ExactSum sum_in_order(const std::vector<double> &x, const std::vector<std::size_t> &order) {
  ExactSum s;
  for (std::size_t k : order) s.add(x[k]);
  return s;
}

std::vector<std::size_t> shuffled(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Compensated sum in long double (64-bit significand), Kahan's summation in the Babuska-Neumaier
// form: the compensation survives a term larger than the running sum (plain Kahan loses it when the
// last term cancels the others, which is the case below), error about 2^-63 |sum| + n 2^-128 sum |x|.
long double kahan(const std::vector<double> &x) {
  long double s = 0, c = 0;
  for (double v : x) {
    const long double t = s + v;
    c += std::fabs(s) >= std::fabs(static_cast<long double>(v)) ? (s - t) + v : (v - t) + s;
    s = t;
  }
  return s + c;
}

// Terms of order 1 with every magnitude from 2^-7 to 2^7, of both signs: each is a multiple of
// 2^-60 (a double of at least 2^-7 has no bits below 2^-60), so ExactSum holds them exactly.
std::vector<double> order_one_terms(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mantissa(1, 2);
  std::vector<double> x(n);
  for (double &v : x) v = std::ldexp(mantissa(rng), static_cast<int>(rng() % 15) - 7) * (rng() % 2 ? 1 : -1);
  return x;
}

}  // namespace

TEST(ExactSum, AnyOrderGivesTheSameWords) {
  const std::vector<double> x = order_one_terms(100000, 1);
  const ExactSum ref = sum_in_order(x, shuffled(x.size(), 0));
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const ExactSum s = sum_in_order(x, shuffled(x.size(), seed));
    EXPECT_EQ(s.hi, ref.hi);
    EXPECT_EQ(s.lo, ref.lo);
    EXPECT_TRUE(same_bits(s.value(), ref.value()));
  }
  // Partial sums added together (any grouping) give the same words too.
  ExactSum a, b;
  for (std::size_t k = 0; k < x.size(); ++k) (k % 3 ? a : b).add(x[k]);
  b.add(a);
  EXPECT_EQ(b.hi, ref.hi);
  EXPECT_EQ(b.lo, ref.lo);
  // Terms that are not multiples of 2^-60 (every size down to 1e-25) are rounded down term by term,
  // which does not depend on the order either.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> y(20000);
  for (double &v : y) v = u(rng) * std::pow(10.0, -static_cast<double>(rng() % 25));
  const ExactSum ry = sum_in_order(y, shuffled(y.size(), 1));
  const ExactSum sy = sum_in_order(y, shuffled(y.size(), 2));
  EXPECT_EQ(sy.hi, ry.hi);
  EXPECT_EQ(sy.lo, ry.lo);
}

TEST(ExactSum, SplitOverRanksGivesTheSameWords) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::vector<double> x = order_one_terms(50000, 2);
  const ExactSum serial = sum_in_order(x, shuffled(x.size(), 3));
  // This rank's share (every size-th term, and a block of contiguous ones), in its own order.
  std::vector<std::size_t> mine;
  for (std::size_t k : shuffled(x.size(), 100 + rank))
    if (static_cast<int>(k % size) == rank) mine.push_back(k);
  ExactSum part = sum_in_order(x, mine);
  ExactSum total;
  MPI_Allreduce(&part.hi, &total.hi, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(&part.lo, &total.lo, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  total.normalize();  // the lo words of several ranks add up beyond 2^40
  EXPECT_EQ(total.hi, serial.hi);
  EXPECT_EQ(total.lo, serial.lo);
  EXPECT_TRUE(same_bits(total.value(), serial.value()));
  // The two words reduced at once, as one array of int64 (how the FE module reduces them).
  ExactSum both = part;
  MPI_Allreduce(MPI_IN_PLACE, &both, 2, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  both.normalize();
  EXPECT_EQ(both.hi, serial.hi);
  EXPECT_EQ(both.lo, serial.lo);
  // And through sum_over_ranks, which normalises itself.
  ExactSum reduced = part;
  fedem::sum_over_ranks(MPI_COMM_WORLD, &reduced, 1);
  EXPECT_EQ(reduced.hi, serial.hi);
  EXPECT_EQ(reduced.lo, serial.lo);
}

TEST(ExactSum, ValueMatchesExactAndLongDoubleReferences) {
  // Exact: order-1 terms are multiples of 2^-60, so their sum in 128-bit integers is the truth,
  // and value() is it correctly rounded.
  const std::vector<double> x = order_one_terms(100000, 4);
  __int128 exact = 0;
  for (double v : x) exact += static_cast<__int128>(std::ldexp(v, 60));  // exact: an integer below 2^68
  const ExactSum s = sum_in_order(x, shuffled(x.size(), 5));
  EXPECT_TRUE(static_cast<__int128>(s.hi) * (static_cast<__int128>(1) << 40) + s.lo == exact);
  EXPECT_TRUE(same_bits(s.value(), static_cast<double>(exact) * 0x1p-60));
  // The compensated long-double sum: within the double rounding of the result.
  const long double ref = kahan(x);
  EXPECT_LE(std::fabs(static_cast<long double>(s.value()) - ref),
            std::ldexp(std::fabs(static_cast<double>(ref)), -53) + 1e-18L);
  // A sum that cancels to almost nothing (the last term undoes the others to within a double's
  // rounding): there the absolute error is what counts, and it is below 1e-18.
  std::vector<double> c = x;
  c.push_back(-static_cast<double>(kahan(x)));
  const ExactSum sc = sum_in_order(c, shuffled(c.size(), 6));
  const long double refc = kahan(c);
  EXPECT_LT(std::fabs(refc), 1e-10L);
  EXPECT_LE(std::fabs(static_cast<long double>(sc.value()) - refc), 1e-18L);
}

TEST(ExactSum, NegativeTermsZeroAndResolution) {
  ExactSum z;
  z.add(0.0);
  z.add(-0.0);
  EXPECT_EQ(z.hi, 0);
  EXPECT_EQ(z.lo, 0);
  EXPECT_TRUE(same_bits(z.value(), 0.0));  // +0, never -0
  // x and -x cancel exactly for multiples of 2^-60, whatever their sign and order.
  for (double x : {1.0, -0.75, 3.141592653589793, -1e6 - 0.5, 1.5e12, 0x1p-60, -0x1p-60}) {
    ExactSum s;
    s.add(x);
    EXPECT_TRUE(same_bits(s.value(), x)) << x;
    s.add(-x);
    EXPECT_EQ(s.value(), 0.0) << x;
  }
  ExactSum neg;
  neg.add(-2.5);
  neg.add(-0.25);
  EXPECT_EQ(neg.value(), -2.75);
  // Below the resolution (2^-60 = 8.7e-19) a term is rounded down: to 0 if positive, to -2^-60 if
  // negative, so x + (-x) is 0 or -2^-60, never more than one resolution step away.
  ExactSum tiny;
  tiny.add(1e-20);
  EXPECT_EQ(tiny.value(), 0.0);
  tiny.add(-1e-20);
  EXPECT_EQ(tiny.value(), -0x1p-60);
  ExactSum third;
  third.add(1e-5);
  third.add(-1e-5);  // 1e-5 has bits below 2^-60 (its last is 2^-69)
  EXPECT_GE(third.value(), -0x1p-60);
  EXPECT_LE(third.value(), 0.0);
}

TEST(ExactSum, RangeLimitAndTermCount) {
  EXPECT_TRUE(fedem::exact_sum_accepts(ExactSum::kMaxTerm));
  EXPECT_TRUE(fedem::exact_sum_accepts(-ExactSum::kMaxTerm));
  EXPECT_FALSE(fedem::exact_sum_accepts(std::nextafter(ExactSum::kMaxTerm, HUGE_VAL)));
  EXPECT_FALSE(fedem::exact_sum_accepts(HUGE_VAL));
  EXPECT_FALSE(fedem::exact_sum_accepts(-HUGE_VAL));
  EXPECT_FALSE(fedem::exact_sum_accepts(std::nan("")));
  // Sums up to the top of the range, 2^43 (8.8e12), of terms at the accepted maximum, exactly.
  const double big = ExactSum::kMaxTerm;
  const double top = 0x1p43 - 0x1p-10;  // the largest double below 2^43
  const double rest = top - 2 * big;    // exact
  for (auto terms : {std::vector<double>{big, big, rest}, std::vector<double>{-big, -big, -rest},
                     std::vector<double>{big, -big, big, rest, -big, big, big, -big},
                     // partial sums beyond the range (3 kMaxTerm = 1.2e13) that come back into it
                     std::vector<double>{big, big, big, -big, -big, 0.75}}) {
    double expect = 0;
    for (double t : terms) expect += t;  // exact: every partial sum is a multiple of 2^-10 below 2^44
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
      const ExactSum s = sum_in_order(terms, shuffled(terms.size(), seed));
      EXPECT_EQ(s.value(), expect) << "seed " << seed;
    }
  }
  // The lower end of the range, -2^43, is held too.
  ExactSum low;
  for (double t : {-big, -big, -(0x1p43 - 2 * big)}) low.add(t);
  EXPECT_EQ(low.value(), -0x1p43);
  EXPECT_EQ(low.hi, INT64_MIN);
}

// The lo word used to overflow after 2^23 terms of large fraction (2^63 / 2^40): 10^8 of them
// must sum exactly. x = 1 - 2^-53 gives s = x 2^20 with fraction 1 - 2^-33, so each term adds
// 2^40 - 2^7 to lo (the largest remainder there is) and 2^20 - 1 to hi.
TEST(ExactSum, HundredMillionTermsCarryIntoHi) {
  const double x = 1 - 0x1p-53;
  const std::int64_t n = 100000000;
  ExactSum s;
  for (std::int64_t k = 0; k < n; ++k) s.add(x);
  const __int128 exact = static_cast<__int128>(n) * ((static_cast<__int128>(1) << 60) - 128);  // n x 2^60
  EXPECT_TRUE(static_cast<__int128>(s.hi) * (static_cast<__int128>(1) << 40) + s.lo == exact);
  EXPECT_GE(s.lo, 0);
  EXPECT_LE(s.lo, ExactSum::kLoMask);
  EXPECT_TRUE(same_bits(s.value(), static_cast<double>(exact) * 0x1p-60));
  // The same total from ten partial sums added together (the carry of add(ExactSum)).
  ExactSum parts[10], joined;
  for (int p = 0; p < 10; ++p)
    for (std::int64_t k = 0; k < n / 100; ++k) parts[p].add(x);
  for (int rep = 0; rep < 10; ++rep)
    for (const ExactSum &p : parts) joined.add(p);
  EXPECT_EQ(joined.hi, s.hi);
  EXPECT_EQ(joined.lo, s.lo);
}

// Over the ranks: each rank's share is large (10^7 terms of the largest fraction) and its
// partial sum sits at the edge of the range with alternating signs, so that the ranks' hi words
// overflow int64 on the way (at np = 3, +8e12 + 8e12) while the total is in range.
TEST(ExactSum, ReductionCarriesAndWraps) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const double sign = rank % 2 ? -1.0 : 1.0;
  ExactSum s;
  for (int k = 0; k < 2; ++k) s.add(sign * ExactSum::kMaxTerm);
  const double x = 1 - 0x1p-53;
  const std::int64_t n = 10000000;
  for (std::int64_t k = 0; k < n; ++k) s.add(x);
  fedem::sum_over_ranks(MPI_COMM_WORLD, &s, 1);
  const int plus = (size + 1) / 2, minus = size / 2;
  const __int128 big = static_cast<__int128>(ExactSum::kMaxTerm) << 60;  // 4e12 is an integer
  const __int128 exact =
      2 * (plus - minus) * big + size * static_cast<__int128>(n) * ((static_cast<__int128>(1) << 60) - 128);
  EXPECT_TRUE(static_cast<__int128>(s.hi) * (static_cast<__int128>(1) << 40) + s.lo == exact);
  EXPECT_TRUE(same_bits(s.value(), static_cast<double>(exact) * 0x1p-60));
  EXPECT_GE(s.lo, 0);
  EXPECT_LE(s.lo, ExactSum::kLoMask);
}

// A term that cannot be held is not added (never cast to an integer): the caller checks
// exact_sum_accepts and reports it.
TEST(ExactSum, TermsOutsideTheRangeAreNotAdded) {
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e300, -5e12}) {
    ExactSum s;
    s.add(1.5);
    s.add(bad);
    EXPECT_EQ(s.value(), 1.5) << bad;
  }
}
