#include "mpi/options.hpp"

#include <algorithm>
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
  if (!first_.empty()) throw Error(first_, true);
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
