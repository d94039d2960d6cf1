// The studies fedem runs (selected by -study). Each reads its own options (only printing their
// help when ctx.help), runs, and writes <out_dir>/summary.json.
#pragma once
#include <mpi.h>

#include <string>

namespace fedem {

struct StudyContext {
  MPI_Comm comm;
  std::string out_dir;
  bool help = false;
};

void run_dem_study(const StudyContext &ctx);
void run_geogrid_tension_study(const StudyContext &ctx);  // one SS-0 sheet pulled to 2 % strain
void run_heap_study(const StudyContext &ctx);             // particles on a clamped geogrid strip (coupled)
void run_pack_study(const StudyContext &ctx);             // the multilayer gravitational packing
void run_footing_study(const StudyContext &ctx);          // the strip footing (the paper's study A)
void run_shear_study(const StudyContext &ctx);            // the direct-shear test (the paper's study C)

// `path` with every "{N}" replaced by `n` (the number of geogrid sheets, -fe_grid_layers): one
// output directory or packing per reinforcement from one deck.
std::string with_sheet_count(std::string path, int n);

// Runs the program: app options, then the chosen study. Returns the exit code.
int run_fedem(MPI_Comm comm);

}  // namespace fedem
