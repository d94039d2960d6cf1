#include "dem/fabric.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "dem/box_grid.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

bool rose_angle(Vec3 n, RosePlane plane, double &degrees) {
  const double u = plane == kRoseYZ ? n.y : n.x;
  const double v = plane == kRoseXY ? n.y : n.z;
  if (u * u + v * v < 1e-18) return false;
  double a = std::atan2(v, u) * (180.0 / 3.14159265358979323846);  // (-180, 180]
  if (a < 0) a += 180.0;
  if (a >= 180.0) a -= 180.0;
  degrees = a;
  return true;
}

void add_normal(Vec3 n, FabricSums &s) {
  const double nn[6] = {n.x * n.x, n.y * n.y, n.z * n.z, n.x * n.y, n.x * n.z, n.y * n.z};
  for (int k = 0; k < 6; ++k) s.nn[k].add(nn[k]);
  ++s.contacts;
  for (int p = 0; p < 3; ++p) {
    double a = 0;
    if (!rose_angle(n, static_cast<RosePlane>(p), a)) continue;
    const int bin = std::min(s.bins - 1, static_cast<int>(a / 180.0 * s.bins));
    ++s.rose[static_cast<std::size_t>(p) * s.bins + bin];
  }
}

FabricSums fabric_sums(const std::vector<PairContact> &contacts, const Box &region, int bins) {
  FabricSums s;
  s.bins = bins;
  s.rose.assign(3 * static_cast<std::size_t>(bins), 0);
  for (const PairContact &c : contacts)
    if (inside_half_open(region, c.point())) add_normal(c.normal(), s);
  return s;
}

Fabric fabric_from_sums(const FabricSums &s) {
  Fabric f;
  f.contacts = s.contacts;
  f.bins = s.bins;
  f.rose = s.rose;
  if (s.contacts == 0) return f;
  const double inv = 1.0 / static_cast<double>(s.contacts);
  const int row[6] = {0, 1, 2, 0, 0, 1}, col[6] = {0, 1, 2, 1, 2, 2};
  for (int k = 0; k < 6; ++k) f.phi[row[k]][col[k]] = f.phi[col[k]][row[k]] = s.nn[k].value() * inv;
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = f.phi[i][j];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);  // ascending
  for (int k = 0; k < 3; ++k) {
    const int e = 2 - k;
    f.eigenvalues[k] = eig.eigenvalues()(e);
    Eigen::Vector3d v = eig.eigenvectors().col(e);
    int big = 0;
    for (int i = 1; i < 3; ++i)
      if (std::fabs(v(i)) > std::fabs(v(big))) big = i;
    if (v(big) < 0) v = -v;
    f.eigenvectors[k] = {v(0), v(1), v(2)};
  }
  return f;
}

Fabric reduce_fabric(MPI_Comm comm, FabricSums s) {
  sum_over_ranks(comm, s.nn, 6);
  s.contacts = global_sum(comm, s.contacts);
  MPI_Allreduce(MPI_IN_PLACE, s.rose.data(), static_cast<int>(s.rose.size()), MPI_INT64_T, MPI_SUM, comm);
  return fabric_from_sums(s);
}

}  // namespace fedem
