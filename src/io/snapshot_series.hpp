// The snapshot files an earlier run left in a directory, for a resumed run's XDMF series.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

struct SnapshotFile {
  std::string file;        // name within the directory
  double time = 0;         // its "time" attribute, s
  std::int64_t rows[2]{};  // rows of the two datasets asked for
};

// The files <dir>/<prefix>_<step, 9 digits>.h5 with step <= max_step, by step, that open and have a
// "time" attribute and both datasets. Not collective: the rank that writes the XDMF file calls it.
std::vector<SnapshotFile> existing_snapshots(const std::string &dir, const std::string &prefix,
                                             std::int64_t max_step, const std::string &dataset_a,
                                             const std::string &dataset_b);

}  // namespace fedem
