// mpi/option_table.hpp: an integer option takes whole numbers only, and never converts a value it
// cannot hold (a fraction, NaN, inf, a number beyond 2^53) to an integer; the error names the
// option and the value, on every rank.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <string>
#include <vector>

#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "mpi/options.hpp"

using namespace fedem;

namespace {

// The collective error reading -test_count VALUE gives ("" if none); `out` gets the value read.
std::string error_reading(const char *value, long long *out) {
  PetscOptionsSetValue(nullptr, "-test_count", value);
  *out = 7;
  std::string msg;
  try {
    read_options(PETSC_COMM_WORLD, "test options", {{"-test_count", "A count", "", out}});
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

// mpi/option_table.hpp: one row gives the reading, the help text (unit, range, default) and the
// range error (one line: the option, the range, the value as given), on every rank alike.
namespace {

struct Sample {
  double damping = 0.2;
  int count = 3;
  std::string mode = "fast";
  std::vector<double> box{0, 1};
};

std::vector<OptionRow> sample_rows(Sample &s) {
  return {{"-test_damping", "Damping", "-", &s.damping, Range::closed_open(0, 1)},
          {"-test_count", "Count", "", &s.count, Range::greater_than(0).or_value(-1, "all")},
          {"-test_mode", "Mode", &s.mode, {"fast", "slow"}},
          {"-test_box", "Box lo,hi", "m", &s.box, 2, Range::at_least(0)}};
}

// The collective error reading the sample, from its defaults, with option NAME VALUE ("" if
// none).
std::string table_error(const char *name, const char *value, Sample &s) {
  s = Sample{};
  PetscOptionsSetValue(nullptr, name, value);
  std::string msg;
  try {
    read_options(PETSC_COMM_WORLD, "test options", sample_rows(s));
  } catch (const Error &e) {
    EXPECT_TRUE(e.collective());
    msg = e.what();
  }
  PetscOptionsClearValue(nullptr, name);
  return msg;
}

}  // namespace

TEST(OptionTable, RangesReadAsWritten) {
  EXPECT_EQ(Range::closed_open(0, 1).text(), "in [0, 1)");
  EXPECT_EQ(Range::open(-1, 0.5).text(), "in (-1, 0.5)");
  EXPECT_EQ(Range::closed(0, 1000000).text(), "in [0, 1000000]");
  EXPECT_EQ(Range::greater_than(0).text(), "> 0");
  EXPECT_EQ(Range::at_least(1).text(), ">= 1");
  EXPECT_EQ(Range::greater_than(0).or_value(-1, "all").text(), "-1 (all) or > 0");
  EXPECT_EQ(Range::any().text(), "");
  EXPECT_TRUE(Range::closed_open(0, 1).contains(0));
  EXPECT_FALSE(Range::closed_open(0, 1).contains(1));
  EXPECT_TRUE(Range::greater_than(0).or_value(-1, "all").contains(-1));
  EXPECT_FALSE(Range::greater_than(0).or_value(-1, "all").contains(-0.5));
  for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    EXPECT_FALSE(Range::any().contains(bad));
    EXPECT_FALSE(Range::at_least(0).contains(bad));
  }
}

TEST(OptionTable, ValuesAreReadIntoTheMembers) {
  Sample s;
  EXPECT_EQ(table_error("-test_damping", "0.5", s), "");
  EXPECT_EQ(s.damping, 0.5);
  EXPECT_EQ(s.count, 3) << "the default stays";
  EXPECT_EQ(table_error("-test_count", "-1", s), "");
  EXPECT_EQ(s.count, -1);
  EXPECT_EQ(table_error("-test_mode", "slow", s), "");
  EXPECT_EQ(s.mode, "slow");
  EXPECT_EQ(table_error("-test_box", "2,3", s), "");
  EXPECT_EQ(s.box, (std::vector<double>{2, 3}));
}

TEST(OptionTable, ABadValueIsOneLineNamingTheRangeAndTheValue) {
  Sample s;
  EXPECT_EQ(table_error("-test_damping", "1.2", s), "-test_damping must be in [0, 1); it is 1.2");
  EXPECT_EQ(table_error("-test_damping", "nan", s), "-test_damping must be in [0, 1); it is nan");
  EXPECT_EQ(table_error("-test_count", "0", s), "-test_count must be -1 (all) or > 0; it is 0");
  EXPECT_EQ(table_error("-test_count", "1e10", s), "-test_count must be at most 2147483647; it is 1e10");
  EXPECT_EQ(s.count, 3) << "a refused value is not stored";
  EXPECT_EQ(table_error("-test_mode", "medium", s), "option -test_mode: 'medium' is not one of fast, slow");
  EXPECT_EQ(table_error("-test_box", "1", s), "-test_box needs 2 values; it is 1");
  EXPECT_EQ(table_error("-test_box", "1,-2", s), "-test_box: each value must be >= 0 (m); it is 1,-2");
}

const RenamedOptions renamed{{"-test_old_count", "-test_count"}};

TEST(OptionTable, ARenamedOptionNamesItsNewName) {
  PetscOptionsSetValue(nullptr, "-test_old_count", "4");
  std::string msg;
  try {
    reject_unread_options("-test_", "is not a test option");
  } catch (const Error &e) {
    EXPECT_TRUE(e.collective());
    msg = e.what();
  }
  PetscOptionsClearValue(nullptr, "-test_old_count");
  EXPECT_EQ(msg, "option -test_old_count has been renamed -test_count (see fedem -help)");
}
