// Helpers shared by the FE tests: structured brick meshes (optionally distorted), gathering a
// nodal Vec by node id on every rank, and a few small reductions.
#pragma once
#include <mpi.h>
#include <petscvec.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fem/fe_model.hpp"
#include "fem/hex_mesh.hpp"

namespace fedem::test {

// nx x ny x nz bricks filling [lo, hi]; interior nodes moved by up to `distort` of the local
// spacing (deterministic pseudo-random), so elements are general hexahedra.
inline HexMesh box_mesh(int nx, int ny, int nz, std::array<double, 3> lo, std::array<double, 3> hi,
                        double distort = 0.0, const std::string &group = "block") {
  HexMesh m;
  const int g = m.add_group(group);
  const double h[3] = {(hi[0] - lo[0]) / nx, (hi[1] - lo[1]) / ny, (hi[2] - lo[2]) / nz};
  auto node = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (k * (ny + 1) + j) * (nx + 1) + i;
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const bool interior = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        const double idx[3] = {double(i), double(j), double(k)};
        for (int d = 0; d < 3; ++d) {
          double shift = 0;
          if (interior && distort > 0) {
            const double s =
                std::sin(12.9898 * (i + 1) + 78.233 * (j + 1) + 37.719 * (k + 1) + 3.1 * d) * 43758.5453;
            shift = distort * h[d] * 2 * (s - std::floor(s) - 0.5);
          }
          m.coords.push_back(lo[d] + h[d] * idx[d] + shift);
        }
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) m.add_lattice_cell(node, i, j, k, g);
  return m;
}

// Every node's 3 values of a global nodal Vec, indexed by node id, on every rank.
inline std::vector<double> gather_by_id(const FeModel &model, Vec g) {
  const FeMesh &mesh = model.mesh();
  std::vector<double> mine(3 * static_cast<std::size_t>(mesh.global_nodes()), 0.0), all(mine.size(), 0.0);
  const PetscScalar *a;
  VecGetArrayRead(g, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v))
      for (int i = 0; i < 3; ++i) mine[3 * mesh.node_id(v) + i] = PetscRealPart(a[mesh.owned_dof(v) + i]);
  VecRestoreArrayRead(g, &a);
  MPI_Allreduce(mine.data(), all.data(), static_cast<int>(mine.size()), MPI_DOUBLE, MPI_SUM, model.comm());
  return all;
}

inline double max_over_ranks(MPI_Comm comm, double x) {
  double y = x;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, comm);
  return y;
}

inline double sum_over_ranks(MPI_Comm comm, double x) {
  double y = x;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_SUM, comm);
  return y;
}

inline int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

// Sets a global nodal Vec from a function of the node's reference position.
template <class F>
void set_nodal(const FeModel &model, Vec g, F &&f) {
  const FeMesh &mesh = model.mesh();
  PetscScalar *a;
  VecGetArray(g, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v)) {
      const std::array<double, 3> val = f(mesh.reference_position(v));
      for (int i = 0; i < 3; ++i) a[mesh.owned_dof(v) + i] = val[i];
    }
  VecRestoreArray(g, &a);
}

}  // namespace fedem::test
