#include "app/checkpoint_options.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <map>

#include "mpi/error.hpp"
#include "mpi/option_table.hpp"

namespace fedem {

CheckpointOptions read_checkpoint_options(MPI_Comm comm) {
  CheckpointOptions o;
  read_options(
      comm, "fedem checkpoint and restart options",
      {
          {"-checkpoint_every",
           "DE steps between checkpoints into <out_dir>/checkpoints, the run's last step included "
           "(0: none)",
           "", &o.every, Range::at_least(0)},
          {"-checkpoint_minutes", "Wall-clock time between checkpoints (0: none)", "min", &o.minutes,
           Range::at_least(0)},
          {"-checkpoint_keep", "Keep only the newest K checkpoints (0: all)", "", &o.keep,
           Range::at_least(0)},
          {"-restart", "Resume from this checkpoint file, or from the newest checkpoint in this directory",
           &o.restart},
          {"-restart_allow_changes",
           "With -restart: options that change the physics may differ from the checkpoint's (listed "
           "as warnings)",
           &o.allow_changes},
      });
  return o;
}

std::string options_text() {
  char *all = nullptr;
  FEDEM_PETSC(PetscOptionsGetAll(nullptr, &all));
  const std::string text = all ? all : "";
  FEDEM_PETSC(PetscFree(all));
  return text;
}

namespace {

// "-a 1 -b -c x,y" -> {a: "1", b: "", c: "x,y"}. A token is a name if it starts with '-' and is
// not a number (PETSc's own rule), so "-dem_gravity 0,0,-9.81" and "-x -1" parse as meant.
std::map<std::string, std::string> parse_options(const std::string &text) {
  std::map<std::string, std::string> out;
  std::string name;
  std::size_t p = 0;
  while (p < text.size()) {
    while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    const std::size_t q = text.find_first_of(" \t\n", p);
    const std::string tok = text.substr(p, q == std::string::npos ? std::string::npos : q - p);
    p = q == std::string::npos ? text.size() : q;
    if (tok.empty()) continue;
    const bool is_name =
        tok.size() > 1 && tok[0] == '-' && !std::isdigit(static_cast<unsigned char>(tok[1])) && tok[1] != '.';
    if (is_name) {
      name = tok.substr(1);
      out[name];
    } else if (!name.empty()) {
      std::string &v = out[name];
      v += (v.empty() ? "" : " ") + tok;
    }
  }
  return out;
}

// Options that only steer output and the run, not its results: they may change at a restart.
// The slab balancing is among them because results do not depend on the decomposition.
bool run_control_option(const std::string &name) {
  static const char *const exact[] = {"out_dir",
                                      "dem_steps",
                                      "dem_output_every",
                                      "dem_export_file",
                                      "restart",
                                      "restart_allow_changes",
                                      "help",
                                      "dem_balance_every",
                                      "dem_balance_tol",
                                      "dem_balance_weight",
                                      "fe_output",
                                      "memory_view",
                                      "version"};
  static const char *const prefixes[] = {"checkpoint_", "log",       "info",   "options_",
                                         "malloc",      "progress_", "history"};
  for (const char *e : exact)
    if (name == e) return true;
  for (const char *p : prefixes)
    if (name.compare(0, std::strlen(p), p) == 0) return true;
  return false;
}

// Equal as written, or as lists of numbers ("38e6" and "3.8e7").
bool same_value(const std::string &a, const std::string &b) {
  if (a == b) return true;
  auto numbers = [](const std::string &s, std::vector<double> &v) {
    std::size_t p = 0;
    while (p <= s.size()) {
      const std::size_t q = std::min(s.find(',', p), s.size());
      const std::string item = s.substr(p, q - p);
      char *end = nullptr;
      const double x = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size()) return false;
      v.push_back(x);
      p = q + 1;
    }
    return true;
  };
  std::vector<double> x, y;
  return numbers(a, x) && numbers(b, y) && x == y;
}

}  // namespace

std::vector<std::string> option_differences(const std::string &then_text, const std::string &now_text) {
  const auto then = parse_options(then_text), now = parse_options(now_text);
  std::vector<std::string> diffs;
  auto shown = [](const std::map<std::string, std::string> &m, const std::string &name) {
    const auto it = m.find(name);
    return it == m.end() ? std::string("not set") : it->second.empty() ? std::string("set") : it->second;
  };
  auto add = [&](const std::string &name) {
    diffs.push_back("-" + name + ": " + shown(now, name) + " now, " + shown(then, name) +
                    " in the checkpoint");
  };
  for (const auto &[name, value] : now) {
    if (run_control_option(name)) continue;
    const auto it = then.find(name);
    if (it == then.end() || !same_value(it->second, value)) add(name);
  }
  for (const auto &[name, value] : then)
    if (!run_control_option(name) && now.find(name) == now.end()) add(name);
  std::sort(diffs.begin(), diffs.end());
  return diffs;
}

}  // namespace fedem
