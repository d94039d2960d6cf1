// fedem: coupled finite-discrete element analysis of soil-structure interaction.
//   mpirun -np 2 fedem FILE.opts [-option value ...]
// FILE is a PETSc options file; options after it override it. `fedem -help` lists every option.
#include <mpi.h>
#include <petscsys.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/stop_signal.hpp"
#include "app/study.hpp"
#include "mpi/error.hpp"

static const char help[] =
    "fedem: coupled finite-discrete element (FE-DE) analysis of geogrid-reinforced soil.\n"
    "Usage: mpirun -np K fedem FILE.opts [-option value ...]\n\n";

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  fedem::set_command_line(argc, argv);  // as typed: a run stopped by a signal prints how to resume it
  // The first argument, if it is not an option, is the options file.
  std::string file;
  std::vector<char *> args(argv, argv + argc);
  if (argc > 1 && argv[1][0] != '-') {
    file = argv[1];
    args.erase(args.begin() + 1);
    FILE *fp = std::fopen(file.c_str(), "r");
    // Every rank checks for itself and reaches the same verdict: no collective is needed.
    if (!fp) {
      if (rank == 0)
        std::fprintf(stderr, "fedem: cannot read options file '%s': %s\n", file.c_str(),
                     std::strerror(errno));
      MPI_Finalize();
      return 1;
    }
    std::fclose(fp);
  }
  int nargs = static_cast<int>(args.size());
  args.push_back(nullptr);
  char **pargv = args.data();
  PetscErrorCode ierr = PetscInitialize(&nargs, &pargv, file.empty() ? nullptr : file.c_str(), help);
  if (ierr) {
    if (rank == 0) std::fprintf(stderr, "fedem: cannot start PETSc (bad options file '%s'?)\n", file.c_str());
    MPI_Finalize();
    return 1;
  }
  fedem::install_petsc_error_handler();
  int rc = 0;
  try {
    rc = fedem::run_fedem(PETSC_COMM_WORLD);
  } catch (const fedem::Error &e) {
    if (!e.collective()) {
      std::fprintf(stderr, "[rank %d] fedem: %s\n", rank, e.what());
      std::fflush(stderr);
      MPI_Abort(PETSC_COMM_WORLD, 1);
    }
    if (rank == 0) std::fprintf(stderr, "fedem: %s\n", e.what());
    rc = 1;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "[rank %d] fedem: %s\n", rank, e.what());
    std::fflush(stderr);
    MPI_Abort(PETSC_COMM_WORLD, 1);
  }
  PetscFinalize();
  MPI_Finalize();
  return rc;
}
