// DemSystem's force loop: pair forces in batches of touching pairs (the contact law vectorised
// over contiguous columns, contact_batch.hpp), then the wall forces and the ExternalInteraction's.
#include <algorithm>
#include <cstdint>

#include "dem/contact_batch.hpp"
#include "dem/dem_system.hpp"

namespace fedem {

namespace {

// A prefetch of an address given as an integer: it may lie past the end of an array (a prefetch
// never faults), which a pointer may not.
inline void prefetch(std::uintptr_t address) {
  __builtin_prefetch(reinterpret_cast<const void *>(address));
}

// The contact law over a batch of touching pairs whose inputs were copied into contiguous columns:
// no gathers, no aliasing, a branch-free kernel, so that the loop vectorises. With one material
// pair (Uniform) its constants are taken from `uniform`, not from the columns.
template <bool Uniform>
void contact_batch(ContactBatch &__restrict c, int m, double dt, const PairMaterial uniform) {
  for (int j = 0; j < m; ++j) {
    PairMaterial pm = uniform;
    if (!Uniform)
      pm.kt_kn = c.kt_kn[j], pm.friction = c.mu[j], pm.rolling_beta = c.beta[j], pm.rolling_eta = c.eta[j];
    ContactHistory h{{c.h[0][j], c.h[1][j], c.h[2][j]}, {c.h[3][j], c.h[4][j], c.h[5][j]}};
    PairForce o;
    sphere_sphere(pm, c.kn[j], Vec3{c.d[0][j], c.d[1][j], c.d[2][j]}, {c.va[0][j], c.va[1][j], c.va[2][j]},
                  {c.vb[0][j], c.vb[1][j], c.vb[2][j]}, {c.wa[0][j], c.wa[1][j], c.wa[2][j]},
                  {c.wb[0][j], c.wb[1][j], c.wb[2][j]}, c.ra[j], c.rb[j], dt, h, o);
    c.h[0][j] = h.ft.x, c.h[1][j] = h.ft.y, c.h[2][j] = h.ft.z;
    c.h[3][j] = h.roll.x, c.h[4][j] = h.roll.y, c.h[5][j] = h.roll.z;
    c.f[0][j] = o.force_on_b.x, c.f[1][j] = o.force_on_b.y, c.f[2][j] = o.force_on_b.z;
    c.ta[0][j] = o.torque_on_a.x, c.ta[1][j] = o.torque_on_a.y, c.ta[2][j] = o.torque_on_a.z;
    c.tb[0][j] = o.torque_on_b.x, c.tb[1][j] = o.torque_on_b.y, c.tb[2][j] = o.torque_on_b.z;
  }
}

}  // namespace

void DemSystem::note_deep_overlap(const ContactBatch &c, int m) {
  for (int j = 0; j < m; ++j) {
    const double d = std::sqrt(c.d[0][j] * c.d[0][j] + c.d[1][j] * c.d[1][j] + c.d[2][j] * c.d[2][j]);
    if (d >= std::max(c.ra[j], c.rb[j])) continue;
    const std::size_t q = c.pair[j];
    deep_overlap_ = "step " + std::to_string(step_ + 1) + ": particles " +
                    std::to_string(ps_.gid[pairs_.a[q]]) + " and " + std::to_string(ps_.gid[pairs_.b[q]]) +
                    " overlap by " + std::to_string(c.ra[j] + c.rb[j] - d) +
                    " m, more than the smaller radius: the time step " + std::to_string(dt_) +
                    " s is far above the stable one for this stiffness (-dem_dt, -dem_dt_safety)";
    return;
  }
}

void DemSystem::finish_wall_sums() const {
  for (const WallTerms &w : wall_terms_) {
    ExactSum *sums = &wall_sums_[w.wall * kWallSums];
    for (int c = 0; c < kWallSums; ++c) sums[c].add(w.t[c]);
  }
  wall_terms_.clear();
}

void DemSystem::compute_forces() {
  PhaseScope s(t_force_);
  const std::size_t n_owned = ps_.n_owned;
  // Owned particles' sums were zeroed by the integrator (it reads them last); ghosts' are scratch.
  std::fill(ps_.f.begin() + n_owned, ps_.f.end(), Vec3{});
  std::fill(ps_.t.begin() + n_owned, ps_.t.end(), Vec3{});
  const double dt = dt_;
  const int *mat = ps_.mat.data();
  const double *__restrict rad = ps_.r.data();
  const Vec3 *__restrict x = ps_.x.data(), *__restrict v = ps_.v.data(), *__restrict w = ps_.w.data();
  Vec3 *f = ps_.f.data(), *t = ps_.t.data();
  const std::uint32_t *__restrict pa = pairs_.a.data(), *__restrict pb = pairs_.b.data();
  const double *__restrict kn = pairs_.kn.data();
  const std::uint16_t *__restrict pm = pairs_.pm.data();
  ContactHistory *__restrict hist = pairs_.hist.data();
  std::uint8_t *__restrict live = pairs_.live.data();
  const PairMaterial *__restrict pmat = &mats_.pair(0, 0);
  const bool uniform = mats_.count() == 1;
  std::int64_t ncontact = 0;
  const std::size_t npairs = pairs_.size();
  // Pairs in blocks of ContactBatch::kSize:
  //   1. the overlap test, branch-free (whether a pair touches is a coin toss, and a mispredicted
  //      branch per pair would stall the loads of the following pairs). It writes every pair's
  //      separation and radii into the next free batch slot and keeps the slot only if the pair
  //      touches; the pairs that just separated are listed too (they lose their history);
  //   2. the rest of the touching pairs' inputs copied into the batch's columns;
  //   3. the contact law, vectorised over the batch;
  //   4. histories written back and forces summed into the particles in canonical pair order, so
  //      that every particle's force is summed in the same order at any np.
  ContactBatch &c = *batch_;
  for (std::size_t k0 = 0; k0 < npairs; k0 += ContactBatch::kSize) {
    const std::size_t k1 = std::min(npairs, k0 + ContactBatch::kSize);
    int m = 0, ns = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t a = pa[k], b = pb[k];
      const double ra = rad[a], rb = rad[b], rsum = ra + rb;
      const Vec3 d = x[b] - x[a];
      c.pair[m] = k;
      c.d[0][m] = d.x, c.d[1][m] = d.y, c.d[2][m] = d.z;
      c.ra[m] = ra, c.rb[m] = rb;
      const bool touch = norm2(d) < rsum * rsum;
      // Software prefetches (with those of step 2, about -20 % of the loop on the 80k bench
      // bed): the history record of the pair a block ahead (a stream the hardware prefetcher
      // follows poorly in bursts), and B's velocity and spin, which step 2 reads if it touches.
      prefetch(reinterpret_cast<std::uintptr_t>(hist + k0) +
               (k - k0 + ContactBatch::kSize) * sizeof(ContactHistory));
      __builtin_prefetch(v + b);
      __builtin_prefetch(w + b);
      m += touch;
      c.separated[ns] = k;
      ns += !touch & (live[k] != 0);
    }
    for (int j = 0; j < ns; ++j) {
      const std::size_t q = c.separated[j];
      hist[q] = ContactHistory{};
      live[q] = 0;
    }
    for (int j = 0; j < m; ++j) {
      const std::size_t q = c.pair[j];
      const std::uint32_t a = pa[q], b = pb[q];
      const Vec3 va = v[a], vb = v[b], wa = w[a], wb = w[b];
      __builtin_prefetch(f + b, 1);  // step 4 adds to them
      __builtin_prefetch(t + b, 1);
      const ContactHistory h = hist[q];
      c.va[0][j] = va.x, c.va[1][j] = va.y, c.va[2][j] = va.z;
      c.vb[0][j] = vb.x, c.vb[1][j] = vb.y, c.vb[2][j] = vb.z;
      c.wa[0][j] = wa.x, c.wa[1][j] = wa.y, c.wa[2][j] = wa.z;
      c.wb[0][j] = wb.x, c.wb[1][j] = wb.y, c.wb[2][j] = wb.z;
      c.kn[j] = kn[q];
      c.h[0][j] = h.ft.x, c.h[1][j] = h.ft.y, c.h[2][j] = h.ft.z;
      c.h[3][j] = h.roll.x, c.h[4][j] = h.roll.y, c.h[5][j] = h.roll.z;
    }
    // The law runs over whole vectors: a scalar remainder loop would cost as much as the vectors.
    // The lanes past m hold earlier batches' finite inputs; their results are never read.
    const int m_lanes = (m + ContactBatch::kLanes - 1) / ContactBatch::kLanes * ContactBatch::kLanes;
    if (uniform) {
      contact_batch<true>(c, m_lanes, dt, pmat[0]);
    } else {
      for (int j = 0; j < m; ++j) {
        const PairMaterial &mp = pmat[pm[c.pair[j]]];
        c.kt_kn[j] = mp.kt_kn, c.mu[j] = mp.friction, c.beta[j] = mp.rolling_beta, c.eta[j] = mp.rolling_eta;
      }
      contact_batch<false>(c, m_lanes, dt, pmat[0]);
    }
    // An overlap beyond the smaller radius (a centre inside the other sphere) means a time step far
    // above the stable one: counted branch-free over the batch, reported at the next rebuild.
    int deep = 0;
    for (int j = 0; j < m; ++j) {
      const double dd = c.d[0][j] * c.d[0][j] + c.d[1][j] * c.d[1][j] + c.d[2][j] * c.d[2][j];
      const double rbig = c.ra[j] > c.rb[j] ? c.ra[j] : c.rb[j];
      deep += dd < rbig * rbig;
    }
    if (deep > 0 && deep_overlap_.empty()) note_deep_overlap(c, m);
    for (int j = 0; j < m; ++j) {
      const std::size_t q = c.pair[j];
      hist[q] = ContactHistory{{c.h[0][j], c.h[1][j], c.h[2][j]}, {c.h[3][j], c.h[4][j], c.h[5][j]}};
      live[q] = 1;
      const std::uint32_t a = pa[q], b = pb[q];
      const Vec3 fb{c.f[0][j], c.f[1][j], c.f[2][j]};
      f[b] += fb;
      f[a] -= fb;
      t[a] += Vec3{c.ta[0][j], c.ta[1][j], c.ta[2][j]};
      t[b] += Vec3{c.tb[0][j], c.tb[1][j], c.tb[2][j]};
      ncontact += a < n_owned;
    }
  }
  // Walls and body faces: the particle's force, and the face's load (force, moment about its
  // body's reference, contact stiffness) as exact sums, so that a servo moves the same at any np.
  std::fill(wall_sums_.begin(), wall_sums_.end(), ExactSum{});
  std::fill(wall_contacts_count_.begin(), wall_contacts_count_.end(), 0);
  wall_terms_.clear();
  wall_eager_.resize(walls_.size());
  for (std::size_t k = 0; k < walls_.size(); ++k)
    wall_eager_[k] = bodies_[walls_[k].body].motion.kind == MotionKind::servo;
  std::int64_t nwall = 0;
  const int nm = mats_.count();
  WallForce wf;
  for (std::size_t m = 0; m < wl_i_.size(); ++m) {
    const std::uint32_t i = wl_i_[m], wi = wl_w_[m];
    if (!sphere_wall(wall_pair_[wi * nm + mat[i]], walls_[wi], x[i], v[i], w[i], rad[i], dt, wl_ft_[m], wf))
      continue;
    f[i] += wf.force;
    t[i] += wf.torque;
    const Body &body = bodies_[walls_[wi].body];
    const Vec3 on_wall = -wf.force, arm = wf.contact - (body.reference + body.displacement);
    const Vec3 moment = cross(arm, on_wall);
    const double terms[kWallSums] = {on_wall.x, on_wall.y, on_wall.z, moment.x, moment.y, moment.z, wf.kn};
    if (wall_eager_[wi]) {
      ExactSum *sums = &wall_sums_[wi * kWallSums];
      for (int c = 0; c < kWallSums; ++c) sums[c].add(terms[c]);
    } else {
      wall_terms_.push_back({wi, {terms[0], terms[1], terms[2], terms[3], terms[4], terms[5], terms[6]}});
    }
    ++wall_contacts_count_[wi];
    ++nwall;
  }
  n_contacts_ = ncontact;
  n_wall_contacts_ = nwall;
  if (external_ != nullptr) external_->add_forces(*this, f, t);
}

}  // namespace fedem
