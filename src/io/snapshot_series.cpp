#include "io/snapshot_series.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "io/hdf5_file.hpp"

namespace fedem {

std::vector<SnapshotFile> existing_snapshots(const std::string &dir, const std::string &prefix,
                                             std::int64_t max_step, const std::string &dataset_a,
                                             const std::string &dataset_b) {
  std::vector<std::pair<long long, std::string>> found;
  const std::string head = prefix + "_";
  const std::size_t length = head.size() + 9 + 3;  // 9 digits, ".h5"
  std::error_code ec;
  for (const auto &e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() != length || name.compare(0, head.size(), head) != 0 ||
        name.compare(length - 3, 3, ".h5") != 0)
      continue;
    const std::string digits = name.substr(head.size(), 9);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    const long long step = std::stoll(digits);
    if (step <= max_step) found.push_back({step, name});
  }
  std::sort(found.begin(), found.end());
  std::vector<SnapshotFile> out;
  for (const auto &f : found) {
    Hdf5Reader r(MPI_COMM_SELF, dir + "/" + f.second);
    SnapshotFile s;
    s.file = f.second;
    int width = 0;
    if (r.ok() && r.attribute("/", "time", &s.time) && r.shape(dataset_a, &s.rows[0], &width) &&
        r.shape(dataset_b, &s.rows[1], &width))
      out.push_back(s);
  }
  return out;
}

}  // namespace fedem
