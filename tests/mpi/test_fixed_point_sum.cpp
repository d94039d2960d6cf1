// FixedPointSum (mpi/reduce.hpp): exact and rank-count independent for terms within the bound;
// a NaN, an infinity or a term beyond the bound on any one rank is a collective error on every
// rank (it used to be converted to an integer: undefined behaviour, and a silently wrong sum).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

using fedem::FixedPointSum;

namespace {

int rank_of() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int size_of() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// The message of the collective error finish() throws when the last rank adds `bad` ("" if none).
std::string error_with(double bad) {
  FixedPointSum s(100.0, "the test sum");
  s.add(1.0);
  if (rank_of() == size_of() - 1) s.add(bad);
  try {
    s.finish(MPI_COMM_WORLD);
  } catch (const fedem::Error &e) {
    EXPECT_TRUE(e.collective());
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FixedPointSum, SumsExactlyAtAnyRankCount) {
  // Terms that are multiples of the resolution (bound 100 < 2^7: resolution 2^-54).
  FixedPointSum s(100.0);
  for (int k = 0; k < 10; ++k) s.add(0.25 * (rank_of() + 1));
  EXPECT_EQ(s.finish(MPI_COMM_WORLD), 2.5 * size_of() * (size_of() + 1) / 2);
}

TEST(FixedPointSum, NonFiniteOrOutOfBoundTermIsACollectiveError) {
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e30}) {
    const std::string msg = error_with(bad);
    EXPECT_NE(msg.find("the test sum: a term on 1 rank(s) is not finite (NaN or infinite) or beyond"),
              std::string::npos)
        << bad << ": '" << msg << "'";
  }
  // A bound that is not finite: every rank knows.
  FixedPointSum s(std::nan(""), "the nan-bound sum");
  try {
    s.finish(MPI_COMM_WORLD);
    ADD_FAILURE() << "a NaN bound was accepted";
  } catch (const fedem::Error &e) {
    EXPECT_NE(std::string(e.what()).find("the nan-bound sum"), std::string::npos) << e.what();
  }
  // The good case afterwards is untouched.
  EXPECT_EQ(error_with(50.0), "");
}
