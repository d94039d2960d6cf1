// The checkpoint file layer at np = 1, 2, 3: rows written in rank order read back at an even
// split; the parallel sort by key; and every kind of damage rejected on every rank with a
// message naming the file (collective errors, no hang).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <petscsys.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <set>

#include "io/checkpoint.hpp"
#include "mpi/error.hpp"
#include "mpi/sort_owners.hpp"

using namespace fedem;

namespace {

int rank_of() {
  int r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}
int size_of() {
  int s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

// A directory of its own per rank count (the np = 1, 2, 3 runs may run at the same time).
std::string scratch() {
  const std::string dir = "checkpoint_file_np" + std::to_string(size_of());
  if (rank_of() == 0) {
    std::string cmd = "mkdir -p " + dir;
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return dir;
}

// The collective error opening and reading `path` gives, or "" if none.
std::string error_reading(const std::string &path) {
  try {
    CheckpointReader r(PETSC_COMM_WORLD, path);
    const std::int64_t n = r.rows("g/big", 1);
    std::int64_t first = 0, count = 0;
    even_rows(PETSC_COMM_WORLD, n, &first, &count);
    std::vector<double> v;
    r.read("g/big", first, count, 1, v);
  } catch (const Error &e) {
    EXPECT_TRUE(e.collective()) << e.what();
    return e.what();
  }
  return "";
}

void copy_file(const std::string &from, const std::string &to, std::size_t bytes = ~std::size_t{0}) {
  std::ifstream in(from, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(to, std::ios::binary)
      .write(data.data(), static_cast<std::streamsize>(std::min(bytes, data.size())));
}

}  // namespace

TEST(CheckpointFile, RowsComeBackAtAnEvenSplit) {
  const std::string path = scratch() + "/round_trip.h5";
  const int rank = rank_of(), size = size_of();
  // Rank r writes r + 2 rows of 3 values: row k holds (k, 2k, 3k) globally.
  std::int64_t before = 0;
  for (int q = 0; q < rank; ++q) before += q + 2;
  std::vector<double> rows;
  std::vector<std::int64_t> ids;
  std::vector<int> small;
  for (int k = 0; k < rank + 2; ++k) {
    const double g = static_cast<double>(before + k);
    rows.insert(rows.end(), {g, 2 * g, 3 * g});
    ids.push_back(1000 + before + k);
    small.push_back(static_cast<int>(before + k) % 7);
  }
  {
    CheckpointWriter w(PETSC_COMM_WORLD, path, 42, 0.5);
    w.group("g");
    w.attribute("g", "answer", std::int64_t{7});
    w.attribute("g", "name", std::string("grains"));
    w.write("g/rows", rows, 3);
    w.write("g/ids", ids);
    w.write("g/small", small);
    w.write_text("g/text", rank == 0 ? "-dem_friction 0.68" : "ignored");
    EXPECT_GT(w.commit(), 0u);
  }
  CheckpointReader r(PETSC_COMM_WORLD, path);
  EXPECT_EQ(r.step(), 42);
  EXPECT_EQ(r.time(), 0.5);
  EXPECT_EQ(r.int_attribute("g", "answer"), 7);
  EXPECT_EQ(r.string_attribute("g", "name"), "grains");
  EXPECT_EQ(r.read_text("g/text"), "-dem_friction 0.68");
  const std::int64_t n = r.rows("g/rows", 3);
  EXPECT_EQ(n, static_cast<std::int64_t>(size) * (size + 3) / 2);
  std::int64_t first = 0, count = 0;
  even_rows(PETSC_COMM_WORLD, n, &first, &count);
  std::vector<double> got;
  std::vector<std::int64_t> got_ids;
  r.read("g/rows", first, count, 3, got);
  r.read("g/ids", first, count, 1, got_ids);
  for (std::int64_t k = 0; k < count; ++k) {
    EXPECT_EQ(got[3 * k + 2], 3.0 * (first + k));
    EXPECT_EQ(got_ids[k], 1000 + first + k);
  }
  // A dataset of the wrong width is a collective error naming it.
  try {
    r.rows("g/rows", 2);
    ADD_FAILURE() << "width not checked";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("dataset 'g/rows' has 3 values per row, not 2"), std::string::npos);
  }
}

TEST(CheckpointFile, DamageIsRejectedOnEveryRank) {
  const std::string dir = scratch();
  const std::string good = dir + "/good.h5";
  {
    std::vector<double> big(200000 / size_of(), 1.25);
    CheckpointWriter w(PETSC_COMM_WORLD, good, 3, 1e-3);
    w.write("g/big", big);
    w.commit();
  }
  EXPECT_EQ(error_reading(good), "");
  const std::string truncated = dir + "/truncated.h5", garbage = dir + "/garbage.h5", text = dir + "/text.h5",
                    version = dir + "/version.h5", killed = dir + "/killed.h5";
  if (rank_of() == 0) {
    std::ifstream in(good, std::ios::binary | std::ios::ate);
    const auto size = static_cast<std::size_t>(in.tellg());
    copy_file(good, truncated, size / 2);
    copy_file(good, garbage);
    std::fstream g(garbage, std::ios::binary | std::ios::in | std::ios::out);
    g.seekp(static_cast<std::streamoff>(size / 2));
    const std::string junk(512, '\x5a');
    g.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    std::ofstream(text) << "-dem_friction 0.68\n";
  }
  {
    Hdf5Writer h(PETSC_COMM_WORLD, version);
    h.attribute("/", "fedem_checkpoint_version", kCheckpointFormatVersion + 1);
    h.close();
  }
  {
    // A writer that never commits leaves only its temporary file (what a killed run leaves).
    CheckpointWriter w(PETSC_COMM_WORLD, killed, 9, 0.0);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  auto has = [](const std::string &msg, const std::string &part) {
    return msg.find(part) != std::string::npos
               ? ::testing::AssertionSuccess()
               : ::testing::AssertionFailure() << "'" << msg << "' lacks '" << part << "'";
  };
  EXPECT_TRUE(has(error_reading(dir + "/none.h5"), "checkpoint '" + dir + "/none.h5' does not exist"));
  EXPECT_TRUE(has(error_reading(truncated), "' is truncated: "));
  EXPECT_TRUE(has(error_reading(garbage), "is corrupt: dataset 'g/big' fails its checksum"));
  EXPECT_TRUE(has(error_reading(text), "is not an HDF5 file"));
  EXPECT_TRUE(has(error_reading(version),
                  "has format version " + std::to_string(kCheckpointFormatVersion + 1) +
                      "; this fedem reads version " + std::to_string(kCheckpointFormatVersion)));
  EXPECT_TRUE(has(error_reading(killed), "does not exist"));
  // The directory listing ignores temporary files and sorts by step.
  if (rank_of() == 0) {
    copy_file(good, dir + "/" + checkpoint_file_name(20));
    copy_file(good, dir + "/" + checkpoint_file_name(3));
    const auto found = list_checkpoints(dir);
    ASSERT_EQ(found.size(), 2u);
    EXPECT_EQ(found[0].first, 3);
    EXPECT_EQ(found[1].second, dir + "/ckpt_000000020.h5");
  }
  MPI_Barrier(PETSC_COMM_WORLD);
}

// Shares that are not an even split: one rank reads the whole dataset and the others nothing
// (what the DEM's contact records give when every record belongs to the first ids, early in a
// pluviation). Every rank must take the same path to the same reductions: the rank with the
// whole dataset once verified it alone, in another collective than the other ranks' (a hang, or
// a verdict from mismatched buffers). Then with a wrong checksum: rejected on every rank.
TEST(CheckpointFile, OneRanksShareIsTheWholeDataset) {
  const std::string dir = scratch();
  const std::string path = dir + "/one_share.h5", bad = dir + "/one_share_bad_checksum.h5";
  const int rank = rank_of(), size = size_of();
  std::vector<double> rows;
  if (rank == 0)
    for (int k = 0; k < 5; ++k) rows.insert(rows.end(), {1.0 * k, -2.0 * k});
  {
    CheckpointWriter w(PETSC_COMM_WORLD, path, 1, 0.0);
    w.write("records", rows, 2);
    w.commit();
  }
  if (rank == 0) {
    copy_file(path, bad);
    // The same file with another checksum attribute (HDF5 on this rank alone).
    const hid_t f = H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "records", H5P_DEFAULT);  // (H5Aopen_by_name cannot write)
    const hid_t a = H5Aopen(d, "checksum", H5P_DEFAULT);
    std::int64_t sum = 0;
    EXPECT_GE(H5Aread(a, H5T_NATIVE_INT64, &sum), 0);
    ++sum;
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT64, &sum), 0);
    H5Aclose(a);
    H5Dclose(d);
    H5Fclose(f);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  for (int holder : {0, size - 1}) {
    CheckpointReader r(PETSC_COMM_WORLD, path);
    const std::int64_t n = r.rows("records", 2);
    EXPECT_EQ(n, 5);
    std::vector<double> got;
    r.read("records", 0, rank == holder ? n : 0, 2, got);
    EXPECT_EQ(got.size(), rank == holder ? 10u : 0u);
    for (std::size_t k = 0; k < got.size() / 2; ++k) EXPECT_EQ(got[2 * k + 1], -2.0 * k);
    CheckpointReader rb(PETSC_COMM_WORLD, bad);
    try {
      rb.read("records", 0, rank == holder ? n : 0, 2, got);
      ADD_FAILURE() << "a wrong checksum was accepted (holder rank " << holder << ")";
    } catch (const Error &e) {
      EXPECT_TRUE(e.collective());
      EXPECT_NE(std::string(e.what()).find("is corrupt: dataset 'records' fails its checksum"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(CheckpointSort, EveryRankGetsAContiguousRunOfTheKeyOrder) {
  const int rank = rank_of(), size = size_of();
  std::mt19937_64 rng(99 + rank);
  // Uneven shares of sparse keys in random order (unique: item and rank in the low digits).
  const int n = 500 + 400 * rank;
  std::vector<std::int64_t> keys;
  for (int k = 0; k < n; ++k)
    keys.push_back(static_cast<std::int64_t>(rng() % 1000) * 1000000 + 8 * k + rank);
  const std::vector<int> owner = key_owners(PETSC_COMM_WORLD, keys);
  ASSERT_EQ(owner.size(), keys.size());
  // Every rank's keys, with their owners, everywhere.
  std::vector<std::int64_t> mine;
  for (std::size_t k = 0; k < keys.size(); ++k) mine.insert(mine.end(), {keys[k], owner[k]});
  int len = static_cast<int>(mine.size()), total = 0;
  std::vector<int> lens(size), disp(size);
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, PETSC_COMM_WORLD);
  for (int r = 0; r < size; ++r) disp[r] = total, total += lens[r];
  std::vector<std::int64_t> all(total);
  MPI_Allgatherv(mine.data(), len, MPI_INT64_T, all.data(), lens.data(), disp.data(), MPI_INT64_T,
                 PETSC_COMM_WORLD);
  std::vector<std::pair<std::int64_t, std::int64_t>> by_key;
  for (int k = 0; k < total; k += 2) by_key.emplace_back(all[k], all[k + 1]);
  std::sort(by_key.begin(), by_key.end());
  std::vector<std::int64_t> per_rank(size, 0);
  for (std::size_t k = 0; k < by_key.size(); ++k) {
    if (k > 0) {
      EXPECT_LE(by_key[k - 1].second, by_key[k].second) << "owners must ascend with the keys";
    }
    ASSERT_GE(by_key[k].second, 0);
    ASSERT_LT(by_key[k].second, size);
    ++per_rank[by_key[k].second];
  }
  // Balanced by the weighted samples.
  for (int r = 0; r < size; ++r) EXPECT_LT(per_rank[r], 1.2 * by_key.size() / size + 64) << "rank " << r;
}
