// Point-to-point exchange of buffers with the two neighbouring slabs (left = rank-1,
// right = rank+1; MPI_PROC_NULL at the ends). The data packs itself into the send buffers; this
// only moves them.
#pragma once
#include <mpi.h>

#include <vector>

namespace fedem {

struct NeighborBuffers {
  std::vector<double> send[2], recv[2];  // [0] = left neighbour, [1] = right neighbour
};

// Exchanges send[s] with the neighbour on side s. When `sizes_known` the receive buffers must
// already have the right size (a fixed plan, e.g. the per-step ghost refresh); otherwise the sizes
// are exchanged first and the receive buffers resized.
void exchange_with_neighbors(MPI_Comm comm, int left, int right, NeighborBuffers &buf, bool sizes_known);

}  // namespace fedem
