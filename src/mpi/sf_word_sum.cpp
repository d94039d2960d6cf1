#include "mpi/sf_word_sum.hpp"

#include <string>

#include "mpi/error.hpp"

namespace fedem {

void SfWordSum::set(PetscSF sf) {
  sf_ = sf;
  FEDEM_PETSC(PetscSFGetGraph(sf_, &nroots_, nullptr, nullptr, nullptr));
  FEDEM_PETSC(PetscSFComputeDegreeBegin(sf_, &degree_));
  FEDEM_PETSC(PetscSFComputeDegreeEnd(sf_, &degree_));
  PetscSF multi = nullptr;
  FEDEM_PETSC(PetscSFGetMultiSF(sf_, &multi));
  PetscInt slots = 0;
  for (PetscInt k = 0; k < nroots_; ++k) slots += degree_[k];
  gathered_.assign(static_cast<std::size_t>(slots), 0);
}

void SfWordSum::reduce(const std::int64_t *leaf, std::int64_t *root) {
  if (sf_ == nullptr) throw Error("SfWordSum::reduce before set (internal error)");
  std::int64_t *g = gathered_.data();
  FEDEM_PETSC(PetscSFGatherBegin(sf_, MPIU_INT64, leaf, g));
  FEDEM_PETSC(PetscSFGatherEnd(sf_, MPIU_INT64, leaf, g));
  for (PetscInt k = 0; k < nroots_; ++k) {
    auto s = static_cast<std::uint64_t>(root[k]);
    for (PetscInt j = 0; j < degree_[k]; ++j) s += static_cast<std::uint64_t>(*g++);
    root[k] = static_cast<std::int64_t>(s);
  }
}

}  // namespace fedem
