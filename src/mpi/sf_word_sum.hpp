// Integer sums over a PetscSF, leaves into roots: root word k += the sum of the leaf words that
// point at it, modulo 2^64 (what an integer MPI_SUM does, without signed overflow). For the words
// of ExactSums (mpi/exact_sum.hpp), whose sums do not depend on the order of the terms.
//
// PETSc 3.18's PetscSF has packing kernels for its own integer and real types, not for 64-bit
// integers: PetscSFReduce with MPI_INT64_T and MPI_SUM goes through its generic MPI_Reduce_local
// path, word by word (48 us for 4,000 words, six times a broadcast of as many). Here the words
// travel by PetscSFGather, a copy into one slot per leaf at its root (the multi-SF: root k's
// slots contiguous, after those of the roots before it), and each rank adds its roots' slots.
#pragma once
#include <petscsf.h>

#include <cstdint>
#include <vector>

namespace fedem {

class SfWordSum {
 public:
  // Collective over the SF's communicator: the roots' degrees, the multi-SF (made here, not in the
  // first reduce) and the slot buffer. The SF must outlive this object's use (it is not owned).
  void set(PetscSF sf);
  // Collective: root[k] += sum of the words of the leaves of root k (leaf and root as for
  // PetscSFReduce on this SF; they may be parts of one array).
  void reduce(const std::int64_t *leaf, std::int64_t *root);

 private:
  PetscSF sf_ = nullptr;
  PetscInt nroots_ = 0;
  const PetscInt *degree_ = nullptr;    // leaves per root (owned by the SF)
  std::vector<std::int64_t> gathered_;  // one slot per leaf, grouped by root
};

}  // namespace fedem
