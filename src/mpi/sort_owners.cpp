#include "mpi/sort_owners.hpp"

#include <algorithm>
#include <climits>
#include <utility>

#include "mpi/bit_cast.hpp"

namespace fedem {

std::vector<int> key_owners(MPI_Comm comm, const std::vector<std::int64_t> &keys) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  std::vector<int> owner(keys.size(), 0);
  if (size == 1) return owner;
  std::vector<std::int64_t> sorted(keys);
  std::sort(sorted.begin(), sorted.end());

  // Each sample stands for the keys up to the next one, so a rank holding more keys pulls the
  // splitters its way in proportion.
  constexpr std::size_t kSamples = 64;
  const std::size_t n = sorted.size(), ns = std::min(n, kSamples);
  std::vector<double> mine;  // (key bits, weight) pairs
  for (std::size_t s = 0; s < ns; ++s) {
    mine.push_back(bits_as_double(sorted[n * s / ns]));
    mine.push_back(static_cast<double>(n * (s + 1) / ns - n * s / ns));
  }
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(size), disp(size);
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int k = 0; k < size; ++k) disp[k] = total, total += lens[k];
  std::vector<double> all(total);
  MPI_Allgatherv(mine.data(), len, MPI_DOUBLE, all.data(), lens.data(), disp.data(), MPI_DOUBLE, comm);
  std::vector<std::pair<std::int64_t, double>> samples;
  double weight = 0;
  for (int k = 0; k < total; k += 2) {
    samples.emplace_back(bits_as_int64(all[k]), all[k + 1]);
    weight += all[k + 1];
  }
  std::sort(samples.begin(), samples.end());
  // Rank r takes the keys in [split[r - 1], split[r]).
  std::vector<std::int64_t> split;
  double cum = 0;
  std::size_t s = 0;
  for (int r = 1; r < size; ++r) {
    const double target = weight * r / size;
    while (s < samples.size() && cum + samples[s].second <= target) cum += samples[s++].second;
    split.push_back(s < samples.size() ? samples[s].first : INT64_MAX);
  }
  for (std::size_t k = 0; k < keys.size(); ++k)
    owner[k] = static_cast<int>(std::upper_bound(split.begin(), split.end(), keys[k]) - split.begin());
  return owner;
}

void even_rows(MPI_Comm comm, std::int64_t n, std::int64_t *first, std::int64_t *count) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const std::int64_t a = n * rank / size, b = n * (rank + 1) / size;
  *first = a;
  *count = b - a;
}

}  // namespace fedem
