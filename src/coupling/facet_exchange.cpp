#include "coupling/facet_exchange.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "fem/fe_model.hpp"
#include "mpi/error.hpp"

namespace fedem {

namespace {

constexpr int kQuadWords = 9;  // quad id, 4 node ids, 4 PETSc global vertex numbers

}  // namespace

FacetExchange::FacetExchange(const FeModel &model) : comm_(model.comm()) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  const FeMesh &mesh = model.mesh();
  PetscInt n_owned = mesh.num_owned_nodes();
  std::vector<PetscInt> counts(size_);
  MPI_Allgather(&n_owned, 1, MPIU_INT, counts.data(), 1, MPIU_INT, comm_);
  owned_start_.assign(size_ + 1, 0);
  for (int k = 0; k < size_; ++k) owned_start_[k + 1] = owned_start_[k] + counts[k];
  root_vertex_.assign(static_cast<std::size_t>(n_owned), -1);
  std::string bad;
  for (PetscInt v = 0; v < mesh.num_nodes() && bad.empty(); ++v) {
    if (!mesh.owned(v)) continue;
    const PetscInt k = mesh.node_global_index(v) - owned_start_[rank_];
    if (k < 0 || k >= n_owned || root_vertex_[k] >= 0)
      bad = "FacetExchange: owned FE vertices are not numbered contiguously (internal error)";
    else
      root_vertex_[k] = v;
  }
  check_collective(comm_, bad);
}

FacetExchange::~FacetExchange() {
  PetscSFDestroy(&sf3_);
  PetscSFDestroy(&sf6_);
}

void FacetExchange::distribute(const FeModel &model, const std::vector<double> &x_local,
                               const std::vector<double> &bounds, double margin) {
  const FeMesh &mesh = model.mesh();
  if (static_cast<int>(bounds.size()) != size_ + 1)
    throw Error("FacetExchange::distribute: " + std::to_string(bounds.size()) + " slab bounds for " +
                std::to_string(size_) + " ranks (internal error)");
  // 1. Which ranks need each of this rank's quads: slabs are ordered along x, so the ranks whose
  //    grown slab overlaps [xlo, xhi] are a contiguous range.
  std::vector<std::vector<std::int64_t>> out(size_);
  for (const SurfaceFace &s : model.surface_faces()) {
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
    for (int k = 0; k < 4; ++k) {
      const double x = x_local[3 * static_cast<std::size_t>(s.nodes[k])];
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
    }
    // First rank whose grown upper bound exceeds xlo; last whose grown lower bound is <= xhi.
    int k0 = 0;
    while (k0 < size_ - 1 && bounds[k0 + 1] + margin <= xlo) ++k0;
    for (int k = k0; k < size_ && (k == 0 || bounds[k] - margin <= xhi); ++k) {
      auto &o = out[k];
      o.push_back(6 * mesh.cell_id(s.cell) + s.face);
      for (int j = 0; j < 4; ++j) o.push_back(mesh.node_id(s.nodes[j]));
      for (int j = 0; j < 4; ++j) o.push_back(mesh.node_global_index(s.nodes[j]));
    }
  }
  // 2. Sparse exchange: counts to everyone (P integers), then only the quads that are needed.
  std::vector<int> scount(size_), rcount(size_), sdisp(size_), rdisp(size_);
  for (int k = 0; k < size_; ++k) scount[k] = static_cast<int>(out[k].size());
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm_);
  std::vector<std::int64_t> sbuf, rbuf;
  for (int k = 0; k < size_; ++k) {
    sdisp[k] = static_cast<int>(sbuf.size());
    sbuf.insert(sbuf.end(), out[k].begin(), out[k].end());
  }
  int rtotal = 0;
  for (int k = 0; k < size_; ++k) {
    rdisp[k] = rtotal;
    rtotal += rcount[k];
  }
  rbuf.resize(static_cast<std::size_t>(rtotal));
  MPI_Alltoallv(sbuf.data(), scount.data(), sdisp.data(), MPI_INT64_T, rbuf.data(), rcount.data(),
                rdisp.data(), MPI_INT64_T, comm_);

  // 3. The holder's tables in canonical order: quads by id, nodes by id.
  const std::size_t nq = rbuf.size() / kQuadWords;
  std::vector<std::size_t> order(nq);
  for (std::size_t q = 0; q < nq; ++q) order[q] = q;
  std::sort(order.begin(), order.end(),
            [&rbuf](std::size_t a, std::size_t b) { return rbuf[a * kQuadWords] < rbuf[b * kQuadWords]; });
  std::vector<std::pair<std::int64_t, PetscInt>> nodes;  // (node id, global vertex)
  nodes.reserve(4 * nq);
  for (std::size_t q = 0; q < nq; ++q)
    for (int j = 0; j < 4; ++j)
      nodes.push_back({rbuf[q * kQuadWords + 1 + j], static_cast<PetscInt>(rbuf[q * kQuadWords + 5 + j])});
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<std::int64_t> quad_ids, node_ids(nodes.size());
  std::vector<std::array<std::uint32_t, 4>> corners;
  std::vector<PetscInt> petsc(nodes.size()), fe_local(nodes.size(), -1);
  for (std::size_t s = 0; s < nodes.size(); ++s) {
    node_ids[s] = nodes[s].first;
    petsc[s] = nodes[s].second;
  }
  quad_ids.reserve(nq);
  corners.reserve(nq);
  std::string bad;
  for (std::size_t i = 0; i < nq; ++i) {
    const std::int64_t *w = &rbuf[order[i] * kQuadWords];
    if (!quad_ids.empty() && quad_ids.back() == w[0]) {
      bad = "FacetExchange: quad " + std::to_string(w[0]) + " received twice (internal error)";
      break;
    }
    quad_ids.push_back(w[0]);
    std::array<std::uint32_t, 4> c{};
    for (int j = 0; j < 4; ++j) {
      const auto it = std::lower_bound(nodes.begin(), nodes.end(),
                                       std::make_pair(w[1 + j], std::numeric_limits<PetscInt>::min()));
      c[j] = static_cast<std::uint32_t>(it - nodes.begin());
    }
    corners.push_back(c);
  }
  check_collective(comm_, bad);
  facets_ = InterfaceFacets(std::move(quad_ids), std::move(corners), std::move(node_ids), std::move(petsc),
                            std::move(fe_local), std::vector<Vec3>(nodes.size()));
  build_sfs();
}

void FacetExchange::build_sfs() {
  const std::size_t nleaf = facets_.num_nodes();
  // The graph is a function of the held nodes' global numbers alone. Most redistributions leave
  // every rank holding the nodes it held: then the SFs (and the gather's multi-SF) are kept. The
  // SFs are made collectively, so all ranks decide together.
  std::vector<PetscInt> leaves(nleaf);
  for (std::size_t s = 0; s < nleaf; ++s) leaves[s] = facets_.node_petsc_index(static_cast<std::uint32_t>(s));
  int same = sf3_ != nullptr && sf6_ != nullptr && leaves == sf_leaves_;
  MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_LAND, comm_);
  if (same) return;
  sf_leaves_.clear();
  PetscSFDestroy(&sf3_);
  PetscSFDestroy(&sf6_);
  const PetscInt nroot = static_cast<PetscInt>(root_vertex_.size());
  std::vector<PetscSFNode> r3(3 * nleaf), r6(6 * nleaf);
  for (std::size_t s = 0; s < nleaf; ++s) {
    const PetscInt g = leaves[s];
    const int owner = static_cast<int>(std::upper_bound(owned_start_.begin(), owned_start_.end(), g) -
                                       owned_start_.begin()) -
                      1;
    if (owner < 0 || owner >= size_)
      throw Error("FacetExchange: vertex " + std::to_string(g) + " has no owner (internal error)");
    const PetscInt k = g - owned_start_[owner];
    for (int d = 0; d < 3; ++d) r3[3 * s + d] = {owner, 3 * k + d};
    for (int d = 0; d < 6; ++d) r6[6 * s + d] = {owner, 6 * k + d};
  }
  FEDEM_PETSC(PetscSFCreate(comm_, &sf3_));
  FEDEM_PETSC(PetscSFSetGraph(sf3_, 3 * nroot, static_cast<PetscInt>(3 * nleaf), nullptr, PETSC_COPY_VALUES,
                              r3.data(), PETSC_COPY_VALUES));
  FEDEM_PETSC(PetscSFSetUp(sf3_));
  FEDEM_PETSC(PetscSFCreate(comm_, &sf6_));
  FEDEM_PETSC(PetscSFSetGraph(sf6_, 6 * nroot, static_cast<PetscInt>(6 * nleaf), nullptr, PETSC_COPY_VALUES,
                              r6.data(), PETSC_COPY_VALUES));
  FEDEM_PETSC(PetscSFSetUp(sf6_));
  sum6_.set(sf6_);
  sf_leaves_ = std::move(leaves);
}

void FacetExchange::broadcast(const std::vector<Vec3> &root, std::vector<Vec3> &leaf) const {
  if (root.size() != root_vertex_.size())
    throw Error("FacetExchange::broadcast: " + std::to_string(root.size()) + " root values for " +
                std::to_string(root_vertex_.size()) + " owned nodes (internal error)");
  leaf.resize(facets_.num_nodes());
  static_assert(sizeof(Vec3) == 3 * sizeof(PetscReal), "Vec3 is sent as 3 reals");
  const auto *r = reinterpret_cast<const PetscReal *>(root.data());
  auto *l = reinterpret_cast<PetscReal *>(leaf.data());
  FEDEM_PETSC(PetscSFBcastBegin(sf3_, MPIU_REAL, r, l, MPI_REPLACE));
  FEDEM_PETSC(PetscSFBcastEnd(sf3_, MPIU_REAL, r, l, MPI_REPLACE));
}

void FacetExchange::reduce(const std::vector<ExactSum> &leaf, std::vector<ExactSum> &root) {
  if (leaf.size() != 3 * facets_.num_nodes() || root.size() != 3 * root_vertex_.size())
    throw Error("FacetExchange::reduce: wrong array sizes (internal error)");
  static_assert(sizeof(ExactSum) == 2 * sizeof(std::int64_t), "an ExactSum is sent as 2 words");
  sum6_.reduce(reinterpret_cast<const std::int64_t *>(leaf.data()),
               reinterpret_cast<std::int64_t *>(root.data()));
}

}  // namespace fedem
