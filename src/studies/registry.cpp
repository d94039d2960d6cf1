#include "studies/registry.hpp"

#include <algorithm>

namespace fedem {

// One line per study: its -study name (the entry point is run_<name>_study) and one line of help.
#define FEDEM_STUDIES(X)                                                                                   \
  X(dem, "particles from a text file or a packing, or a checkpoint resumed, run to -dem_steps")            \
  X(geogrid_tension, "one SS-0 geogrid sheet pulled to -tension_strain (FE only)")                         \
  X(heap, "particles dropped on a geogrid strip clamped at both ends (coupled), run to -dem_steps")        \
  X(pack, "the multilayer gravitational packing with its geogrid sheets, saved to -pack_file")             \
  X(footing, "a strip footing loaded in increments to failure on a packing (-pack_file, made if missing)") \
  X(shear, "the direct-shear test: a two-part box consolidated, then sheared at a constant rate")

#define FEDEM_DECLARE_STUDY(name, help) void run_##name##_study(const StudyContext &ctx);
FEDEM_STUDIES(FEDEM_DECLARE_STUDY)
#undef FEDEM_DECLARE_STUDY

const std::vector<StudyEntry> &study_registry() {
#define FEDEM_STUDY_ROW(name, help) {#name, help, run_##name##_study},
  static const std::vector<StudyEntry> table{FEDEM_STUDIES(FEDEM_STUDY_ROW)};
#undef FEDEM_STUDY_ROW
  return table;
}

std::string study_list() {
  std::string out;
  for (const StudyEntry &s : study_registry()) {
    std::string name = s.name;
    name.resize(std::max<std::size_t>(name.size() + 1, 17), ' ');
    out += "  " + name + s.help + "\n";
  }
  return out;
}

}  // namespace fedem
