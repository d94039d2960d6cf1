// One-off all-to-all exchanges of doubles (set-up, restart, checkpoints): every rank sends a
// block to every rank, of sizes known only to the sender.
#pragma once
#include <mpi.h>

#include <vector>

namespace fedem {

// Collective: `send` holds this rank's blocks for ranks 0, 1, ... in order, counts[k] values for
// rank k; returns what every rank sent here, in rank order.
std::vector<double> exchange_all(MPI_Comm comm, const std::vector<double> &send,
                                 const std::vector<int> &counts);

}  // namespace fedem
