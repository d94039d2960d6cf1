// fedem checkpoint files: one HDF5 file per checkpoint, written collectively by all ranks and read
// back at any rank count.
//
// Layout (format version kCheckpointFormatVersion):
//   /            attributes fedem_checkpoint_version, fedem_version, step, time
//   /options     the options in force, as text (app/checkpoint_options)
//   /<module>/   one group per module: "dem" (app/dem_checkpoint.hpp), and in a coupled run
//                "coupled" (the FE and the coupling's state, app/coupled_checkpoint.hpp)
// Distributed data are written as rows sorted by a global key (particle id, node id; see
// mpi/sort_owners.hpp), so the file does not depend on the rank count, and every reader takes an
// even share of the rows (even_rows) and sends them where they belong.
//
// Integrity:
//   - written to "<path>.tmp", flushed, fsynced and renamed: a run killed at any moment leaves
//     the previous checkpoint complete, and a file with the final name is always whole;
//   - HDF5 1.8+ object headers carry checksums of the metadata; every dataset carries a
//     "checksum" attribute, the sum (mod 2^64) over its rows of a hash of (row index, row bytes),
//     which a reader recomputes from its share of the rows and sums over the ranks (a sum, so it
//     does not depend on how the rows were split);
//   - a missing, truncated, corrupt or wrong-version file is a collective fedem::Error naming the
//     file and what is wrong, on every rank at the same point: no rank is left in a collective.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/hdf5_file.hpp"

namespace fedem {

// Bump when a dataset changes meaning or layout: a reader refuses any other version.
constexpr std::int64_t kCheckpointFormatVersion =
    3;  // 2: the coupled section holds the FE relaxation's state; 3: the DEM section its bodies

// "ckpt_000001000.h5": zero-padded, so that names sort like steps.
std::string checkpoint_file_name(std::int64_t step);
// The checkpoint files (ckpt_<step>.h5, not the .tmp of one being written) in `dir`, by ascending
// step, as (step, path). Not collective: one rank looks.
std::vector<std::pair<std::int64_t, std::string>> list_checkpoints(const std::string &dir);

class CheckpointWriter {
 public:
  // Collective: creates <path>.tmp with the header.
  CheckpointWriter(MPI_Comm comm, const std::string &path, std::int64_t step, double time);
  MPI_Comm comm() const { return comm_; }

  // Collective: a dataset of rows, `width` values each; this rank's rows follow the lower ranks'.
  void write(const std::string &name, const std::vector<double> &rows, int width = 1);
  void write(const std::string &name, const std::vector<std::int64_t> &rows, int width = 1);
  void write(const std::string &name, const std::vector<int> &rows, int width = 1);
  // Collective: rank 0's text (the other ranks' is ignored).
  void write_text(const std::string &name, const std::string &text);
  void group(const std::string &name) { h5_.group(name); }
  // Collective, the same value on every rank.
  void attribute(const std::string &object, const std::string &name, double v) {
    h5_.attribute(object, name, v);
  }
  void attribute(const std::string &object, const std::string &name, std::int64_t v) {
    h5_.attribute(object, name, v);
  }
  void attribute(const std::string &object, const std::string &name, const std::string &v) {
    h5_.attribute(object, name, v);
  }
  // Collective: flushes, fsyncs and renames the file into place; returns its size in bytes.
  std::uint64_t commit();

 private:
  template <class T>
  void write_rows(const std::string &name, const std::vector<T> &rows, int width);
  MPI_Comm comm_;
  Hdf5Writer h5_;
  std::int64_t step_;
  // Test hook: FEDEM_TEST_CHECKPOINT_ABORT=<step> makes every rank SIGKILL itself half-way
  // through that step's checkpoint (after six datasets), as a killed job would.
  std::int64_t abort_step_ = -1;
  int datasets_ = 0;
};

class CheckpointReader {
 public:
  // Collective: checks that `path` exists and is a complete HDF5 file (on rank 0, before HDF5
  // sees it), opens it on every rank and checks it is a fedem checkpoint of this format version.
  CheckpointReader(MPI_Comm comm, const std::string &path);
  MPI_Comm comm() const { return comm_; }
  const std::string &path() const { return path_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }

  // Every method below is collective and throws a collective fedem::Error naming the file if
  // what it reads is missing, of the wrong shape or damaged.
  bool has(const std::string &object) const { return h5_->has(object); }
  std::int64_t int_attribute(const std::string &object, const std::string &name) const;
  double real_attribute(const std::string &object, const std::string &name) const;
  std::string string_attribute(const std::string &object, const std::string &name) const;
  // Global rows of a dataset, which must have `width` values per row.
  std::int64_t rows(const std::string &name, int width) const;
  // Rows [first, first + count) into `out` (resized). The dataset's checksum is verified when
  // the ranks' shares together are the whole dataset (even_rows), or when each rank reads all.
  void read(const std::string &name, std::int64_t first, std::int64_t count, int width,
            std::vector<double> &out) const;
  void read(const std::string &name, std::int64_t first, std::int64_t count, int width,
            std::vector<std::int64_t> &out) const;
  void read(const std::string &name, std::int64_t first, std::int64_t count, int width,
            std::vector<int> &out) const;
  // Into count * width doubles at `out` (for arrays of small structs of doubles).
  void read(const std::string &name, std::int64_t first, std::int64_t count, int width, double *out) const;
  std::string read_text(const std::string &name) const;  // every rank reads all of it
  // Every rank calls it with its own finding ("" if none): a collective Error "checkpoint 'path'
  // <problem>" if any rank found one.
  void check(const std::string &problem) const;

 private:
  std::string missing(const std::string &what) const;  // "is incomplete ..." or "is corrupt ..."
  template <class T>
  void read_rows(const std::string &name, std::int64_t first, std::int64_t count, int width, T *out) const;
  MPI_Comm comm_;
  std::string path_;
  std::unique_ptr<Hdf5Reader> h5_;  // opened once the file passed the checks HDF5 cannot make
  std::int64_t step_ = 0;
  double time_ = 0;
};

}  // namespace fedem
