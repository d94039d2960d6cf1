// mpi/options.hpp: opt_int takes whole numbers only, and never converts a value it cannot hold
// (a fraction, NaN, inf, a number beyond 2^53) to an integer; the error names the option and
// the value, on every rank.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <string>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

using namespace fedem;

namespace {

PetscErrorCode read_count(long long *v) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, "", "test options", "");
  PetscCall(opt_int(PetscOptionsObject, "-test_count", "A count (-)", v));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

// The collective error reading -test_count VALUE gives ("" if none); `out` gets the value read.
std::string error_reading(const char *value, long long *out) {
  PetscOptionsSetValue(nullptr, "-test_count", value);
  *out = 7;
  std::string msg;
  try {
    FEDEM_PETSC_ALL(read_count(out));
    OptionErrors().throw_if_any();
  } catch (const Error &e) {
    EXPECT_TRUE(e.collective());
    msg = e.what();
  }
  PetscOptionsClearValue(nullptr, "-test_count");
  return msg;
}

}  // namespace

TEST(Options, WholeNumbersAreRead) {
  long long v = 0;
  EXPECT_EQ(error_reading("2e6", &v), "");
  EXPECT_EQ(v, 2000000);
  EXPECT_EQ(error_reading("-12", &v), "");
  EXPECT_EQ(v, -12);
  EXPECT_EQ(error_reading("9007199254740992", &v), "");  // 2^53
  EXPECT_EQ(v, 9007199254740992LL);
}

TEST(Options, AnythingElseIsAnErrorNamingTheValue) {
  const std::string head = "option -test_count needs a whole number (at most 2^53 in size), got ";
  long long v = 0;
  for (const auto &[given, shown] : {std::pair{"2.5", "2.5"},
                                     {"1e30", "1e+30"},
                                     {"-1e19", "-1e+19"},
                                     {"1.8446744073709552e19", "1.8446744073709552e+19"},
                                     {"18014398509481984", "18014398509481984"},  // 2^54
                                     {"nan", "nan"},
                                     {"inf", "inf"}}) {
    EXPECT_EQ(error_reading(given, &v), head + shown) << given;
    EXPECT_EQ(v, 7) << "the default stays when the value is refused: " << given;
  }
}
