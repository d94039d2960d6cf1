// The table of studies (-study NAME): the front door dispatches through it, and the -study choice
// list, the -help listing and the usage text come from it, so a study named here is a study
// everywhere. A study is one file (or folder) with an entry point
//   void run_NAME_study(const StudyContext &ctx);
// that reads its options (only printing their help when ctx.help), runs, and writes
// <out_dir>/summary.json; dem_study.cpp is the shortest to copy. Registering it is one line in
// registry.cpp.
#pragma once
#include <mpi.h>

#include <string>
#include <vector>

#include "app/study.hpp"

namespace fedem {

struct StudyEntry {
  const char *name;  // the -study value
  const char *help;  // one line for -help and the usage text
  void (*run)(const StudyContext &ctx);
};

// Every study, in the order -help lists them.
const std::vector<StudyEntry> &study_registry();

// Runs the program: the app options (-out_dir, -study, -data_dir), the input paths of the options
// file `deck` ("" for none) made relative to its folder, then the chosen study. `typed`: the
// options given on the command line, whose paths stay as they are. Returns the exit code.
int run_fedem(MPI_Comm comm, const std::string &deck, const std::vector<std::string> &typed);

// "  dem               particles from a text file ..." one line per study, for the usage text.
std::string study_list();

}  // namespace fedem
