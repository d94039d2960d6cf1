#include "fem/fe_mesh.hpp"

#include <metis.h>
#include <petscsf.h>

#include <algorithm>

#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

// DMPlex orders a hexahedron's cone with the bottom face reversed relative to VTK (its bottom face
// has an outward normal when read in cone order): cone position k holds VTK node kPlexToVtk[k].
// The permutation is its own inverse.
constexpr int kPlexToVtk[8] = {0, 3, 2, 1, 4, 5, 6, 7};

// Root data on the serial DM's points (cells first, then vertices), broadcast to the distributed
// DM through the migration SF; with no distribution the points map to themselves.
void bcast_points(PetscSF sf, const std::vector<std::int64_t> &root, std::vector<std::int64_t> &leaf) {
  if (!sf) {
    leaf = root;
    return;
  }
  FEDEM_PETSC(PetscSFBcastBegin(sf, MPIU_INT64, root.data(), leaf.data(), MPI_REPLACE));
  FEDEM_PETSC(PetscSFBcastEnd(sf, MPIU_INT64, root.data(), leaf.data(), MPI_REPLACE));
}

}  // namespace

std::vector<int> partition_cells(const HexMesh &mesh, const std::vector<std::int64_t> &face_nbr, int parts) {
  const std::int64_t nc = mesh.num_cells();
  std::vector<int> part(static_cast<std::size_t>(nc), 0);
  if (parts <= 1 || nc == 0) return part;
  if (nc < 2 * static_cast<std::int64_t>(parts)) {
    // Too few cells for a graph partition to mean anything: contiguous blocks.
    for (std::int64_t c = 0; c < nc; ++c) part[c] = static_cast<int>(c * parts / nc);
    return part;
  }
  std::vector<idx_t> xadj(static_cast<std::size_t>(nc) + 1, 0), adjncy;
  adjncy.reserve(face_nbr.size());
  for (std::int64_t c = 0; c < nc; ++c) {
    for (int f = 0; f < 6; ++f)
      if (face_nbr[6 * c + f] >= 0) adjncy.push_back(static_cast<idx_t>(face_nbr[6 * c + f]));
    xadj[c + 1] = static_cast<idx_t>(adjncy.size());
  }
  idx_t nvtxs = static_cast<idx_t>(nc), ncon = 1, nparts = parts, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_NUMBERING] = 0;
  std::vector<idx_t> p(static_cast<std::size_t>(nc), 0);
  // Recursive bisection gives better cuts for a few parts; k-way is the recommended one beyond 8.
  const int rc =
      parts <= 8 ? METIS_PartGraphRecursive(&nvtxs, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr,
                                            nullptr, &nparts, nullptr, nullptr, options, &objval, p.data())
                 : METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, nullptr,
                                       &nparts, nullptr, nullptr, options, &objval, p.data());
  if (rc != METIS_OK) throw Error("METIS partition of the FE mesh failed (code " + std::to_string(rc) + ")");
  for (std::int64_t c = 0; c < nc; ++c) part[c] = static_cast<int>(p[c]);
  return part;
}

FeMesh::FeMesh(MPI_Comm comm, const HexMesh &mesh) : comm_(comm), group_names_(mesh.group_names) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const bool root = rank == 0;
  const PetscInt nc = root ? static_cast<PetscInt>(mesh.num_cells()) : 0;
  const PetscInt nv = root ? static_cast<PetscInt>(mesh.num_nodes()) : 0;

  // Rank 0 checks the mesh it is about to hand over; every rank learns the verdict.
  std::string bad;
  std::vector<std::int64_t> nbr;
  if (root) {
    if (mesh.cells.size() != 8 * mesh.cell_group.size()) bad = "FE mesh: cells and cell groups disagree";
    for (std::size_t k = 0; k < mesh.cells.size() && bad.empty(); ++k)
      if (mesh.cells[k] < 0 || mesh.cells[k] >= mesh.num_nodes())
        bad = "FE mesh: a cell refers to a missing node";
    for (std::size_t c = 0; c < mesh.cell_group.size() && bad.empty(); ++c)
      if (mesh.cell_group[c] < 0 || mesh.cell_group[c] >= static_cast<int>(mesh.group_names.size()))
        bad = "FE mesh: a cell has no valid group";
    if (bad.empty()) nbr = face_neighbours(mesh);
  }
  check_collective(comm, bad);

  std::vector<PetscInt> cone(8 * static_cast<std::size_t>(nc));
  for (PetscInt c = 0; c < nc; ++c)
    for (int k = 0; k < 8; ++k) cone[8 * c + k] = static_cast<PetscInt>(mesh.cells[8 * c + kPlexToVtk[k]]);
  DM serial = nullptr;
  FEDEM_PETSC(DMPlexCreateFromCellListPetsc(comm, 3, nc, nv, 8, PETSC_FALSE, cone.data(), 3,
                                            root ? mesh.coords.data() : nullptr, &serial));

  // Per serial point: [cell or node id, group, 6 face-neighbour groups].
  const PetscInt np_serial = nc + nv;
  std::vector<std::vector<std::int64_t>> root_data(
      8, std::vector<std::int64_t>(static_cast<std::size_t>(np_serial), -1));
  for (PetscInt c = 0; c < nc; ++c) {
    root_data[0][c] = c;
    root_data[1][c] = mesh.cell_group[c];
    for (int f = 0; f < 6; ++f)
      root_data[2 + f][c] = nbr[6 * c + f] >= 0 ? mesh.cell_group[nbr[6 * c + f]] : -1;
  }
  for (PetscInt v = 0; v < nv; ++v) root_data[0][nc + v] = v;

  PetscSF migration = nullptr;
  if (size > 1) {
    std::vector<PetscInt> sizes(static_cast<std::size_t>(size), 0), points;
    if (root) {
      const std::vector<int> part = partition_cells(mesh, nbr, size);
      for (int p : part) ++sizes[p];
      std::vector<PetscInt> start(static_cast<std::size_t>(size), 0);
      for (int r = 1; r < size; ++r) start[r] = start[r - 1] + sizes[r - 1];
      points.resize(static_cast<std::size_t>(nc));
      for (PetscInt c = 0; c < nc; ++c) points[start[part[c]]++] = c;
    }
    PetscPartitioner part;
    FEDEM_PETSC(DMPlexGetPartitioner(serial, &part));
    FEDEM_PETSC(PetscPartitionerSetType(part, PETSCPARTITIONERSHELL));
    FEDEM_PETSC(PetscPartitionerShellSetPartition(part, size, sizes.data(), points.data()));
    DM dist = nullptr;
    FEDEM_PETSC(DMPlexDistribute(serial, 0, &migration, &dist));
    if (dist) {
      FEDEM_PETSC(DMDestroy(&serial));
      dm_ = dist;
    } else {
      dm_ = serial;
    }
  } else {
    dm_ = serial;
  }

  PetscInt pStart, pEnd, cStart, cEnd, vStart, vEnd;
  FEDEM_PETSC(DMPlexGetChart(dm_, &pStart, &pEnd));
  FEDEM_PETSC(DMPlexGetHeightStratum(dm_, 0, &cStart, &cEnd));
  FEDEM_PETSC(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  std::vector<std::vector<std::int64_t>> leaf(
      8, std::vector<std::int64_t>(static_cast<std::size_t>(pEnd - pStart), -1));
  for (int k = 0; k < 8; ++k) bcast_points(migration, root_data[k], leaf[k]);
  FEDEM_PETSC(PetscSFDestroy(&migration));

  const PetscInt ncl = cEnd - cStart, nvl = vEnd - vStart;
  cell_nodes_.resize(8 * static_cast<std::size_t>(ncl));
  cell_id_.resize(static_cast<std::size_t>(ncl));
  cell_group_.resize(static_cast<std::size_t>(ncl));
  face_group_.resize(6 * static_cast<std::size_t>(ncl));
  std::string local_bad;
  for (PetscInt c = 0; c < ncl; ++c) {
    const PetscInt p = cStart + c;
    PetscInt n = 0;
    const PetscInt *cv = nullptr;
    FEDEM_PETSC(DMPlexGetConeSize(dm_, p, &n));
    FEDEM_PETSC(DMPlexGetCone(dm_, p, &cv));
    if (n != 8) {
      local_bad = "FE mesh: a distributed cell does not have 8 vertices";
      break;
    }
    for (int k = 0; k < 8; ++k) cell_nodes_[8 * c + kPlexToVtk[k]] = cv[k] - vStart;
    cell_id_[c] = leaf[0][p - pStart];
    cell_group_[c] = static_cast<int>(leaf[1][p - pStart]);
    for (int f = 0; f < 6; ++f) face_group_[6 * c + f] = static_cast<int>(leaf[2 + f][p - pStart]);
  }
  check_collective(comm, local_bad);

  // 3 displacement dofs per vertex, as one 3-component field.
  PetscSection s;
  FEDEM_PETSC(PetscSectionCreate(comm, &s));  // global offsets are scanned over its communicator
  FEDEM_PETSC(PetscSectionSetNumFields(s, 1));
  FEDEM_PETSC(PetscSectionSetFieldComponents(s, 0, 3));
  FEDEM_PETSC(PetscSectionSetFieldName(s, 0, "displacement"));
  FEDEM_PETSC(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt p = vStart; p < vEnd; ++p) {
    FEDEM_PETSC(PetscSectionSetDof(s, p, 3));
    FEDEM_PETSC(PetscSectionSetFieldDof(s, p, 0, 3));
  }
  FEDEM_PETSC(PetscSectionSetUp(s));
  FEDEM_PETSC(DMSetLocalSection(dm_, s));
  FEDEM_PETSC(PetscSectionDestroy(&s));
  // FE adjacency (closure of the star), which an uninterpolated mesh supports: vertices couple
  // through the cells they share. DMCreateMatrix preallocates by it.
  FEDEM_PETSC(DMSetBasicAdjacency(dm_, PETSC_FALSE, PETSC_TRUE));

  PetscSection ls, gs, cs;
  FEDEM_PETSC(DMGetLocalSection(dm_, &ls));
  FEDEM_PETSC(DMGetGlobalSection(dm_, &gs));
  FEDEM_PETSC(DMGetCoordinateSection(dm_, &cs));
  Vec coords;
  FEDEM_PETSC(DMGetCoordinatesLocal(dm_, &coords));
  const PetscScalar *xa;
  FEDEM_PETSC(VecGetArrayRead(coords, &xa));
  PetscInt rstart = 0;
  {
    Vec g;
    FEDEM_PETSC(DMGetGlobalVector(dm_, &g));
    FEDEM_PETSC(VecGetOwnershipRange(g, &rstart, nullptr));
    FEDEM_PETSC(DMRestoreGlobalVector(dm_, &g));
  }
  IS numbering;
  FEDEM_PETSC(DMPlexGetVertexNumbering(dm_, &numbering));
  const PetscInt *num;
  FEDEM_PETSC(ISGetIndices(numbering, &num));
  node_id_.resize(static_cast<std::size_t>(nvl));
  node_global_.resize(static_cast<std::size_t>(nvl));
  owned_dof_.resize(static_cast<std::size_t>(nvl));
  global_dof_.resize(static_cast<std::size_t>(nvl));
  x_ref_.resize(3 * static_cast<std::size_t>(nvl));
  for (PetscInt v = 0; v < nvl; ++v) {
    const PetscInt p = vStart + v;
    PetscInt loff, gdof, goff, coff;
    FEDEM_PETSC(PetscSectionGetOffset(ls, p, &loff));
    if (loff != 3 * v && local_bad.empty()) local_bad = "FE mesh: unexpected local dof layout";
    FEDEM_PETSC(PetscSectionGetDof(gs, p, &gdof));
    FEDEM_PETSC(PetscSectionGetOffset(gs, p, &goff));
    owned_dof_[v] = gdof > 0 ? goff - rstart : -1;
    global_dof_[v] = gdof > 0 ? goff : -(goff + 1);  // a shared vertex's offset is stored as -(off+1)
    num_owned_ += gdof > 0;
    node_global_[v] = num[v] >= 0 ? num[v] : -(num[v] + 1);
    node_id_[v] = leaf[0][p - pStart];
    FEDEM_PETSC(PetscSectionGetOffset(cs, p, &coff));
    for (int i = 0; i < 3; ++i) x_ref_[3 * v + i] = PetscRealPart(xa[coff + i]);
  }
  FEDEM_PETSC(ISRestoreIndices(numbering, &num));
  FEDEM_PETSC(VecRestoreArrayRead(coords, &xa));
  check_collective(comm, local_bad);
  global_cells_ = global_sum(comm, static_cast<std::int64_t>(ncl));
  global_nodes_ = global_sum(comm, static_cast<std::int64_t>(num_owned_));
}

FeMesh::~FeMesh() {
  DMDestroy(&dm_);
}

int FeMesh::group_index(const std::string &name) const {
  for (std::size_t g = 0; g < group_names_.size(); ++g)
    if (group_names_[g] == name) return static_cast<int>(g);
  return -1;
}

}  // namespace fedem
