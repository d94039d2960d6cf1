// The parallel plumbing of the interface (docs/design.md, "Decomposition"): which DEM rank holds which
// facets, node data from the FE owners to the facet holders, and facet forces from the holders back into the
// owning FE nodes.
//
// Holders. The FE mesh lives in METIS parts, the particles in x-slabs, on the same ranks; the two
// partitions are unrelated. distribute() sends every surface quad of a rank's FE part to each rank
// whose slab, grown by a margin, overlaps the quad's x range (the quads of one DEM rank come from
// whichever FE ranks own them: a sparse exchange of the quads that are needed, never the whole
// mesh). A holder keeps its quads in ascending quad id and its nodes in ascending node id, so its
// tables do not depend on which FE rank sent what.
//
// Roots and leaves. The roots are the FE nodes this rank owns, root k being the owned node with
// PETSc global vertex number (first owned + k); the leaves are the node slots of the held facets.
// Two PetscSFs over the same graph move node data: broadcast() copies Vec3s root -> leaf (every
// holder gets the owner's bits), reduce() adds ExactSum words leaf -> root as integers
// (mpi/sf_word_sum.hpp), so a node's force does not depend on how its contributions were spread
// over ranks.
#pragma once
#include <petscsf.h>

#include <vector>

#include "coupling/interface_facets.hpp"
#include "mpi/exact_sum.hpp"
#include "mpi/sf_word_sum.hpp"

namespace fedem {

class FeModel;

class FacetExchange {
 public:
  // Collective: the root layout of the model's owned nodes.
  explicit FacetExchange(const FeModel &model);
  ~FacetExchange();
  FacetExchange(const FacetExchange &) = delete;
  FacetExchange &operator=(const FacetExchange &) = delete;

  // Collective. Quads of the model's active surface, with corners at `x_local` (3 per local FE
  // node, m), go to every rank k with [bounds[k] - margin, bounds[k+1] + margin) overlapping the
  // quad's x range (bounds: the slab boundaries, size ranks + 1, ends may be +-infinity). The held
  // facets' node positions are left at zero: broadcast them next.
  void distribute(const FeModel &model, const std::vector<double> &x_local, const std::vector<double> &bounds,
                  double margin);

  const InterfaceFacets &facets() const { return facets_; }
  InterfaceFacets &facets() { return facets_; }

  std::size_t num_roots() const { return root_vertex_.size(); }
  // Local FE vertex of root k (an owned node).
  PetscInt root_vertex(std::size_t k) const { return root_vertex_[k]; }

  // Collective: leaf[s] = root value of slot s's node (leaf resized to the held nodes).
  void broadcast(const std::vector<Vec3> &root, std::vector<Vec3> &leaf) const;
  // Collective: root[k] += sum of the leaf values of root k's node over every holder (3 per slot /
  // per root: x, y, z).
  void reduce(const std::vector<ExactSum> &leaf, std::vector<ExactSum> &root);

 private:
  void build_sfs();

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<PetscInt> owned_start_;  // first owned global vertex of each rank, plus the total
  std::vector<PetscInt> root_vertex_;
  InterfaceFacets facets_;
  PetscSF sf3_ = nullptr;            // 3 reals per node
  PetscSF sf6_ = nullptr;            // 6 int64 per node (3 ExactSums)
  std::vector<PetscInt> sf_leaves_;  // the held nodes' global numbers the SFs were made for
  SfWordSum sum6_;                   // the words' sum over sf6_
};

}  // namespace fedem
