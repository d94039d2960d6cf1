#include "io/hdf5_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "mpi/error.hpp"

namespace fedem {

namespace {
void check(herr_t rc, const std::string &what) {
  if (rc < 0) throw Error("HDF5: " + what + " failed");
}
hid_t checked(hid_t id, const std::string &what) {
  if (id < 0) throw Error("HDF5: " + what + " failed");
  return id;
}
// Creates the groups a new object's path names on the way ("dem/x" creates "dem").
hid_t intermediate_groups() {
  hid_t lcpl = checked(H5Pcreate(H5P_LINK_CREATE), "link creation list");
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}
// fsync of a file or directory; false if it cannot be opened or synced.
bool sync_path(const std::string &path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}
std::string parent_dir(const std::string &path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

// FEDEM_TEST_IO_FAILURE=<rank>:write|throw (hdf5_file.hpp): 'w' or 't' on that rank, else 0.
char test_failure_on(int rank) {
  const char *hook = std::getenv("FEDEM_TEST_IO_FAILURE");
  if (!hook) return 0;
  const std::string h = hook;
  const auto colon = h.find(':');
  if (colon == std::string::npos || std::atoi(h.c_str()) != rank) return 0;
  const std::string kind = h.substr(colon + 1);
  return kind == "write" ? 'w' : kind == "throw" ? 't' : 0;
}
// Whether a file may be closed now: not while an exception unwinds the stack unless every rank
// is known to be unwinding from the same one (or the file is this rank's alone).
bool may_close(int comm_size, bool failed_together) {
  return comm_size == 1 || failed_together || std::uncaught_exceptions() == 0;
}
}  // namespace

Hdf5Writer::Hdf5Writer(MPI_Comm comm, const std::string &path, Hdf5WriterOptions options)
    : comm_(comm), path_(path), options_(options) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  test_failure_ = test_failure_on(rank_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by fedem, not printed by HDF5
  hid_t fapl = checked(H5Pcreate(H5P_FILE_ACCESS), "file access list");
  check(H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL), "MPI-IO driver");
  if (options_.checksummed_metadata)
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST), "format");
  const std::string tmp = temporary_path();
  file_ = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  int ok = file_ >= 0, all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm);
  if (!all) throw Error("cannot create HDF5 file '" + tmp + "' (does the output directory exist?)", true);
}

Hdf5Writer::~Hdf5Writer() {
  if (file_ < 0 || !may_close(size_, failed_together_)) return;
  H5Fclose(file_);
  if (failed_together_ && rank_ == 0) std::remove(temporary_path().c_str());
}

void Hdf5Writer::agree(bool ok, const std::string &what) {
  try {
    check_collective(comm_, ok ? "" : "HDF5: " + what + " failed on rank " + std::to_string(rank_));
  } catch (const Error &) {
    failed_together_ = true;
    throw;
  }
}

template <class T>
std::int64_t Hdf5Writer::write_any(const std::string &name, const T *data, std::int64_t rows, int width,
                                   hid_t type) {
  const char failure = test_failure_;
  test_failure_ = 0;  // the first dataset of the file only
  if (failure == 't')
    throw Error("test hook FEDEM_TEST_IO_FAILURE: a local error while '" + temporary_path() + "' is open");
  long long mine = rows, before = 0, total = 0;
  MPI_Exscan(&mine, &before, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  if (rank_ == 0) before = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  const int rank_dims = width == 1 ? 1 : 2;
  hsize_t gdims[2] = {static_cast<hsize_t>(total), static_cast<hsize_t>(width)};
  hsize_t ldims[2] = {static_cast<hsize_t>(mine), static_cast<hsize_t>(width)};
  hsize_t start[2] = {static_cast<hsize_t>(before), 0};
  const std::string what = "dataset '" + name + "' of '" + path_ + "'";
  hid_t fspace = checked(H5Screate_simple(rank_dims, gdims, nullptr), what);
  hid_t lcpl = intermediate_groups();
  hid_t dset = H5Dcreate2(file_, name.c_str(), type, fspace, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  checked(dset, what);
  if (total == 0) {  // an empty dataset (e.g. no contacts yet): nothing to write
    H5Dclose(dset);
    H5Sclose(fspace);
    return 0;
  }
  hid_t mspace = checked(H5Screate_simple(rank_dims, ldims, nullptr), what);
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, ldims, nullptr), what);
  if (mine == 0) {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  hid_t xfer = checked(H5Pcreate(H5P_DATASET_XFER), what);
  check(H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE), what);
  herr_t rc = H5Dwrite(dset, type, mspace, fspace, xfer, data);
  if (failure == 'w') rc = -1;
  H5Pclose(xfer);
  H5Sclose(mspace);
  H5Dclose(dset);
  H5Sclose(fspace);
  agree(rc >= 0, "writing " + what);
  return total;
}

std::int64_t Hdf5Writer::write(const std::string &name, const std::vector<double> &d, int width) {
  return write_any(name, d.data(), static_cast<std::int64_t>(d.size() / width), width, H5T_NATIVE_DOUBLE);
}
std::int64_t Hdf5Writer::write(const std::string &name, const std::vector<std::int64_t> &d, int width) {
  return write_any(name, d.data(), static_cast<std::int64_t>(d.size() / width), width, H5T_NATIVE_INT64);
}
std::int64_t Hdf5Writer::write(const std::string &name, const std::vector<int> &d, int width) {
  return write_any(name, d.data(), static_cast<std::int64_t>(d.size() / width), width, H5T_NATIVE_INT);
}
std::int64_t Hdf5Writer::write(const std::string &name, const std::vector<char> &d, int width) {
  return write_any(name, d.data(), static_cast<std::int64_t>(d.size() / width), width, H5T_NATIVE_CHAR);
}

void Hdf5Writer::group(const std::string &name) {
  hid_t lcpl = intermediate_groups();
  const hid_t g = H5Gcreate2(file_, name.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  agree(g >= 0 && H5Gclose(g) >= 0, "creating group '" + name + "' of '" + path_ + "'");
}

void Hdf5Writer::write_attribute(const std::string &object, const std::string &name, hid_t type,
                                 const void *value) {
  const std::string what = "attribute '" + name + "' of '" + object + "' in '" + path_ + "'";
  hid_t space = checked(H5Screate(H5S_SCALAR), what);
  hid_t attr = H5Acreate_by_name(file_, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT);
  H5Sclose(space);
  const bool ok = attr >= 0 && H5Awrite(attr, type, value) >= 0;
  if (attr >= 0) H5Aclose(attr);
  agree(ok, "writing " + what);
}

void Hdf5Writer::attribute(const std::string &name, double value) {
  write_attribute("/", name, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5Writer::attribute(const std::string &object, const std::string &name, double value) {
  write_attribute(object, name, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5Writer::attribute(const std::string &object, const std::string &name, std::int64_t value) {
  write_attribute(object, name, H5T_NATIVE_INT64, &value);
}
void Hdf5Writer::attribute(const std::string &object, const std::string &name, const std::string &value) {
  hid_t type = checked(H5Tcopy(H5T_C_S1), "string type");
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  try {
    write_attribute(object, name, type, value.empty() ? "" : value.data());
  } catch (...) {
    H5Tclose(type);
    throw;
  }
  H5Tclose(type);
}

void Hdf5Writer::close() {
  // A durable file is flushed by every rank first (MPI_File_sync under the MPI-IO driver).
  if (options_.durable) agree(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, "flushing '" + temporary_path() + "'");
  const herr_t rc = H5Fclose(file_);
  file_ = -1;
  agree(rc >= 0, "closing '" + temporary_path() + "'");  // a reduction: also the barrier before the rename
  int ok = 1;
  if (rank_ == 0) {
    // Durable: the data reaches the disk before the new name does, and the name after.
    if (options_.durable) ok = sync_path(temporary_path(), false);
    ok = ok && std::rename(temporary_path().c_str(), path_.c_str()) == 0;
    if (ok && options_.durable) sync_path(parent_dir(path_), true);
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm_);
  if (!ok) throw Error("cannot sync or rename '" + temporary_path() + "' to '" + path_ + "'", true);
}

Hdf5Reader::Hdf5Reader(MPI_Comm comm, const std::string &path) {
  MPI_Comm_size(comm, &size_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return;
  if (H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL) >= 0) file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
}

Hdf5Reader::~Hdf5Reader() {
  // Its own errors are collective verdicts of the caller (io/checkpoint.hpp), so an exception
  // unwinding it may be one rank's alone: then the file is left to MPI_Finalize or MPI_Abort.
  if (file_ >= 0 && may_close(size_, false)) H5Fclose(file_);
}

bool Hdf5Reader::has(const std::string &object) const {
  if (file_ < 0) return false;
  // H5Lexists fails on a path whose parent is missing: test each step of the path.
  std::size_t from = object[0] == '/' ? 1 : 0;
  while (from <= object.size()) {
    const std::size_t slash = object.find('/', from);
    const std::string prefix = object.substr(0, slash);
    if (!prefix.empty() && prefix != "/") {
      const htri_t e = H5Lexists(file_, prefix.c_str(), H5P_DEFAULT);
      damaged_ = damaged_ || e < 0;
      if (e <= 0) return false;
    }
    if (slash == std::string::npos) break;
    from = slash + 1;
  }
  return true;
}

hid_t Hdf5Reader::open_attribute(const std::string &object, const std::string &name) const {
  if (!has(object)) return -1;
  const htri_t e = H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT);
  damaged_ = damaged_ || e < 0;
  if (e <= 0) return -1;
  const hid_t attr = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  damaged_ = damaged_ || attr < 0;
  return attr;
}

bool Hdf5Reader::read_attribute(const std::string &object, const std::string &name, hid_t type,
                                void *value) const {
  const hid_t attr = open_attribute(object, name);
  if (attr < 0) return false;
  const bool ok = H5Aread(attr, type, value) >= 0;
  H5Aclose(attr);
  damaged_ = damaged_ || !ok;
  return ok;
}

bool Hdf5Reader::attribute(const std::string &object, const std::string &name, double *value) const {
  return read_attribute(object, name, H5T_NATIVE_DOUBLE, value);
}
bool Hdf5Reader::attribute(const std::string &object, const std::string &name, std::int64_t *value) const {
  return read_attribute(object, name, H5T_NATIVE_INT64, value);
}
bool Hdf5Reader::attribute(const std::string &object, const std::string &name, std::string *value) const {
  const hid_t attr = open_attribute(object, name);
  if (attr < 0) return false;
  const hid_t ftype = H5Aget_type(attr);
  bool ok = ftype >= 0 && H5Tget_class(ftype) == H5T_STRING && !H5Tis_variable_str(ftype);
  if (ok) {
    const std::size_t n = H5Tget_size(ftype);
    std::vector<char> buf(n + 1, '\0');
    const hid_t mtype = H5Tcopy(H5T_C_S1);
    H5Tset_size(mtype, n);
    H5Tset_strpad(mtype, H5T_STR_NULLPAD);  // all n characters; buf has the terminator
    ok = H5Aread(attr, mtype, buf.data()) >= 0;
    H5Tclose(mtype);
    if (ok) *value = std::string(buf.data());
  }
  if (ftype >= 0) H5Tclose(ftype);
  H5Aclose(attr);
  damaged_ = damaged_ || !ok;
  return ok;
}

bool Hdf5Reader::shape(const std::string &name, std::int64_t *rows, int *width) const {
  if (!has(name)) return false;
  const hid_t dset = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  damaged_ = damaged_ || dset < 0;
  if (dset < 0) return false;
  const hid_t space = H5Dget_space(dset);
  hsize_t dims[2] = {0, 1};
  const int nd = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  const bool ok = (nd == 1 || nd == 2) && H5Sget_simple_extent_dims(space, dims, nullptr) == nd;
  if (ok) {
    *rows = static_cast<std::int64_t>(dims[0]);
    *width = nd == 1 ? 1 : static_cast<int>(dims[1]);
  }
  if (space >= 0) H5Sclose(space);
  H5Dclose(dset);
  damaged_ = damaged_ || !ok;
  return ok;
}

bool Hdf5Reader::read_any(const std::string &name, std::int64_t first, std::int64_t count, int width,
                          hid_t type, void *out) const {
  std::int64_t rows = 0;
  int w = 0;
  if (!shape(name, &rows, &w) || w != width || first < 0 || count < 0 || first + count > rows) return false;
  if (count == 0) return true;
  const hid_t dset = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  damaged_ = damaged_ || dset < 0;
  if (dset < 0) return false;
  const int nd = width == 1 ? 1 : 2;
  hsize_t start[2] = {static_cast<hsize_t>(first), 0},
          n[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(width)};
  const hid_t fspace = H5Dget_space(dset);
  const hid_t mspace = H5Screate_simple(nd, n, nullptr);
  bool ok = fspace >= 0 && mspace >= 0 &&
            H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, n, nullptr) >= 0 &&
            H5Dread(dset, type, mspace, fspace, H5P_DEFAULT, out) >= 0;  // independent transfer
  if (mspace >= 0) H5Sclose(mspace);
  if (fspace >= 0) H5Sclose(fspace);
  H5Dclose(dset);
  damaged_ = damaged_ || !ok;
  return ok;
}

bool Hdf5Reader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                      double *out) const {
  return read_any(name, first, count, width, H5T_NATIVE_DOUBLE, out);
}
bool Hdf5Reader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                      std::int64_t *out) const {
  return read_any(name, first, count, width, H5T_NATIVE_INT64, out);
}
bool Hdf5Reader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                      int *out) const {
  return read_any(name, first, count, width, H5T_NATIVE_INT, out);
}
bool Hdf5Reader::read(const std::string &name, std::int64_t first, std::int64_t count, int width,
                      char *out) const {
  return read_any(name, first, count, width, H5T_NATIVE_CHAR, out);
}

}  // namespace fedem
