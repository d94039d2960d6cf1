// fedem: coupled finite-discrete element analysis of soil-structure interaction.
//   mpirun -np 2 fedem FILE.opts [-option value ...]
// FILE is a PETSc options file; options after it override it. `fedem -help` lists every option;
// `fedem` alone prints the usage and the decks in inputs/.
#include <mpi.h>
#include <petscsys.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "app/stop_signal.hpp"
#include "fedem_version.hpp"
#include "mpi/error.hpp"
#include "studies/registry.hpp"

namespace {

std::string usage() {
  return std::string("fedem ") + fedem::kVersion +
         ": coupled finite-discrete element (FE-DE) analysis of geogrid-reinforced soil.\n"
         "Usage: mpirun -np K fedem FILE.opts [-option value ...]\n"
         "       fedem -help       (every option, its default, unit and meaning)\n";
}

// The decks of the first of ./inputs and the source tree's inputs/ that exists, each with the
// first line of its opening comment.
std::string deck_list() {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string &dir : {std::string("inputs"), std::string(FEDEM_INPUTS_DIR)}) {
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<std::pair<std::string, std::string>> decks;
    for (const auto &e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() != ".opts") continue;
      std::ifstream in(e.path());
      std::string line, what;
      while (std::getline(in, line) && what.empty())
        if (line.rfind("# ", 0) == 0) what = line.substr(2);
      decks.emplace_back((fs::path(dir) / e.path().filename()).string(), what);
    }
    std::sort(decks.begin(), decks.end());
    std::string out = "\nDecks (run one with: mpirun -np 2 fedem DECK):\n";
    for (const auto &[name, what] : decks) out += "  " + name + "\n      " + what + "\n";
    return out;
  }
  return "";
}

}  // namespace

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (argc == 1) {  // nothing to run: say how, and what there is to run
    if (rank == 0)
      std::printf("%s\nStudies (-study NAME):\n%s%s", usage().c_str(), fedem::study_list().c_str(),
                  deck_list().c_str());
    MPI_Finalize();
    return 0;
  }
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
  // The options typed on the command line (their paths stay relative to the working directory).
  std::vector<std::string> typed;
  for (std::size_t k = 1; k < args.size(); ++k)
    if (args[k][0] == '-' && args[k][1] != '\0' && !std::isdigit(static_cast<unsigned char>(args[k][1])) &&
        args[k][1] != '.')
      typed.emplace_back(args[k]);
  int nargs = static_cast<int>(args.size());
  args.push_back(nullptr);
  char **pargv = args.data();
  const std::string help = usage() + "\n";
  PetscErrorCode ierr = PetscInitialize(&nargs, &pargv, file.empty() ? nullptr : file.c_str(), help.c_str());
  if (ierr) {
    if (rank == 0) std::fprintf(stderr, "fedem: cannot start PETSc (bad options file '%s'?)\n", file.c_str());
    MPI_Finalize();
    return 1;
  }
  fedem::install_petsc_error_handler();
  int rc = 0;
  try {
    rc = fedem::run_fedem(PETSC_COMM_WORLD, file, typed);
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
