// Parallel HDF5 files shared by all ranks of a communicator.
//
// Hdf5Writer writes collectively: each rank contributes its rows of a dataset, placed after the
// rows of the lower ranks. The file is written to "<path>.tmp" and renamed to <path> by close(),
// so a reader never sees a half-written file. Names may hold groups ("dem/x"): they are created
// on the way.
//
// Failures never leave a rank waiting (under MPI-IO, H5Fclose and the dataset writes are
// collective):
//   - every H5 call is checked, and the ranks agree on the outcome of each write, attribute,
//     group, flush and close (one small reduction): a failure on any rank (a full disk, a
//     read-only directory) is a collective fedem::Error naming the file, the dataset and the
//     rank, thrown on every rank; the writer then closes the file on every rank and removes the
//     temporary file;
//   - a local error unwinding through a writer or reader (an exception on one rank while the
//     file is open, from fedem or from the caller) leaves the file open: closing it would wait
//     for ranks that never come, and main() ends the job with MPI_Abort after printing the
//     error. A collective error thrown by the caller leaves it open too; HDF5 closes it in
//     MPI_Finalize, which every rank reaches.
// Test hook: FEDEM_TEST_IO_FAILURE=<rank>:write makes the first dataset write of every file on
// that rank report a failure after the write (what a full disk does); <rank>:throw makes that
// rank throw a local Error there instead, before the write's collectives (a computation that
// fails while the file is open).
//
// Hdf5Reader reads on every rank. Its reads are independent (no collective MPI-IO inside), so a
// rank that gives up early never leaves another waiting; its methods return false instead of
// throwing, because the files it reads (checkpoints) may legitimately be damaged and the caller
// must agree on a verdict with the other ranks before it throws (see io/checkpoint.hpp).
#pragma once
#include <hdf5.h>
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

struct Hdf5WriterOptions {
  // HDF5 1.8+ object headers, which carry checksums of the file's metadata (a reader then
  // detects damaged metadata instead of misreading it).
  bool checksummed_metadata = false;
  // close() also fsyncs the file before the rename and the directory after it, so that the file
  // survives a crash of the machine, not only of the program.
  bool durable = false;
};

class Hdf5Writer {
 public:
  Hdf5Writer(MPI_Comm comm, const std::string &path, Hdf5WriterOptions options = {});
  ~Hdf5Writer();  // collective if the file is still open (see the top of this file for errors)
  Hdf5Writer(const Hdf5Writer &) = delete;
  Hdf5Writer &operator=(const Hdf5Writer &) = delete;

  // Collective. `data` holds this rank's rows, `width` values each (row-major). Returns the global
  // row count.
  std::int64_t write(const std::string &name, const std::vector<double> &data, int width = 1);
  std::int64_t write(const std::string &name, const std::vector<std::int64_t> &data, int width = 1);
  std::int64_t write(const std::string &name, const std::vector<int> &data, int width = 1);
  std::int64_t write(const std::string &name, const std::vector<char> &data, int width = 1);
  void group(const std::string &name);                    // collective
  void attribute(const std::string &name, double value);  // on the root group
  // Collective, the same value on every rank: an attribute of the group or dataset `object`.
  void attribute(const std::string &object, const std::string &name, double value);
  void attribute(const std::string &object, const std::string &name, std::int64_t value);
  void attribute(const std::string &object, const std::string &name, const std::string &value);
  void close();  // collective: closes and renames
  const std::string &path() const { return path_; }
  std::string temporary_path() const { return path_ + ".tmp"; }

 private:
  template <class T>
  std::int64_t write_any(const std::string &name, const T *data, std::int64_t rows, int width, hid_t type);
  void write_attribute(const std::string &object, const std::string &name, hid_t type, const void *value);
  // Collective: every rank's outcome of `what`; a collective Error on every rank if one failed.
  void agree(bool ok, const std::string &what);
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::string path_;
  Hdf5WriterOptions options_;
  hid_t file_ = -1;
  bool failed_together_ = false;  // agree() threw: every rank is unwinding from the same error
  char test_failure_ = 0;         // FEDEM_TEST_IO_FAILURE on this rank: 'w'rite or 't'hrow, 0: none
};

class Hdf5Reader {
 public:
  // Collective (every rank opens the file). ok() says whether HDF5 could open it.
  Hdf5Reader(MPI_Comm comm, const std::string &path);
  ~Hdf5Reader();  // collective (not while an exception unwinds it: see the top of this file)
  Hdf5Reader(const Hdf5Reader &) = delete;
  Hdf5Reader &operator=(const Hdf5Reader &) = delete;
  bool ok() const { return file_ >= 0; }
  // True once HDF5 failed to read something that exists (damaged metadata), as opposed to
  // something that is not there.
  bool damaged() const { return damaged_; }

  bool has(const std::string &object) const;  // a group or dataset of that path exists
  // An attribute of `object` ("/" for the root group), converted to the requested type.
  bool attribute(const std::string &object, const std::string &name, double *value) const;
  bool attribute(const std::string &object, const std::string &name, std::int64_t *value) const;
  bool attribute(const std::string &object, const std::string &name, std::string *value) const;
  // Global shape of a dataset: rows, and values per row (1 for a one-dimensional dataset).
  bool shape(const std::string &name, std::int64_t *rows, int *width) const;
  // Rows [first, first + count) of a dataset with `width` values per row into `out`.
  bool read(const std::string &name, std::int64_t first, std::int64_t count, int width, double *out) const;
  bool read(const std::string &name, std::int64_t first, std::int64_t count, int width,
            std::int64_t *out) const;
  bool read(const std::string &name, std::int64_t first, std::int64_t count, int width, int *out) const;
  bool read(const std::string &name, std::int64_t first, std::int64_t count, int width, char *out) const;

 private:
  bool read_any(const std::string &name, std::int64_t first, std::int64_t count, int width, hid_t type,
                void *out) const;
  hid_t open_attribute(const std::string &object, const std::string &name) const;  // -1 if missing
  bool read_attribute(const std::string &object, const std::string &name, hid_t type, void *value) const;
  int size_ = 1;
  hid_t file_ = -1;
  mutable bool damaged_ = false;
};

}  // namespace fedem
