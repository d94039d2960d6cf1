// The program's front door: the app options (-out_dir, -study), then the chosen study from the
// table of registry.cpp.
#include <petscsys.h>

#include <algorithm>

#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "studies/registry.hpp"

namespace fedem {

namespace {

struct AppOptions {
  std::string out_dir = "out";
  std::string study = "dem";
};

PetscErrorCode read_app_options(MPI_Comm comm, AppOptions &o) {
  PetscFunctionBeginUser;
  std::vector<std::string> names;
  for (const StudyEntry &s : study_registry()) names.push_back(s.name);
  PetscOptionsBegin(comm, "", "fedem program options", "");
  PetscCall(opt_string(PetscOptionsObject, "-out_dir",
                       "Output directory (created if missing); {N} stands for -fe_grid_layers", &o.out_dir));
  PetscCall(opt_choice(PetscOptionsObject, "-study", "What to run (the studies are listed above)", names,
                       &o.study));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

int run_fedem(MPI_Comm comm) {
  PetscBool help = PETSC_FALSE;
  FEDEM_PETSC(PetscOptionsHasHelp(nullptr, &help));  // -help or -h, as PETSc itself reads them
  if (help == PETSC_TRUE) FEDEM_PETSC(PetscPrintf(comm, "Studies (-study NAME):\n%s", study_list().c_str()));
  AppOptions app;
  FEDEM_PETSC_ALL(read_app_options(comm, app));
  OptionErrors().throw_if_any();
  StudyContext ctx{comm, app.out_dir, help == PETSC_TRUE};
  const std::vector<StudyEntry> &studies = study_registry();
  if (ctx.help) {  // every study lists its options
    for (const StudyEntry &s : studies) s.run(ctx);
    return 0;
  }
  const auto it =
      std::find_if(studies.begin(), studies.end(), [&](const StudyEntry &s) { return app.study == s.name; });
  it->run(ctx);  // opt_choice accepts only the names of the table
  return 0;
}

}  // namespace fedem
