// The distributed FE mesh: a DMPlex of hexahedra built from a HexMesh, partitioned by METIS (on
// rank 0, on the cell dual graph; Debian's PETSc has no ParMETIS) and handed to DMPlexDistribute
// through a shell partitioner, with no cell overlap. Three displacement dofs per vertex through a
// PetscSection, so nodal fields are PETSc Vecs: a global Vec holds the dofs of the vertices this
// rank owns, a local Vec also those of the shared vertices owned by neighbours. DMGlobalToLocal
// copies the owners' values out; sums into the owners go through ExactAssembly
// (fem/exact_assembly.hpp) rather than DMLocalToGlobal with ADD_VALUES, whose floating-point sums
// depend on the partition. The partition itself (METIS) depends on the rank count; nothing computed
// on the mesh may.
//
// Ownership: every cell lives on exactly one rank. A vertex is stored on every rank that has one
// of its cells and owned by exactly one of them (the DM's point SF decides). Local vertex v has its
// dofs at 3v..3v+2 of a local Vec; an owned vertex's dofs sit at owned_dof(v)..+2 of the rank's part
// of a global Vec.
//
// Ids: cell_id / node_id are the indices in the HexMesh (the same at any rank count, so results can
// be compared across runs); node_global_index is PETSc's vertex numbering (owned vertices are
// contiguous per rank: what a PetscSF root layout needs).
#pragma once
#include <petscdmplex.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fem/hex_mesh.hpp"

namespace fedem {

class FeMesh {
 public:
  // Collective. The cells and nodes of `mesh` are read on rank 0 only; group_names must be the
  // same list on every rank (the generators, run on every rank, give that).
  FeMesh(MPI_Comm comm, const HexMesh &mesh);
  ~FeMesh();
  FeMesh(const FeMesh &) = delete;
  FeMesh &operator=(const FeMesh &) = delete;

  MPI_Comm comm() const { return comm_; }
  DM dm() const { return dm_; }

  // Cells on this rank (all owned).
  PetscInt num_cells() const { return static_cast<PetscInt>(cell_id_.size()); }
  const PetscInt *cell_nodes(PetscInt c) const { return &cell_nodes_[8 * static_cast<std::size_t>(c)]; }
  std::int64_t cell_id(PetscInt c) const { return cell_id_[c]; }
  int cell_group(PetscInt c) const { return cell_group_[c]; }
  // Group of the cell across face f (kHexFaceNodes order), -1 on the mesh boundary.
  int face_neighbour_group(PetscInt c, int f) const {
    return face_group_[6 * static_cast<std::size_t>(c) + f];
  }

  // Vertices on this rank (owned and shared).
  PetscInt num_nodes() const { return static_cast<PetscInt>(node_id_.size()); }
  PetscInt num_owned_nodes() const { return num_owned_; }
  bool owned(PetscInt v) const { return owned_dof_[v] >= 0; }
  PetscInt owned_dof(PetscInt v) const { return owned_dof_[v]; }
  std::int64_t node_id(PetscInt v) const { return node_id_[v]; }
  PetscInt node_global_index(PetscInt v) const { return node_global_[v]; }
  // Index of the node's first dof in the global Vec / assembled matrix (owned or not).
  PetscInt global_dof(PetscInt v) const { return global_dof_[v]; }
  const double *reference_position(PetscInt v) const { return &x_ref_[3 * static_cast<std::size_t>(v)]; }

  const std::vector<std::string> &group_names() const { return group_names_; }
  int group_index(const std::string &name) const;  // -1 if no such group
  std::int64_t global_cells() const { return global_cells_; }
  std::int64_t global_nodes() const { return global_nodes_; }

 private:
  MPI_Comm comm_;
  DM dm_ = nullptr;
  std::vector<PetscInt> cell_nodes_;
  std::vector<std::int64_t> cell_id_;
  std::vector<int> cell_group_, face_group_;
  std::vector<std::int64_t> node_id_;
  std::vector<PetscInt> node_global_, owned_dof_, global_dof_;
  std::vector<double> x_ref_;
  std::vector<std::string> group_names_;
  PetscInt num_owned_ = 0;
  std::int64_t global_cells_ = 0, global_nodes_ = 0;
};

// Cell -> rank assignment by METIS on the face-adjacency (dual) graph; deterministic. Exposed for
// tests and reports.
std::vector<int> partition_cells(const HexMesh &mesh, const std::vector<std::int64_t> &face_nbr, int parts);

}  // namespace fedem
