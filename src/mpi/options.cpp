#include "mpi/options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "mpi/error.hpp"

namespace fedem {

namespace {
std::set<std::string> &registry() {
  static std::set<std::string> names;
  return names;
}
std::map<std::string, std::string> &renamed() {
  static std::map<std::string, std::string> old_to_new;
  return old_to_new;
}
// "option -fe_substeps has been renamed -fe_interval ...", or "" if `name` was not renamed.
std::string renamed_message(const std::string &name) {
  const auto it = renamed().find(name);
  if (it == renamed().end()) return "";
  return "option " + name + " has been renamed " + it->second + " (see fedem -help)";
}
std::string &pending_error() {
  static std::string e;
  return e;
}
std::size_t edit_distance(const std::string &a, const std::string &b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    prev.swap(cur);
  }
  return prev[b.size()];
}
// A value PETSc cannot parse: remember it (with the option's name and raw value) and go on, so
// that the block ends normally and OptionErrors reports it.
PetscErrorCode bad_value(PetscErrorCode ierr, const char *name, const char *what) {
  if (ierr && pending_error().empty()) {
    char raw[256] = "";
    PetscBool has = PETSC_FALSE;
    PetscOptionsGetString(nullptr, nullptr, name, raw, sizeof raw, &has);
    pending_error() = std::string("option ") + name + ": '" + raw + "' is not " + what;
  }
  return 0;
}
}  // namespace

void register_option(const std::string &name) {
  registry().insert(name);
}

void register_renamed_option(const std::string &old_name, const std::string &now) {
  renamed()[old_name] = now;
}

std::string closest_option(const std::string &name) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto &k : registry()) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

void OptionErrors::throw_if_any() const {
  std::string pending;
  pending.swap(pending_error());
  if (!pending.empty()) throw Error(pending, true);
  if (!first_.empty()) throw Error(first_, true);
}

PetscErrorCode opt_real(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                        double *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  PetscReal v = *value;
  PetscCall(bad_value(PetscOptionsReal(name, help, "", v, &v, set), name, "a real number"));
  *value = v;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_int(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                       long long *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  // Read as a real so that "2e6" works; whole numbers up to 2^53 in size (a double holds every
  // one of them exactly) are accepted. Anything else (a fraction, NaN, inf, beyond 2^53) is an
  // error and never converted to an integer (out of range, that is undefined behaviour).
  PetscReal v = static_cast<PetscReal>(*value);
  PetscBool s = PETSC_FALSE;
  PetscCall(bad_value(PetscOptionsReal(name, help, "", v, &v, &s), name, "a whole number"));
  const bool whole = std::fabs(v) <= 0x1p53 && v == std::floor(v);  // false for NaN and inf
  if (s && !whole) {
    if (pending_error().empty()) {
      char got[32];
      std::snprintf(got, sizeof got, "%.17g", v);
      pending_error() =
          std::string("option ") + name + " needs a whole number (at most 2^53 in size), got " + got;
    }
  } else {
    *value = static_cast<long long>(v);
  }
  if (set) *set = s;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_bool(PetscOptionItems *PetscOptionsObject, const char *name, const char *help, bool *value,
                        PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  PetscBool v = *value ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(bad_value(PetscOptionsBool(name, help, "", v, &v, set), name, "true/false (or 1/0)"));
  *value = v == PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_string(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                          std::string *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  char buf[PETSC_MAX_PATH_LEN];
  PetscCall(PetscStrncpy(buf, value->c_str(), sizeof buf));
  PetscCall(PetscOptionsString(name, help, "", buf, buf, sizeof buf, set));
  *value = buf;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_reals(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                         std::vector<double> *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  PetscReal buf[64] = {};  // -help prints buf[0] of an empty list
  PetscInt n = 64;
  PetscBool s = PETSC_FALSE;
  for (std::size_t k = 0; k < value->size() && k < 64; ++k) buf[k] = (*value)[k];
  PetscCall(
      bad_value(PetscOptionsRealArray(name, help, "", buf, &n, &s), name, "a comma-separated list of reals"));
  if (s) value->assign(buf, buf + n);
  if (set) *set = s;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_strings(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                           std::vector<std::string> *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  char *buf[64];
  PetscInt n = 64;
  PetscBool s = PETSC_FALSE;
  PetscCall(PetscOptionsStringArray(name, help, "", buf, &n, &s));
  if (s) {
    value->clear();
    for (PetscInt k = 0; k < n; ++k) {
      value->push_back(buf[k]);
      PetscCall(PetscFree(buf[k]));
    }
  }
  if (set) *set = s;
  PetscFunctionReturn(0);
}

PetscErrorCode opt_choice(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                          const std::vector<std::string> &choices, std::string *value, PetscBool *set) {
  PetscFunctionBeginUser;
  register_option(name);
  std::vector<const char *> list;
  PetscInt current = 0;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    list.push_back(choices[k].c_str());
    if (choices[k] == *value) current = static_cast<PetscInt>(k);
  }
  PetscInt pick = current;
  std::string allowed;
  for (const auto &c : choices) allowed += (allowed.empty() ? "" : ", ") + c;
  const std::string what = "one of " + allowed;
  PetscCall(bad_value(PetscOptionsEList(name, help, "", list.data(), static_cast<PetscInt>(list.size()),
                                        list[current], &pick, set),
                      name, what.c_str()));
  *value = choices[pick];
  PetscFunctionReturn(0);
}

void reject_option(const char *name, const std::string &why) {
  PetscBool set = PETSC_FALSE;
  FEDEM_PETSC(PetscOptionsHasName(nullptr, nullptr, name, &set));
  if (set) throw Error(std::string("option ") + name + " " + why, true);
}

void reject_unread_options(const char *prefix, const std::string &why) {
  PetscInt n = 0;
  char **names = nullptr, **values = nullptr;
  FEDEM_PETSC(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string name;
  const std::string p = prefix[0] == '-' ? prefix + 1 : prefix;  // PETSc's names lack the dash
  for (PetscInt k = 0; k < n && name.empty(); ++k)
    if (std::string(names[k]).rfind(p, 0) == 0) name = std::string("-") + names[k];
  FEDEM_PETSC(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  if (!name.empty() && !renamed_message(name).empty()) throw Error(renamed_message(name), true);
  if (!name.empty()) throw Error("option " + name + " " + why, true);
}

void check_leftover_options(MPI_Comm) {
  PetscInt n = 0;
  char **names = nullptr, **values = nullptr;
  FEDEM_PETSC(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string msg;
  for (PetscInt k = 0; k < n && msg.empty(); ++k) msg = renamed_message(std::string("-") + names[k]);
  if (n > 0 && msg.empty()) {
    const std::string name = std::string("-") + names[0];
    msg = "unknown option " + name + (values[0] ? std::string(" ") + values[0] : std::string());
    const std::string near = closest_option(name);
    msg += near.empty() ? " (see fedem -help for the options)" : " (did you mean " + near + "?)";
    if (n > 1) msg += "; " + std::to_string(n - 1) + " more unknown";
  }
  FEDEM_PETSC(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  if (!msg.empty()) throw Error(msg, true);
}

}  // namespace fedem
