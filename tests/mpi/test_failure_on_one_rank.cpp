// Deliberately failing: an ASSERT_* on the last rank only, followed by a barrier the failing
// rank never reaches. Run by expect_abort.sh (not as a normal test): the MPI test main must end
// the job at once with a non-zero code and the failure printed, instead of hanging.
#include <gtest/gtest.h>
#include <mpi.h>

TEST(MpiTestMain, FailureOnOneRankEndsTheJob) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank == size - 1) {
    ASSERT_EQ(rank, -1) << "deliberate failure on the last rank";
  }
  MPI_Barrier(MPI_COMM_WORLD);
}
