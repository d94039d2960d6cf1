// Which rank holds which part of a global order: the owners of keys in a parallel sort by key,
// and the even split of rows. A file written in rank order then lists its rows in global key
// order (particle id, node id) and does not depend on the number of ranks (io/checkpoint.hpp).
#pragma once
#include <mpi.h>

#include <cstdint>
#include <vector>

namespace fedem {

// Collective: for each of this rank's keys (unique over all ranks, any order), the rank that holds
// it in a sort by key: rank r gets a contiguous run of the global key order, after the lower
// ranks' runs, and about the same number of keys as the others. Splitters from weighted samples
// (64 per rank): O(n log n) local work, one small all-gather.
std::vector<int> key_owners(MPI_Comm comm, const std::vector<std::int64_t> &keys);

// The even split of `n` rows over the ranks: this rank's first row and count.
void even_rows(MPI_Comm comm, std::int64_t n, std::int64_t *first, std::int64_t *count);

}  // namespace fedem
