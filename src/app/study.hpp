// What a study is given to run in: the communicator, the output directory as -out_dir gave it
// and whether this is a -help run (a study then only reads its options, so that their help is
// printed, and returns). The studies themselves and the table that names them are in
// src/studies/; this layer knows none of them.
#pragma once
#include <mpi.h>

#include <string>

namespace fedem {

struct StudyContext {
  MPI_Comm comm;
  // -out_dir as given; "{N}" in it stands for the number of geogrid sheets, which the study
  // knows (studies/common/sheet_count.hpp). The study creates it (StudyFrame, make_out_dir).
  std::string out_dir;
  bool help = false;
};

// Collective: creates `dir` (and its parents) on rank 0; a failure is a collective error naming
// -out_dir.
void make_out_dir(MPI_Comm comm, const std::string &dir);

}  // namespace fedem
