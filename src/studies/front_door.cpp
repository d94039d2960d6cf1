// The program's front door: app options (-out_dir, -study), then the chosen study.
#include <petscsys.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "app/study.hpp"
#include "fem/fe_options.hpp"
#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

struct AppOptions {
  std::string out_dir = "out";
  std::string study = "dem";
};

const std::vector<std::string> &study_names() {
  static const std::vector<std::string> names{"dem", "geogrid_tension", "heap", "pack", "footing"};
  return names;
}

PetscErrorCode read_app_options(MPI_Comm comm, AppOptions &o) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "fedem program options", "");
  PetscCall(opt_string(PetscOptionsObject, "-out_dir",
                       "Output directory (created if missing); {N} stands for -fe_grid_layers", &o.out_dir));
  PetscCall(opt_choice(PetscOptionsObject, "-study", "What to run", study_names(), &o.study));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void make_out_dir(MPI_Comm comm, const std::string &dir) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string err;
  if (rank == 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      err = "cannot create output directory '" + dir + "': " + (ec ? ec.message() : "not a directory") +
            " (-out_dir)";
  }
  check_collective(comm, err);
}

}  // namespace

std::string with_sheet_count(std::string path, int n) {
  for (std::size_t at = path.find("{N}"); at != std::string::npos; at = path.find("{N}", at))
    path.replace(at, 3, std::to_string(n));
  return path;
}

int run_fedem(MPI_Comm comm) {
  AppOptions app;
  FEDEM_PETSC_ALL(read_app_options(comm, app));
  OptionErrors().throw_if_any();
  if (app.out_dir.find("{N}") != std::string::npos) {  // the FE options check the value itself
    PetscInt n = FeOptions{}.grid_layers;
    FEDEM_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-fe_grid_layers", &n, nullptr));
    app.out_dir = with_sheet_count(app.out_dir, static_cast<int>(n));
  }
  PetscBool help = PETSC_FALSE;
  FEDEM_PETSC(PetscOptionsHasHelp(nullptr, &help));  // -help or -h, as PETSc itself reads them
  StudyContext ctx{comm, app.out_dir, help == PETSC_TRUE};
  if (ctx.help) {  // every study lists its options
    run_dem_study(ctx);
    run_geogrid_tension_study(ctx);
    run_heap_study(ctx);
    run_pack_study(ctx);
    run_footing_study(ctx);
    return 0;
  }
  make_out_dir(comm, app.out_dir);
  if (app.study == "dem") run_dem_study(ctx);
  if (app.study == "geogrid_tension") run_geogrid_tension_study(ctx);
  if (app.study == "heap") run_heap_study(ctx);
  if (app.study == "pack") run_pack_study(ctx);
  if (app.study == "footing") run_footing_study(ctx);
  return 0;
}

}  // namespace fedem
