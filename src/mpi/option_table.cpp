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

// A value PETSc cannot parse: kept (with the option's name and raw value) in `error`, and the
// read goes on, so that the block ends normally and read_options reports it.
void bad_value(PetscErrorCode ierr, const char *name, const std::string &what, std::string &error) {
  if (ierr && error.empty())
    error = std::string("option ") + name + ": '" + given_text(name) + "' is not " + what;
}

PetscErrorCode read_real(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                         double *value, PetscBool *set, std::string &error) {
  PetscFunctionBeginUser;
  PetscReal v = *value;
  bad_value(PetscOptionsReal(name, help, "", v, &v, set), name, "a real number", error);
  *value = v;
  PetscFunctionReturn(0);
}

// Read as a real so that "2e6" works; whole numbers up to 2^53 in size (a double holds every one
// of them exactly) are accepted. Anything else (a fraction, NaN, inf, beyond 2^53) is an error
// and never converted to an integer (out of range, that is undefined behaviour).
PetscErrorCode read_whole_number(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                                 long long *value, PetscBool *set, std::string &error) {
  PetscFunctionBeginUser;
  PetscReal v = static_cast<PetscReal>(*value);
  bad_value(PetscOptionsReal(name, help, "", v, &v, set), name, "a whole number", error);
  const bool whole = std::fabs(v) <= 0x1p53 && v == std::floor(v);  // false for NaN and inf
  if (*set && !whole) {
    if (error.empty()) {
      char got[32];
      std::snprintf(got, sizeof got, "%.17g", v);
      error = std::string("option ") + name + " needs a whole number (at most 2^53 in size), got " + got;
    }
  } else {
    *value = static_cast<long long>(v);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode read_bool(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                         bool *value, PetscBool *set, std::string &error) {
  PetscFunctionBeginUser;
  PetscBool v = *value ? PETSC_TRUE : PETSC_FALSE;
  bad_value(PetscOptionsBool(name, help, "", v, &v, set), name, "true/false (or 1/0)", error);
  *value = v == PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode read_string(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                           std::string *value, PetscBool *set) {
  PetscFunctionBeginUser;
  char buf[PETSC_MAX_PATH_LEN];
  PetscCall(PetscStrncpy(buf, value->c_str(), sizeof buf));
  PetscCall(PetscOptionsString(name, help, "", buf, buf, sizeof buf, set));
  *value = buf;
  PetscFunctionReturn(0);
}

// One of `choices` (PetscOptionsEList).
PetscErrorCode read_choice(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                           const Choices &choices, std::string *value, PetscBool *set, std::string &error) {
  PetscFunctionBeginUser;
  std::vector<const char *> list;
  PetscInt current = 0;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    list.push_back(choices[k].c_str());
    if (choices[k] == *value) current = static_cast<PetscInt>(k);
  }
  PetscInt pick = current;
  bad_value(PetscOptionsEList(name, help, "", list.data(), static_cast<PetscInt>(list.size()), list[current],
                              &pick, set),
            name, "one of " + joined(choices, ", "), error);
  *value = choices[pick];
  PetscFunctionReturn(0);
}

// A comma-separated list of up to 64 reals.
PetscErrorCode read_reals(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                          std::vector<double> *value, PetscBool *set, std::string &error) {
  PetscFunctionBeginUser;
  PetscReal buf[64] = {};  // -help prints buf[0] of an empty list
  PetscInt n = 64;
  for (std::size_t k = 0; k < value->size() && k < 64; ++k) buf[k] = (*value)[k];
  bad_value(PetscOptionsRealArray(name, help, "", buf, &n, set), name, "a comma-separated list of reals",
            error);
  if (*set) value->assign(buf, buf + n);
  PetscFunctionReturn(0);
}

PetscErrorCode read_words(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                          std::vector<std::string> *value, PetscBool *set) {
  PetscFunctionBeginUser;
  char *buf[64];
  PetscInt n = 64;
  PetscCall(PetscOptionsStringArray(name, help, "", buf, &n, set));
  if (*set) {
    value->clear();
    for (PetscInt k = 0; k < n; ++k) {
      value->push_back(buf[k]);
      PetscCall(PetscFree(buf[k]));
    }
  }
  PetscFunctionReturn(0);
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

// An integer member of type T: read as a whole number, checked against the range and against
// what T holds, stored only if both pass.
template <class T>
PetscErrorCode read_whole(PetscOptionItems *PetscOptionsObject, const std::string &name,
                          const std::string &help, T *member, PetscBool *set, const Range &range,
                          std::string &error) {
  PetscFunctionBeginUser;
  long long v = *member;
  PetscCall(read_whole_number(PetscOptionsObject, name.c_str(), help.c_str(), &v, set, error));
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
  register_option(name_);
  PetscBool set = PETSC_FALSE;
  if (const auto p = std::get_if<double *>(&member_)) {
    PetscCall(read_real(PetscOptionsObject, name, help.c_str(), *p, &set, error));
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
    PetscCall(read_bool(PetscOptionsObject, name, help.c_str(), *p, &set, error));
  } else if (const auto p = std::get_if<std::string *>(&member_)) {
    if (choices_.empty())
      PetscCall(read_string(PetscOptionsObject, name, help.c_str(), *p, &set));
    else
      PetscCall(read_choice(PetscOptionsObject, name, help.c_str(), choices_, *p, &set, error));
  } else if (const auto p = std::get_if<std::vector<double> *>(&member_)) {
    const bool none_by_default = (*p)->empty();  // then an empty list means none, as not given
    PetscCall(read_reals(PetscOptionsObject, name, help.c_str(), *p, &set, error));
    if (set && count_ > 0 && (*p)->size() != count_ && !((*p)->empty() && none_by_default))
      refuse(name_ + " needs " + std::to_string(count_) + " values; it is " + given_text(name_));
    for (const double x : **p)
      if (!range_.contains(x)) {
        refuse(name_ + ": each value must be " + range_.text() + unit + "; it is " + given_text(name_));
        break;
      }
  } else if (const auto p = std::get_if<std::vector<std::string> *>(&member_)) {
    PetscCall(read_words(PetscOptionsObject, name, help.c_str(), *p, &set));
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
  if (!error.empty()) throw Error(error, true);  // the first bad value, in the rows' order
}

}  // namespace fedem
