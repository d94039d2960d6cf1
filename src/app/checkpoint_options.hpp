// The checkpoint and restart options (-checkpoint_*, -restart), and the check at a restart that
// the options which change the physics are those the checkpoint was written with.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

struct CheckpointOptions {
  std::int64_t every = 0;      // DE steps between checkpoints (and the last step); 0: none
  double minutes = 0;          // wall-clock minutes between checkpoints; 0: none
  std::int64_t keep = 0;       // keep the newest K checkpoints; 0: all
  std::string restart;         // a checkpoint file, or a directory (its newest checkpoint)
  bool allow_changes = false;  // physics options differing from the checkpoint's are warnings
};

// Reads the -checkpoint_* and -restart options (listed under -help). Range errors are collective.
CheckpointOptions read_checkpoint_options(MPI_Comm comm);

// The options in force (every rank holds the same database), as the text a checkpoint stores in
// its "options" dataset.
std::string options_text();

// The physics options that differ between the run that wrote `then_text` and this one
// (`now_text`, both as options_text() gives them), one entry each and sorted, for example
// "-dem_friction: 0.5 now, 0.68 in the checkpoint". Options that only steer output and the run
// (the out_dir, the step count, output and checkpoint options, the slab balancing, logging) may
// differ and are not listed; values are equal as written or as lists of numbers.
std::vector<std::string> option_differences(const std::string &then_text, const std::string &now_text);

}  // namespace fedem
