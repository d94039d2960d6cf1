// Moving data between ranks for checkpoints: one-off all-to-all exchanges, and the ranks that
// hold each key of a parallel sort by key, so that a file written in rank order lists its rows in
// global key order (particle id, node id) and does not depend on the number of ranks.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace fedem {

// A 64-bit integer (an id) travels in a buffer of doubles as its raw bits: unchanged whatever its
// size, where a conversion to double would round ids above 2^53.
inline double bits_as_double(std::int64_t v) {
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}
inline std::int64_t bits_as_int64(double d) {
  std::int64_t v;
  std::memcpy(&v, &d, sizeof v);
  return v;
}

// Collective: `send` holds this rank's blocks for ranks 0, 1, ... in order, counts[k] values for
// rank k; returns what every rank sent here, in rank order.
std::vector<double> exchange_all(MPI_Comm comm, const std::vector<double> &send,
                                 const std::vector<int> &counts);

// Collective: for each of this rank's keys (unique over all ranks, any order), the rank that holds
// it in a sort by key: rank r gets a contiguous run of the global key order, after the lower
// ranks' runs, and about the same number of keys as the others. Splitters from weighted samples
// (64 per rank): O(n log n) local work, one small all-gather.
std::vector<int> key_owners(MPI_Comm comm, const std::vector<std::int64_t> &keys);

// The even split of `n` rows over the ranks: this rank's first row and count.
void even_rows(MPI_Comm comm, std::int64_t n, std::int64_t *first, std::int64_t *count);

}  // namespace fedem
