#include "mpi/option_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

// Whole numbers up to a million as integers (1000000, not 1e+06); others in the fewest digits
// that read back as the same double (3.8e+07, 0.01).
std::string number_text(double v) {
  char buf[40];
  if (std::fabs(v) <= 1e6 && v == std::floor(v)) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

template <class T>
std::string joined(const std::vector<T> &items, const char *separator) {
  std::string out;
  for (const auto &x : items) {
    if (!out.empty()) out += separator;
    if constexpr (std::is_same_v<T, std::string>)
      out += x;
    else
      out += number_text(x);
  }
  return out;
}

// The value as given in the database (what the user wrote), or "" when it is not there.
std::string given_text(const std::string &name) {
  char raw[256] = "";
  PetscBool has = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, name.c_str(), raw, sizeof raw, &has);
  return raw;
}

}  // namespace

Range Range::or_value(double value, const char *meaning) const {
  Range r = *this;
  r.has_extra_ = true;
  r.extra_ = value;
  r.extra_meaning_ = meaning;
  return r;
}

bool Range::contains(double v) const {
  if (has_extra_ && v == extra_) return true;
  const bool above = lo_open_ ? v > lo_ : v >= lo_;  // false for NaN
  const bool below = hi_open_ ? v < hi_ : v <= hi_;
  return above && below;
}

std::string Range::text() const {
  std::string base;
  if (std::isfinite(lo_) && std::isfinite(hi_))
    base = "in " + std::string(lo_open_ ? "(" : "[") + number_text(lo_) + ", " + number_text(hi_) +
           (hi_open_ ? ")" : "]");
  else if (std::isfinite(lo_))
    base = (lo_open_ ? "> " : ">= ") + number_text(lo_);
  else if (std::isfinite(hi_))
    base = (hi_open_ ? "< " : "<= ") + number_text(hi_);
  if (!has_extra_) return base;
  return number_text(extra_) + " (" + extra_meaning_ + ")" + (base.empty() ? "" : " or " + base);
}

RenamedOptions::RenamedOptions(std::initializer_list<std::pair<const char *, const char *>> old_to_new) {
  for (const auto &[old_name, now] : old_to_new) register_renamed_option(old_name, now);
}

std::string OptionRow::default_text() const {
  if (const auto p = std::get_if<double *>(&member_)) return number_text(**p);
  if (const auto p = std::get_if<int *>(&member_)) return std::to_string(**p);
  if (const auto p = std::get_if<long *>(&member_)) return std::to_string(**p);
  if (const auto p = std::get_if<long long *>(&member_)) return std::to_string(**p);
  if (const auto p = std::get_if<bool *>(&member_)) return **p ? "true" : "false";
  if (const auto p = std::get_if<std::string *>(&member_)) return **p;
  if (const auto p = std::get_if<std::vector<double> *>(&member_)) return joined(**p, ",");
  if (const auto p = std::get_if<std::vector<std::string> *>(&member_)) return joined(**p, ",");
  return "";
}

std::string OptionRow::help_text() const {
  std::string text = help_;
  if (!unit_.empty()) text += " (" + unit_ + ")";
  const std::string range = range_.text();
  const bool list = std::holds_alternative<std::vector<double> *>(member_);
  if (!range.empty()) text += (list ? "; each " : "; ") + range;
  const std::string d = default_text();
  if (!d.empty()) text += "; default " + d;
  return text;
}

namespace {

// An integer member of type T: read as a whole number (opt_int), checked against the range and
// against what T holds, stored only if both pass.
template <class T>
PetscErrorCode read_whole(PetscOptionItems *PetscOptionsObject, const std::string &name,
                          const std::string &help, T *member, PetscBool *set, const Range &range,
                          std::string &error) {
  PetscFunctionBeginUser;
  long long v = *member;
  PetscCall(opt_int(PetscOptionsObject, name.c_str(), help.c_str(), &v, set));
  const std::string raw = given_text(name), shown = raw.empty() ? std::to_string(v) : raw;
  if (!range.contains(static_cast<double>(v))) {
    if (error.empty()) error = name + " must be " + range.text() + "; it is " + shown;
  } else if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
    if (error.empty())
      error = name + " must be at most " + std::to_string(std::numeric_limits<T>::max()) + "; it is " + shown;
  } else {
    *member = static_cast<T>(v);
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode OptionRow::read(PetscOptionItems *PetscOptionsObject, std::string &error) const {
  PetscFunctionBeginUser;
  const std::string help = help_text();
  const char *name = name_.c_str();
  const std::string unit = unit_.empty() || unit_ == "-" ? "" : " (" + unit_ + ")";
  auto refuse = [&](const std::string &message) {
    if (error.empty()) error = message;
  };
  auto shown = [&](double v) {
    const std::string raw = given_text(name_);
    return raw.empty() ? number_text(v) : raw;
  };
  PetscBool set = PETSC_FALSE;
  if (const auto p = std::get_if<double *>(&member_)) {
    PetscCall(opt_real(PetscOptionsObject, name, help.c_str(), *p, &set));
    if (!range_.contains(**p)) {
      const std::string range = range_.text();
      refuse(name_ + " must be " + (range.empty() ? "a finite number" : range) + unit + "; it is " +
             shown(**p));
    }
  } else if (const auto p = std::get_if<int *>(&member_)) {
    PetscCall(read_whole(PetscOptionsObject, name_, help, *p, &set, range_, error));
  } else if (const auto p = std::get_if<long *>(&member_)) {
    PetscCall(read_whole(PetscOptionsObject, name_, help, *p, &set, range_, error));
  } else if (const auto p = std::get_if<long long *>(&member_)) {
    PetscCall(read_whole(PetscOptionsObject, name_, help, *p, &set, range_, error));
  } else if (const auto p = std::get_if<bool *>(&member_)) {
    PetscCall(opt_bool(PetscOptionsObject, name, help.c_str(), *p, &set));
  } else if (const auto p = std::get_if<std::string *>(&member_)) {
    if (choices_.empty())
      PetscCall(opt_string(PetscOptionsObject, name, help.c_str(), *p, &set));
    else
      PetscCall(opt_choice(PetscOptionsObject, name, help.c_str(), choices_, *p, &set));
  } else if (const auto p = std::get_if<std::vector<double> *>(&member_)) {
    const bool none_by_default = (*p)->empty();  // then an empty list means none, as not given
    PetscCall(opt_reals(PetscOptionsObject, name, help.c_str(), *p, &set));
    if (set && count_ > 0 && (*p)->size() != count_ && !((*p)->empty() && none_by_default))
      refuse(name_ + " needs " + std::to_string(count_) + " comma-separated values; it is " +
             given_text(name_));
    for (const double x : **p)
      if (!range_.contains(x)) {
        refuse(name_ + ": each value must be " + range_.text() + unit + "; it is " + given_text(name_));
        break;
      }
  } else if (const auto p = std::get_if<std::vector<std::string> *>(&member_)) {
    PetscCall(opt_strings(PetscOptionsObject, name, help.c_str(), *p, &set));
    for (const auto &w : **p)
      if (!choices_.empty() && std::find(choices_.begin(), choices_.end(), w) == choices_.end()) {
        refuse("option " + name_ + ": '" + w + "' is not one of " + joined(choices_, ", "));
        break;
      }
  }
  if (given_) *given_ = set == PETSC_TRUE;
  PetscFunctionReturn(0);
}

namespace {

PetscErrorCode read_rows(MPI_Comm comm, const char *title, const std::vector<OptionRow> &rows,
                         std::string &error) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", title, "");
  for (const OptionRow &row : rows) PetscCall(row.read(PetscOptionsObject, error));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

void read_options(MPI_Comm comm, const char *title, const std::vector<OptionRow> &rows) {
  std::string error;
  FEDEM_PETSC_ALL(read_rows(comm, title, rows, error));
  OptionErrors e;
  e.require(error.empty(), error);
  e.throw_if_any();  // a value PETSc could not parse first, then the first value out of range
}

}  // namespace fedem
