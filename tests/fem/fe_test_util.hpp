// Helpers shared by the FE tests: structured brick meshes (optionally distorted), the same mesh
// with its cells shuffled, gathering a nodal Vec by node id on every rank (bit for bit), comparing
// bits, and a few small reductions.
#pragma once
#include <gtest/gtest.h>
#include <mpi.h>
#include <petscvec.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <utility>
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

// The same mesh with its cells in a pseudo-random order: node ids, and so the results by node id,
// unchanged; each cell keeps its own node order, so its element terms are the same bits. A run on
// it differs from one on the original only in the order the cells are visited and partitioned.
inline HexMesh shuffled_cells(const HexMesh &m, std::uint64_t seed) {
  std::vector<std::int64_t> order(static_cast<std::size_t>(m.num_cells()));
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = static_cast<std::int64_t>(c);
  std::mt19937_64 rng(seed);
  for (std::size_t c = order.size(); c > 1; --c) std::swap(order[c - 1], order[rng() % c]);
  HexMesh s = m;
  for (std::size_t c = 0; c < order.size(); ++c) {
    for (int a = 0; a < 8; ++a) s.cells[8 * c + a] = m.cells[8 * order[c] + a];
    s.cell_group[c] = m.cell_group[order[c]];
  }
  return s;
}

// Every node's 3 values of a global nodal Vec, indexed by node id, on every rank, with the owner's
// bits: each node has one owner, and the others contribute 0 to an integer sum of the bit patterns
// (a sum of doubles would turn a -0.0 into +0.0), so results can be compared with memcmp.
inline std::vector<double> gather_by_id(const FeModel &model, Vec g) {
  const FeMesh &mesh = model.mesh();
  const std::size_t n = 3 * static_cast<std::size_t>(mesh.global_nodes());
  std::vector<std::int64_t> mine(n, 0), all(n, 0);
  const PetscScalar *a;
  VecGetArrayRead(g, &a);
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    if (mesh.owned(v))
      for (int i = 0; i < 3; ++i) {
        const double x = PetscRealPart(a[mesh.owned_dof(v) + i]);
        std::memcpy(&mine[3 * mesh.node_id(v) + i], &x, sizeof x);
      }
  VecRestoreArrayRead(g, &a);
  MPI_Allreduce(mine.data(), all.data(), static_cast<int>(n), MPI_INT64_T, MPI_SUM, model.comm());
  std::vector<double> out(n);
  std::memcpy(out.data(), all.data(), n * sizeof(double));
  return out;
}

// Whether two fields have the same bits (and the index and values of the first difference).
inline ::testing::AssertionResult same_bits(const std::vector<double> &a, const std::vector<double> &b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0)
      return ::testing::AssertionFailure()
             << "entry " << k << " of " << a.size() << ": " << std::hexfloat << a[k] << " vs " << b[k]
             << std::defaultfloat << " (" << a[k] - b[k] << ")";
  return ::testing::AssertionSuccess();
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
