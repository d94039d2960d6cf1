// GoogleTest main for MPI tests (the idea of LAMMPS' unittest/testing/mpitesting.h): PETSc is
// initialised around the tests; each rank runs every test; only rank 0 prints the progress.
//
// At more than one rank, the first failed assertion on any rank ends the whole job at once: the
// failing rank prints it ("[rank r] file:line: message") and calls MPI_Abort with a non-zero
// code. Otherwise an ASSERT_* that returns early on one rank (or an EXPECT_* whose test then
// skips a collective) leaves the other ranks waiting in their next collective until the ctest
// timeout, and the failure is never printed. At one rank GoogleTest reports every failure as
// usual and the exit code says whether any test failed.
#include <gtest/gtest.h>
#include <mpi.h>
#include <petscsys.h>

#include <cstdio>
#include <string>

namespace {

class AbortOnFirstFailure : public ::testing::EmptyTestEventListener {
 public:
  explicit AbortOnFirstFailure(int rank) : rank_(rank) {}
  // (UnitTest::current_test_info() cannot be called from OnTestPartResult: GoogleTest holds the
  // lock it takes.)
  void OnTestStart(const ::testing::TestInfo &t) override {
    test_ = std::string(t.test_suite_name()) + "." + t.name();
  }
  void OnTestPartResult(const ::testing::TestPartResult &r) override {
    if (!r.failed()) return;
    std::fprintf(stderr, "[rank %d] %s:%d: Failure\n%s\n", rank_, r.file_name() ? r.file_name() : "?",
                 r.line_number(), r.message());
    std::fprintf(stderr, "[rank %d] %s FAILED: aborting the job (no rank may wait for this one)\n", rank_,
                 test_.c_str());
    std::fflush(stderr);
    MPI_Abort(PETSC_COMM_WORLD, 1);
  }

 private:
  int rank_;
  std::string test_;
};

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
  if (rank != 0) delete listeners.Release(listeners.default_result_printer());
  if (size > 1) listeners.Append(new AbortOnFirstFailure(rank));
  int local = RUN_ALL_TESTS(), global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  PetscFinalize();
  return global;
}
