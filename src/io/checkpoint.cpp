#include "io/checkpoint.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fedem_version.hpp"
#include "mpi/error.hpp"

namespace fedem {

namespace {

constexpr const char *kVersionAttribute = "fedem_checkpoint_version";
constexpr const char *kChecksumAttribute = "checksum";

// splitmix64's finaliser: a cheap, well-mixing 64-bit hash step.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Sum over rows [first, first + count) of hash(row index, row bytes), mod 2^64. A sum, so the
// ranks' partial sums add up to the same value however the rows were split.
std::uint64_t rows_checksum(const void *data, std::size_t row_bytes, std::int64_t first, std::int64_t count) {
  const auto *p = static_cast<const unsigned char *>(data);
  std::uint64_t sum = 0;
  for (std::int64_t r = 0; r < count; ++r, p += row_bytes) {
    std::uint64_t h = mix64(static_cast<std::uint64_t>(first + r) ^ 0x632be59bd9b4e019ULL);
    std::size_t b = 0;
    for (; b + 8 <= row_bytes; b += 8) {
      std::uint64_t word;
      std::memcpy(&word, p + b, 8);
      h = mix64(h ^ word);
    }
    if (b < row_bytes) {
      std::uint64_t word = 0;
      std::memcpy(&word, p + b, row_bytes - b);
      h = mix64(h ^ word ^ (static_cast<std::uint64_t>(row_bytes - b) << 56));
    }
    sum += h;
  }
  return sum;
}

std::int64_t as_int64(std::uint64_t v) {
  std::int64_t s;
  std::memcpy(&s, &v, sizeof s);
  return s;
}

int comm_rank(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

std::uint64_t little_endian_u64(const unsigned char *p) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

// What is wrong with `path` as a file HDF5 could read whole ("" if nothing): it must exist, be
// readable, start with the HDF5 signature and be as long as its superblock says. HDF5 itself
// only says that it cannot open a truncated file, not why.
std::string file_problem(const std::string &path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT ? "does not exist" : std::string("cannot be read: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  FILE *fp = std::fopen(path.c_str(), "rb");
  if (!fp) return std::string("cannot be read: ") + std::strerror(errno);
  unsigned char sb[64] = {0};
  const std::size_t got = std::fread(sb, 1, sizeof sb, fp);
  std::fclose(fp);
  static const unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (got < 8 || std::memcmp(sb, kSignature, 8) != 0)
    return "is not an HDF5 file (" + std::to_string(st.st_size) + " bytes without the HDF5 signature)";
  // The end-of-file address in the superblock (format spec, "Superblock"): versions 2 and 3 keep
  // it after the base and extension addresses, versions 0 and 1 after the base and free-space
  // addresses; only 8-byte addresses are handled (what HDF5 writes on 64-bit machines).
  const int version = sb[8];
  std::size_t eof_at = 0;
  if ((version == 2 || version == 3) && sb[9] == 8) eof_at = 12 + 16;
  if (version == 0 && sb[13] == 8) eof_at = 24 + 16;
  if (version == 1 && sb[13] == 8) eof_at = 28 + 16;
  if (eof_at > 0 && got >= eof_at + 8) {
    const std::uint64_t base_at = eof_at - 16;
    const std::uint64_t end = little_endian_u64(sb + eof_at) + little_endian_u64(sb + base_at);
    if (static_cast<std::uint64_t>(st.st_size) < end)
      return "is truncated: " + std::to_string(st.st_size) + " of its " + std::to_string(end) + " bytes";
  }
  return "";
}

}  // namespace

std::string checkpoint_file_name(std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt_%09lld.h5", static_cast<long long>(step));
  return name;
}

std::vector<std::pair<std::int64_t, std::string>> list_checkpoints(const std::string &dir) {
  std::vector<std::pair<std::int64_t, std::string>> out;
  DIR *d = ::opendir(dir.c_str());
  if (!d) return out;
  while (const dirent *e = ::readdir(d)) {
    const std::string name = e->d_name;
    // ckpt_<digits>.h5 exactly: a "....h5.tmp" is a checkpoint being written (or killed).
    if (name.size() < 9 || name.compare(0, 5, "ckpt_") != 0 || name.compare(name.size() - 3, 3, ".h5") != 0)
      continue;
    const std::string digits = name.substr(5, name.size() - 8);
    if (digits.empty() || digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    out.emplace_back(std::stoll(digits), dir + "/" + name);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

CheckpointWriter::CheckpointWriter(MPI_Comm comm, const std::string &path, std::int64_t step, double time)
    : comm_(comm), h5_(comm, path, Hdf5WriterOptions{true, true}), step_(step) {
  if (const char *hook = std::getenv("FEDEM_TEST_CHECKPOINT_ABORT")) abort_step_ = std::atoll(hook);
  h5_.attribute("/", kVersionAttribute, kCheckpointFormatVersion);
  h5_.attribute("/", "fedem_version", std::string(kVersion));
  h5_.attribute("/", "step", step);
  h5_.attribute("/", "time", time);
}

template <class T>
void CheckpointWriter::write_rows(const std::string &name, const std::vector<T> &rows, int width) {
  const std::int64_t mine = static_cast<std::int64_t>(rows.size()) / width;
  std::int64_t before = 0;
  MPI_Exscan(&mine, &before, 1, MPI_INT64_T, MPI_SUM, comm_);
  if (comm_rank(comm_) == 0) before = 0;
  std::uint64_t local = rows_checksum(rows.data(), sizeof(T) * width, before, mine), sum = 0;
  MPI_Allreduce(&local, &sum, 1, MPI_UINT64_T, MPI_SUM, comm_);
  h5_.write(name, rows, width);
  h5_.attribute(name, kChecksumAttribute, as_int64(sum));
  if (++datasets_ == 6 && step_ == abort_step_) {
    std::fflush(stdout);
    std::raise(SIGKILL);
  }
}

void CheckpointWriter::write(const std::string &name, const std::vector<double> &rows, int width) {
  write_rows(name, rows, width);
}
void CheckpointWriter::write(const std::string &name, const std::vector<std::int64_t> &rows, int width) {
  write_rows(name, rows, width);
}
void CheckpointWriter::write(const std::string &name, const std::vector<int> &rows, int width) {
  write_rows(name, rows, width);
}
void CheckpointWriter::write_text(const std::string &name, const std::string &text) {
  write_rows(name, comm_rank(comm_) == 0 ? std::vector<char>(text.begin(), text.end()) : std::vector<char>(),
             1);
}

std::uint64_t CheckpointWriter::commit() {
  h5_.close();
  std::uint64_t bytes = 0;
  if (comm_rank(comm_) == 0) {
    struct stat st;
    if (::stat(h5_.path().c_str(), &st) == 0) bytes = static_cast<std::uint64_t>(st.st_size);
  }
  MPI_Bcast(&bytes, 1, MPI_UINT64_T, 0, comm_);
  return bytes;
}

CheckpointReader::CheckpointReader(MPI_Comm comm, const std::string &path) : comm_(comm), path_(path) {
  check(comm_rank(comm_) == 0 ? file_problem(path_) : "");
  h5_ = std::make_unique<Hdf5Reader>(comm_, path_);
  check(h5_->ok() ? "" : "is corrupt: HDF5 cannot open it");
  std::int64_t version = 0;
  const bool has_version = h5_->attribute("/", kVersionAttribute, &version);
  check(has_version ? ""
                    : (h5_->damaged() ? "is corrupt: HDF5 cannot read its header"
                                      : "is not a fedem checkpoint (an HDF5 file without the attribute " +
                                            std::string(kVersionAttribute) + ")"));
  check(version == kCheckpointFormatVersion
            ? ""
            : "has format version " + std::to_string(version) + "; this fedem reads version " +
                  std::to_string(kCheckpointFormatVersion));
  step_ = int_attribute("/", "step");
  time_ = real_attribute("/", "time");
}

std::string CheckpointReader::missing(const std::string &what) const {
  return h5_->damaged() ? "is corrupt: HDF5 cannot read " + what : "is incomplete: it has no " + what;
}

void CheckpointReader::check(const std::string &problem) const {
  std::string message;
  if (!problem.empty()) message = "checkpoint '" + path_ + "' " + problem;
  check_collective(comm_, message);
}

std::int64_t CheckpointReader::int_attribute(const std::string &object, const std::string &name) const {
  std::int64_t v = 0;
  check(h5_->attribute(object, name, &v) ? "" : missing("attribute '" + name + "' of '" + object + "'"));
  return v;
}

double CheckpointReader::real_attribute(const std::string &object, const std::string &name) const {
  double v = 0;
  check(h5_->attribute(object, name, &v) ? "" : missing("attribute '" + name + "' of '" + object + "'"));
  return v;
}

std::string CheckpointReader::string_attribute(const std::string &object, const std::string &name) const {
  std::string v;
  check(h5_->attribute(object, name, &v) ? "" : missing("attribute '" + name + "' of '" + object + "'"));
  return v;
}

std::int64_t CheckpointReader::rows(const std::string &name, int width) const {
  std::int64_t n = 0;
  int w = 0;
  const bool ok = h5_->shape(name, &n, &w);
  check(!ok ? missing("dataset '" + name + "'")
            : (w != width ? "does not fit this fedem: dataset '" + name + "' has " + std::to_string(w) +
                                " values per row, not " + std::to_string(width) +
                                " (written by another version of fedem, or corrupt)"
                          : ""));
  return n;
}

template <class T>
void CheckpointReader::read_rows(const std::string &name, std::int64_t first, std::int64_t count, int width,
                                 T *out) const {
  const std::int64_t total = rows(name, width);
  std::int64_t stored = 0;
  check(h5_->attribute(name, kChecksumAttribute, &stored) ? ""
                                                          : missing("checksum of dataset '" + name + "'"));
  const bool ok = h5_->read(name, first, count, width, out);
  check(ok ? "" : "is corrupt: dataset '" + name + "' cannot be read");
  const std::uint64_t mine = rows_checksum(out, sizeof(T) * width, first, count);
  // One reduction on every rank, whatever its share: [rows read, checksum, ranks that read less
  // than all]. Which verdict applies is decided from its result, the same on every rank: a rank
  // whose share happens to be the whole dataset (every contact record in the first ids' share)
  // must not take another path than the ranks that read nothing.
  std::uint64_t local[3] = {static_cast<std::uint64_t>(count), mine, count == total ? 0u : 1u},
                global[3] = {0, 0, 0};
  MPI_Allreduce(local, global, 3, MPI_UINT64_T, MPI_SUM, comm_);
  bool damaged = false;
  if (global[2] == 0)  // every rank read all of a small dataset: each verifies its own copy
    damaged = as_int64(mine) != stored;
  else if (global[0] == static_cast<std::uint64_t>(total))  // the shares make up the dataset
    damaged = as_int64(global[1]) != stored;
  check(damaged ? "is corrupt: dataset '" + name + "' fails its checksum" : "");
}

void CheckpointReader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                            std::vector<double> &out) const {
  out.resize(static_cast<std::size_t>(count) * width);
  read_rows(name, first, count, width, out.data());
}
void CheckpointReader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                            std::vector<std::int64_t> &out) const {
  out.resize(static_cast<std::size_t>(count) * width);
  read_rows(name, first, count, width, out.data());
}
void CheckpointReader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                            std::vector<int> &out) const {
  out.resize(static_cast<std::size_t>(count) * width);
  read_rows(name, first, count, width, out.data());
}
void CheckpointReader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                            double *out) const {
  read_rows(name, first, count, width, out);
}

std::string CheckpointReader::read_text(const std::string &name) const {
  std::vector<char> text(static_cast<std::size_t>(rows(name, 1)));
  read_rows(name, 0, static_cast<std::int64_t>(text.size()), 1, text.data());
  return std::string(text.begin(), text.end());
}

}  // namespace fedem
