#include "coupling/facet_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mpi/error.hpp"

namespace fedem {

FacetContacts::FacetContacts(FacetContactParams p)
    : p_(std::move(p)), cos_smooth_(std::cos(p_.smoothing_angle)) {
  if (p_.material.empty()) throw Error("FacetContacts: no pair material");
  if (!(p_.smoothing_angle >= 0 && p_.smoothing_angle < 1.5707963267948966))
    throw Error(
        "FacetContacts: the smoothing angle must be in [0, 90) deg: a right-angle corner has two contacts");
}

void FacetContacts::rebuild(const FacetGrid &grid, const InterfaceFacets &facets,
                            const ParticleSpan &particles, double reach) {
  n_particles_ = particles.n;
  cand_start_.assign(particles.n + 1, 0);
  cand_facet_.clear();
  cand_particles_.clear();
  const bool filter = std::isfinite(reach);
  for (std::size_t i = 0; i < particles.n; ++i) {
    const Vec3 x = particles.x[i];
    const double cut = particles.radius[i] + reach;
    for (std::uint32_t f : grid.candidates(x)) {
      if (filter) {
        // The grid's cells are coarse next to small facets (a geogrid rib's bricks are a few
        // millimetres, a grain about ten): the exact distance keeps the few facets that matter.
        const Triangle t = facets.triangle(f);
        const Vec3 nf = cross(t.b - t.a, t.c - t.a);
        const double area2 = norm(nf);
        if (area2 > 0 && dot(x - t.a, nf) < -reach * area2) continue;  // well behind the plane
        if (norm2(closest_point_on_triangle(x, t).point - x) >= cut * cut) continue;
      }
      cand_facet_.push_back(f);
    }
    cand_start_[i + 1] = cand_facet_.size();
    if (cand_start_[i + 1] > cand_start_[i]) cand_particles_.push_back(static_cast<std::uint32_t>(i));
  }
}

void FacetContacts::set_histories(const InterfaceFacets &facets, const std::vector<Carried> &carried) {
  kept_.clear();
  for (const Carried &c : carried) {
    const std::int64_t f = facets.find_facet(c.facet);
    if (f < 0) continue;
    FacetContactRecord rec{};
    rec.particle = c.particle;
    rec.facet = c.facet;
    rec.local_facet = static_cast<std::uint32_t>(f);
    rec.vertices = facets.vertex_ids(static_cast<std::size_t>(f));
    rec.ft = c.ft;
    kept_.push_back(rec);
  }
  std::sort(kept_.begin(), kept_.end(), [](const FacetContactRecord &a, const FacetContactRecord &b) {
    return a.particle != b.particle ? a.particle < b.particle : a.facet < b.facet;
  });
}

void FacetContacts::compute(const InterfaceFacets &facets, const ParticleSpan &particles, double dt,
                            Vec3 *force, Vec3 *torque, std::vector<NodalForce> &nodal) {
  if (particles.n != n_particles_)
    throw Error("FacetContacts::compute: " + std::to_string(particles.n) +
                " particles, the candidates were built for " + std::to_string(n_particles_));
  previous_.swap(kept_);
  kept_.clear();
  touching_ = 0;
  const auto by_pair = [](const FacetContactRecord &a, const FacetContactRecord &b) {
    return a.particle != b.particle ? a.particle < b.particle : a.facet < b.facet;
  };
  // Only the particles with candidates (a few percent of them next to a sheet), in index order.
  for (const std::uint32_t i : cand_particles_) {
    const Vec3 x = particles.x[i];
    const double r = particles.radius[i];
    touch_.clear();
    for (std::uint64_t k = cand_start_[i]; k < cand_start_[i + 1]; ++k) {
      FacetTouch t;
      const std::uint32_t f = cand_facet_[k];
      if (sphere_touches_triangle(x, r, facets.triangle(f), f, t)) touch_.push_back(t);
    }
    if (touch_.empty()) continue;
    const int nt = static_cast<int>(touch_.size());
    touching_ += nt;
    ids_.resize(nt);
    gid_.resize(nt);
    keep_.resize(nt);
    for (int k = 0; k < nt; ++k) {
      ids_[k] = facets.vertex_ids(touch_[k].facet);
      gid_[k] = facets.facet_id(touch_[k].facet);
    }
    select_facet_contacts(touch_.data(), ids_.data(), gid_.data(), nt, cos_smooth_, keep_.data());

    // This particle's records of the last step (sorted by particle, then facet).
    const std::int64_t pid = particles.id[i];
    FacetContactRecord key{};
    key.particle = pid;
    key.facet = std::numeric_limits<std::int64_t>::min();
    const auto lo = std::lower_bound(previous_.begin(), previous_.end(), key, by_pair);
    auto hi = lo;
    while (hi != previous_.end() && hi->particle == pid) ++hi;
    used_.assign(static_cast<std::size_t>(hi - lo), 0);
    // The kept contacts in facet-id order, so that the spring hand-over and the force sums do not
    // depend on the order the candidates were found in.
    order_.clear();
    for (int k = 0; k < nt; ++k)
      if (keep_[k]) order_.push_back(k);
    std::sort(order_.begin(), order_.end(), [this](int a, int b) { return gid_[a] < gid_[b]; });
    const std::size_t first_new = kept_.size();
    has_spring_.assign(order_.size(), 0);
    // Pass 1: contacts that continue on the same facet take their own spring.
    for (int k : order_) {
      FacetContactRecord rec{};
      rec.particle = pid;
      rec.index = static_cast<std::uint32_t>(i);
      rec.facet = gid_[k];
      rec.local_facet = touch_[k].facet;
      rec.vertices = ids_[k];
      for (auto it = lo; it != hi; ++it)
        if (it->facet == rec.facet) {
          rec.ft = it->ft;
          has_spring_[kept_.size() - first_new] = 1;
          used_[it - lo] = 1;
        }
      kept_.push_back(rec);
    }
    // Pass 2: a new contact on a neighbour of a facet left behind inherits that spring, once.
    for (std::size_t m = first_new; m < kept_.size(); ++m) {
      FacetContactRecord &rec = kept_[m];
      if (has_spring_[m - first_new]) continue;
      for (auto it = lo; it != hi; ++it)
        if (!used_[it - lo] && share_vertex(it->vertices, rec.vertices)) {
          rec.ft = it->ft;
          used_[it - lo] = 1;
          break;
        }
    }
    const PairMaterial &mat = p_.material[particles.material[i]];
    for (std::size_t m = first_new; m < kept_.size(); ++m) {
      FacetContactRecord &rec = kept_[m];
      const FacetTouch &t = touch_[order_[m - first_new]];
      WallForce out;
      sphere_facet_force(mat, t, particles.v[i], particles.w[i], r, facets.velocity_at(t.facet, t.cp.w), dt,
                         rec.ft, out);
      force[i] += out.force;
      torque[i] += out.torque;
      rec.feature = t.cp.feature;
      rec.point = t.cp.point;
      for (int d = 0; d < 3; ++d) rec.w[d] = t.cp.w[d];
      rec.force = out.force;
      rec.fn = out.fn;
      transfer_to_nodes(facets, rec.local_facet, rec.w, -out.force, nodal);
    }
  }
  std::sort(kept_.begin(), kept_.end(), by_pair);
}

}  // namespace fedem
