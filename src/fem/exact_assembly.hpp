// Nodal assembly and global sums of the FE module that give the same bits at any number of ranks
// and for any order of the cells on a rank (mpi/exact_sum.hpp: each term is added to 128-bit
// fixed-point words, and integer sums do not depend on their order).
//
// ExactAssembly: one ExactSum accumulator per local dof. Slot layout: the owned dofs first, in the
// order of the rank's part of a global Vec (slot d is owned dof d), then the dofs of the shared
// vertices (owned by a neighbour) in local vertex order; a vertex's 3 dofs are consecutive. An
// assembly adds every element's (or face's) nodal terms into the slots of its nodes, then finish()
// adds the shared slots' words into their owners' slots over a PetscSF as integers
// (mpi/sf_word_sum.hpp: a gather and the owners' own sums, PETSc 3.18's SF reduce having no fast
// path for 64-bit integer sums), and each owner converts its totals to doubles. The SF moves
// single words: 6 leaves per shared vertex (3 dofs x hi, lo), built once from the mesh's global
// dof offsets. The scratch is kept and cleared while it is converted, so an assembly allocates
// nothing and makes one pass over it after the element loop.
//
// Units: forces are summed in N (resolution 8.7e-19 N, range 4.4e12 N per dof); masses and other
// small quantities are scaled by a power of two (exact_unit, from a global max, so the same at any
// rank count) before they are added, and divided by it after the reduction. A term that is not
// finite or beyond ExactSum::kMaxTerm cannot be summed: the caller records it and reports it
// collectively (FeModel::summed_out_of_range, checked by DynamicRelaxation).
//
// MPI: sum_over_ranks and max_over_ranks below are single MPI_Allreduce calls (MPI_INT64_T words
// with MPI_SUM, doubles with MPI_MAX); they belong with src/mpi/reduce.hpp and are here only until
// that file offers array versions.
#pragma once
#include <petscsf.h>

#include <vector>

#include "fem/fe_mesh.hpp"
#include "mpi/exact_sum.hpp"
#include "mpi/reduce.hpp"  // sum_over_ranks, max_over_ranks
#include "mpi/sf_word_sum.hpp"

namespace fedem {

class ExactAssembly {
 public:
  // Collective: builds the SF of the mesh's shared vertices.
  explicit ExactAssembly(const FeMesh &mesh);
  ~ExactAssembly();
  ExactAssembly(const ExactAssembly &) = delete;
  ExactAssembly &operator=(const ExactAssembly &) = delete;

  // Slot of local vertex v's first dof.
  PetscInt slot(PetscInt v) const { return slot_[v]; }
  PetscInt owned_slots() const { return owned_slots_; }
  PetscInt slots() const { return static_cast<PetscInt>(acc_.size()); }
  // The accumulators, all zero (not collective).
  std::vector<ExactSum> &begin();
  // Collective: adds the shared slots' words into their owners' (integer sums), then out[d] =
  // total of slot d times inv_unit (add: out[d] += it) for the owned slots d, and leaves every
  // accumulator zero for the next begin() (in the same pass: no separate clearing of the array).
  void finish(PetscScalar *out, bool add, double inv_unit = 1);
  // Collective: the same graph for doubles, 2 per slot, combined with MPI_MAX (order independent,
  // so exact); `words` has 2 x slots() entries, the owned slots' results in the first 2 x
  // owned_slots().
  void reduce_max(std::vector<double> &words) const;

 private:
  MPI_Comm comm_;
  std::vector<PetscInt> slot_;
  PetscInt owned_slots_ = 0;
  std::vector<ExactSum> acc_;
  bool clear_ = true;     // every accumulator is zero
  PetscSF sf_ = nullptr;  // leaves: the shared slots' words; roots: the owned slots' words
  SfWordSum sum_;         // the words' integer sum over sf_
};

// ExactSum::value() (correctly rounded) without its 128-bit integer conversion, a libgcc call that
// would dominate the conversion loop after each assembly: the carry of lo into hi leaves
// hi' 2^-20 + lo' 2^-60 with lo' in [0, 2^40), two exact doubles whose rounded sum is the
// correctly rounded value whenever |hi'| < 2^53 (|value| < 8.6e9); value() otherwise. The same
// bits as value() (tests/fem/test_rank_invariance.cpp checks it).
inline double to_double(const ExactSum &s) {
  const std::int64_t hi = s.hi + (s.lo >> 40);  // arithmetic shift: floor(lo / 2^40)
  const std::int64_t lo = s.lo & ((std::int64_t{1} << 40) - 1);
  if (hi > -(std::int64_t{1} << 53) && hi < (std::int64_t{1} << 53))
    return static_cast<double>(hi) * 0x1p-20 + static_cast<double>(lo) * 0x1p-60;
  return s.value();
}

// The power of two 2^k with bound 2^k in [2^40, 2^41) (1 if bound is 0 or not finite): terms
// multiplied by it (exactly) keep any sum bounded by `bound` within ExactSum's range with 2x to
// spare, at a resolution of 2^-100 of the bound. `bound` must be the same on every rank (a global
// max) for the result to be.
double exact_unit(double bound);

}  // namespace fedem
