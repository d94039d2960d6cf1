// The program's front door: the app options (-out_dir, -study, -data_dir), the options file's
// input paths, then the chosen study from the table of registry.cpp.
//
// Paths: an input file an options file names (-dem_particles_file, -pack_file) is relative to that
// file's folder, or to -data_dir when one is given, so a deck runs from any working directory.
// Paths typed on the command line, -out_dir and the files a run writes beside it
// (-dem_export_file) are relative to the working directory.
#include <petscsys.h>

#include <algorithm>
#include <filesystem>

#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "studies/registry.hpp"

namespace fedem {

namespace {

struct AppOptions {
  std::string out_dir = "out";
  std::string study = "dem";
  std::string data_dir;  // "": the options file's folder
};

// The options that name an input file, which an options file gives relative to its folder.
const char *const kInputPathOptions[] = {"-dem_particles_file", "-pack_file"};

// Rewrites the relative input paths the options file gave (not those typed on the command line)
// against `base`. Reads the values through PetscOptionsLeftGet, which does not mark them used, so
// an option no module reads is still an unknown option.
void resolve_deck_paths(const std::string &base, const std::vector<std::string> &typed) {
  PetscInt n = 0;
  char **names = nullptr, **values = nullptr;
  FEDEM_PETSC(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::vector<std::pair<std::string, std::string>> set;
  for (PetscInt k = 0; k < n; ++k) {
    const std::string name = std::string("-") + names[k];
    const bool input = std::find(std::begin(kInputPathOptions), std::end(kInputPathOptions), name) !=
                       std::end(kInputPathOptions);
    if (!input || values[k] == nullptr || values[k][0] == '\0' || values[k][0] == '/') continue;
    if (std::find(typed.begin(), typed.end(), name) != typed.end()) continue;
    set.emplace_back(name, (std::filesystem::path(base) / values[k]).lexically_normal().string());
  }
  FEDEM_PETSC(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  for (const auto &[name, path] : set) FEDEM_PETSC(PetscOptionsSetValue(nullptr, name.c_str(), path.c_str()));
}

AppOptions read_app_options(MPI_Comm comm) {
  AppOptions o;
  Choices names;
  for (const StudyEntry &s : study_registry()) names.push_back(s.name);
  read_options(
      comm, "fedem program options",
      {
          {"-out_dir", "Output directory (created if missing); {N} stands for -fe_grid_layers", &o.out_dir},
          {"-study", "What to run (the studies are listed above)", &o.study, names},
          {"-data_dir",
           "Folder the options file's input paths (-dem_particles_file, -pack_file) are relative to "
           "(default: the options file's own folder)",
           &o.data_dir},
      });
  return o;
}

}  // namespace

int run_fedem(MPI_Comm comm, const std::string &deck, const std::vector<std::string> &typed) {
  PetscBool help = PETSC_FALSE;
  FEDEM_PETSC(PetscOptionsHasHelp(nullptr, &help));  // -help or -h, as PETSc itself reads them
  if (help == PETSC_TRUE) FEDEM_PETSC(PetscPrintf(comm, "Studies (-study NAME):\n%s", study_list().c_str()));
  const AppOptions app = read_app_options(comm);
  if (!deck.empty() || !app.data_dir.empty()) {
    const std::string base =
        !app.data_dir.empty() ? app.data_dir : std::filesystem::path(deck).parent_path().string();
    resolve_deck_paths(base.empty() ? "." : base, typed);
  }
  StudyContext ctx{comm, app.out_dir, help == PETSC_TRUE};
  const std::vector<StudyEntry> &studies = study_registry();
  if (ctx.help) {  // every study lists its options
    for (const StudyEntry &s : studies) s.run(ctx);
    return 0;
  }
  const auto it =
      std::find_if(studies.begin(), studies.end(), [&](const StudyEntry &s) { return app.study == s.name; });
  it->run(ctx);  // the -study row accepts only the names of the table
  return 0;
}

}  // namespace fedem
