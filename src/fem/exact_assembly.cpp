#include "fem/exact_assembly.hpp"

#include <petscvec.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mpi/error.hpp"

namespace fedem {

ExactAssembly::ExactAssembly(const FeMesh &mesh) : comm_(mesh.comm()) {
  const PetscInt nv = mesh.num_nodes();
  owned_slots_ = 3 * mesh.num_owned_nodes();
  slot_.resize(static_cast<std::size_t>(nv));
  PetscInt next_shared = owned_slots_;
  for (PetscInt v = 0; v < nv; ++v) {
    if (mesh.owned(v)) {
      slot_[v] = mesh.owned_dof(v);
    } else {
      slot_[v] = next_shared;
      next_shared += 3;
    }
  }
  acc_.assign(static_cast<std::size_t>(next_shared), ExactSum{});

  // A shared vertex's first dof sits at global_dof(v) of the global Vec, in the part of the rank
  // whose ownership range holds it, at the same offset as that rank's slot for it.
  int size = 1;
  MPI_Comm_size(comm_, &size);
  const PetscInt *ranges = nullptr;
  Vec g;
  FEDEM_PETSC(DMGetGlobalVector(mesh.dm(), &g));
  FEDEM_PETSC(VecGetOwnershipRanges(g, &ranges));
  const std::vector<PetscInt> range(ranges, ranges + size + 1);
  FEDEM_PETSC(DMRestoreGlobalVector(mesh.dm(), &g));
  std::vector<PetscSFNode> remote;
  remote.reserve(2 * static_cast<std::size_t>(next_shared - owned_slots_));
  std::string bad;
  for (PetscInt v = 0; v < nv && bad.empty(); ++v) {
    if (mesh.owned(v)) continue;
    const PetscInt gdof = mesh.global_dof(v);
    const int owner =
        static_cast<int>(std::upper_bound(range.begin(), range.end(), gdof) - range.begin()) - 1;
    if (owner < 0 || owner >= size) {
      bad = "FE assembly: shared node " + std::to_string(mesh.node_id(v)) + " has no owner";
      break;
    }
    const PetscInt root = 2 * (gdof - range[owner]);  // 2 words per dof
    for (PetscInt w = 0; w < 6; ++w) remote.push_back({owner, root + w});
  }
  check_collective(comm_, bad);
  FEDEM_PETSC(PetscSFCreate(comm_, &sf_));
  FEDEM_PETSC(PetscSFSetGraph(sf_, 2 * owned_slots_, static_cast<PetscInt>(remote.size()), nullptr,
                              PETSC_COPY_VALUES, remote.data(), PETSC_COPY_VALUES));
  FEDEM_PETSC(PetscSFSetUp(sf_));
  sum_.set(sf_);
}

ExactAssembly::~ExactAssembly() {
  PetscSFDestroy(&sf_);
}

std::vector<ExactSum> &ExactAssembly::begin() {
  if (!clear_) std::fill(acc_.begin(), acc_.end(), ExactSum{});  // an assembly that did not finish
  clear_ = false;
  return acc_;
}

void ExactAssembly::finish(PetscScalar *out, bool add, double inv_unit) {
  // Roots and leaves are the two parts of one array (owned slots, then shared ones).
  std::int64_t *words = reinterpret_cast<std::int64_t *>(acc_.data());
  sum_.reduce(words + 2 * owned_slots_, words);
  if (add)
    for (PetscInt d = 0; d < owned_slots_; ++d) {
      out[d] += to_double(acc_[d]) * inv_unit;
      acc_[d] = ExactSum{};
    }
  else
    for (PetscInt d = 0; d < owned_slots_; ++d) {
      out[d] = to_double(acc_[d]) * inv_unit;
      acc_[d] = ExactSum{};
    }
  std::fill(acc_.begin() + owned_slots_, acc_.end(), ExactSum{});
  clear_ = true;
}

void ExactAssembly::reduce_max(std::vector<double> &words) const {
  FEDEM_PETSC(PetscSFReduceBegin(sf_, MPI_DOUBLE, words.data() + 2 * owned_slots_, words.data(), MPI_MAX));
  FEDEM_PETSC(PetscSFReduceEnd(sf_, MPI_DOUBLE, words.data() + 2 * owned_slots_, words.data(), MPI_MAX));
}

double exact_unit(double bound) {
  if (!(bound > 0) || !std::isfinite(bound)) return 1;
  int e = 0;
  std::frexp(bound, &e);  // bound in [2^(e-1), 2^e)
  return std::ldexp(1.0, 41 - e);
}

}  // namespace fedem
