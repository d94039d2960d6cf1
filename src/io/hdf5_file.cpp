#include "io/hdf5_file.hpp"

#include <cstdio>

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
}  // namespace

Hdf5Writer::Hdf5Writer(MPI_Comm comm, const std::string &path) : comm_(comm), path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by fedem, not printed by HDF5
  hid_t fapl = checked(H5Pcreate(H5P_FILE_ACCESS), "file access list");
  check(H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL), "MPI-IO driver");
  const std::string tmp = path_ + ".tmp";
  file_ = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  int ok = file_ >= 0, all = 0;
  MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, comm);
  if (!all) throw Error("cannot create HDF5 file '" + tmp + "' (does the output directory exist?)", true);
}

Hdf5Writer::~Hdf5Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

template <class T>
std::int64_t Hdf5Writer::write_any(const std::string &name, const T *data, std::int64_t rows, int width,
                                   hid_t type) {
  long long mine = rows, before = 0, total = 0;
  MPI_Exscan(&mine, &before, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  if (rank == 0) before = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  const int rank_dims = width == 1 ? 1 : 2;
  hsize_t gdims[2] = {static_cast<hsize_t>(total), static_cast<hsize_t>(width)};
  hsize_t ldims[2] = {static_cast<hsize_t>(mine), static_cast<hsize_t>(width)};
  hsize_t start[2] = {static_cast<hsize_t>(before), 0};
  const std::string what = "dataset '" + name + "' of '" + path_ + "'";
  hid_t fspace = checked(H5Screate_simple(rank_dims, gdims, nullptr), what);
  hid_t dset =
      checked(H5Dcreate2(file_, name.c_str(), type, fspace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what);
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
  const herr_t rc = H5Dwrite(dset, type, mspace, fspace, xfer, data);
  H5Pclose(xfer);
  H5Sclose(mspace);
  H5Dclose(dset);
  H5Sclose(fspace);
  check(rc, "writing " + what);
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

void Hdf5Writer::attribute(const std::string &name, double value) {
  hid_t space = checked(H5Screate(H5S_SCALAR), "attribute " + name);
  hid_t attr = checked(H5Acreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                       "attribute " + name);
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}

void Hdf5Writer::close() {
  const herr_t rc = H5Fclose(file_);
  file_ = -1;
  check(rc, "closing '" + path_ + ".tmp'");
  MPI_Barrier(comm_);
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  int ok = 1;
  if (rank == 0) ok = std::rename((path_ + ".tmp").c_str(), path_.c_str()) == 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm_);
  if (!ok) throw Error("cannot rename '" + path_ + ".tmp' to '" + path_ + "'", true);
}

}  // namespace fedem
