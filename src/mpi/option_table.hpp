// Options declared as data. A module lists each of its options once, as a row
//   {name, help, unit, &member, range}
// of the struct it fills; the member's value before the read is the default. read_options runs
// the PETSc block over the rows and, from the same row,
//  - reads the value (whole numbers only for an integer member; one of the choices for a word),
//  - prints under -help the help text followed by the unit, the range and the default
//    ("Cundall local damping coefficient lambda (-); in [0, 1); default 0.2"),
//  - registers the name for the leftover and misspelling check (options.hpp),
//  - refuses a value outside the range with one line naming the option, the range and the value
//    as given ("-pack_damping must be in [0, 1); it is 1.2").
// Errors are collective: every rank reads the same database and throws the same fedem::Error.
// Conditions between options (a tolerance no looser than another) stay explicit OptionErrors
// checks after the read.
//
// PETSc 3.18 bounds integers only (PetscOptionsBoundedInt/RangeInt: closed bounds, PetscInt
// values, PETSc's own message); its real-valued bounded readers came with 3.21. The range check
// is therefore made here, alike for reals and integers.
#pragma once
#include <petscsys.h>

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mpi/options.hpp"  // OptionErrors, for the checks between options after the read

namespace fedem {

// The values a number may take: an interval whose ends are open, closed or infinite (an infinite
// end is open: NaN and +-inf are never in a range), and optionally one value outside it that
// stands for something ("-1 (all) or > 0").
class Range {
 public:
  static Range any() { return {}; }                                                 // any finite number
  static Range at_least(double lo) { return {lo, false, kInf, true}; }              // >= lo
  static Range greater_than(double lo) { return {lo, true, kInf, true}; }           // > lo
  static Range closed(double lo, double hi) { return {lo, false, hi, false}; }      // [lo, hi]
  static Range open(double lo, double hi) { return {lo, true, hi, true}; }          // (lo, hi)
  static Range closed_open(double lo, double hi) { return {lo, false, hi, true}; }  // [lo, hi)
  static Range open_closed(double lo, double hi) { return {lo, true, hi, false}; }  // (lo, hi]
  // This range and `value`, which means `meaning` ("all").
  Range or_value(double value, const char *meaning) const;

  bool contains(double v) const;
  // "in [0, 1)", "> 0", ">= 1", "-1 (all) or > 0"; "" for any().
  std::string text() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Range() = default;
  Range(double lo, bool lo_open, double hi, bool hi_open)
      : lo_(lo), hi_(hi), lo_open_(lo_open), hi_open_(hi_open) {}
  double lo_ = -kInf, hi_ = kInf;
  bool lo_open_ = true, hi_open_ = true;
  bool has_extra_ = false;
  double extra_ = 0;
  std::string extra_meaning_;
};

// The words a string option may be (PETSc's EList), or each entry of a list of words.
using Choices = std::vector<std::string>;

class OptionRow {
 public:
  // A number: a real or a whole number, by the member's type. Unit "-" for a ratio, "" for a
  // count. `given` (if not null) is set to whether the option was given, whatever its value.
  template <class T, class = std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>>>
  OptionRow(std::string name, std::string help, const char *unit, T *member, Range range = Range::any(),
            bool *given = nullptr)
      : name_(std::move(name)),
        help_(std::move(help)),
        unit_(unit),
        member_(member),
        range_(range),
        given_(given) {}
  // A switch, a free text (a file name), a word from `choices`.
  OptionRow(std::string name, std::string help, bool *member)
      : name_(std::move(name)), help_(std::move(help)), member_(member) {}
  OptionRow(std::string name, std::string help, std::string *member)
      : name_(std::move(name)), help_(std::move(help)), member_(member) {}
  OptionRow(std::string name, std::string help, std::string *member, Choices choices)
      : name_(std::move(name)), help_(std::move(help)), member_(member), choices_(std::move(choices)) {}
  // A comma-separated list of reals: `count` of them when given (0: any number up to 64; none
  // too if the default is none), each in `each`.
  OptionRow(std::string name, std::string help, const char *unit, std::vector<double> *member,
            std::size_t count, Range each = Range::any())
      : name_(std::move(name)),
        help_(std::move(help)),
        unit_(unit),
        member_(member),
        range_(each),
        count_(count) {}
  // A comma-separated list of words, each one of `each` (if given).
  OptionRow(std::string name, std::string help, std::vector<std::string> *member, Choices each = {})
      : name_(std::move(name)), help_(std::move(help)), member_(member), choices_(std::move(each)) {}

  // Reads this row inside a PetscOptionsBegin/End block (see read_options). A bad value is
  // kept in `error` (the first only) rather than returned, so that the block ends normally.
  PetscErrorCode read(PetscOptionItems *PetscOptionsObject, std::string &error) const;

 private:
  using Member = std::variant<double *, int *, long *, long long *, bool *, std::string *,
                              std::vector<double> *, std::vector<std::string> *>;
  std::string help_text() const;
  std::string default_text() const;

  std::string name_, help_, unit_;
  Member member_;
  Range range_ = Range::any();
  Choices choices_;
  std::size_t count_ = 0;
  bool *given_ = nullptr;
};

// A module's former option names, declared next to its table as a namespace-scope object (it
// registers them when the program starts, so that every study's leftover check knows them, also
// a study that does not read the module's options): given, an old name is an error naming the
// new one.
struct RenamedOptions {
  RenamedOptions(std::initializer_list<std::pair<const char *, const char *>> old_to_new);
};

// Reads `rows` in one PETSc options block under `title` (the heading of the module's -help
// section). Collective; throws a collective fedem::Error for the first bad value.
void read_options(MPI_Comm comm, const char *title, const std::vector<OptionRow> &rows);

}  // namespace fedem
