// A parallel HDF5 file written collectively by all ranks of a communicator: each rank contributes
// its rows of a dataset, placed after the rows of the lower ranks. Written to "<path>.tmp" and
// renamed to <path> by close(), so a reader never sees a half-written file. Every H5 call is
// checked; a failure is a fedem::Error naming the file and dataset.
#pragma once
#include <hdf5.h>
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

class Hdf5Writer {
 public:
  Hdf5Writer(MPI_Comm comm, const std::string &path);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer &) = delete;
  Hdf5Writer &operator=(const Hdf5Writer &) = delete;

  // Collective. `data` holds this rank's rows, `width` values each (row-major). Returns the global
  // row count.
  std::int64_t write(const std::string &name, const std::vector<double> &data, int width = 1);
  std::int64_t write(const std::string &name, const std::vector<std::int64_t> &data, int width = 1);
  std::int64_t write(const std::string &name, const std::vector<int> &data, int width = 1);
  void attribute(const std::string &name, double value);  // on the root group
  void close();                                           // collective: closes and renames

 private:
  template <class T>
  std::int64_t write_any(const std::string &name, const T *data, std::int64_t rows, int width, hid_t type);
  MPI_Comm comm_;
  std::string path_;
  hid_t file_ = -1;
};

}  // namespace fedem
