// DemSystem's neighbour list: the global cell grid's keys, the canonical sort of the particles
// held here (cell, then global id), and the half list of particle pairs and the wall candidates.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/dem_system.hpp"
#include "mpi/error.hpp"

namespace fedem {

std::int64_t DemSystem::cell_key(Vec3 x, int &ix, int &iy, int &iz) const {
  const Box &d = p_.domain;
  // Clamping per axis keeps the stencil exact: two points closer than a cell along an axis never
  // end up more than one cell apart after clamping.
  ix = std::min(nx_ - 1, std::max(0, static_cast<int>(std::floor((x.x - d.lo.x) / cell_))));
  iy = std::min(ny_ - 1, std::max(0, static_cast<int>(std::floor((x.y - d.lo.y) / cell_))));
  iz = std::min(nz_ - 1, std::max(0, static_cast<int>(std::floor((x.z - d.lo.z) / cell_))));
  return (static_cast<std::int64_t>(ix) * ny_ + iy) * nz_ + iz;
}

void DemSystem::sort_and_build_lists(bool at_build) {
  const std::size_t n = ps_.size(), n_owned = ps_.n_owned;
  // The positions binned and tested: the current ones at a rebuild (they become x_build), those
  // of the last rebuild when a restore rebuilds the interrupted run's lists. A reference to the
  // member: permute() below reorders the arrays in place.
  const std::vector<Vec3> &pos = at_build ? ps_.x_build : ps_.x;
  // 1. Bin everything held here into the local part of the global grid.
  int ixmin = nx_, ixmax = -1;
  std::vector<int> ixs(n);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    int ix, iy, iz;
    cell_key(pos[i], ix, iy, iz);
    ixs[i] = ix;
    ixmin = std::min(ixmin, ix);
    ixmax = std::max(ixmax, ix);
    cell_of_[i] = static_cast<std::uint32_t>(iy * nz_ + iz);
  }
  if (n == 0) ixmin = ixmax = 0;
  ix0_ = ixmin;
  nxl_ = ixmax - ixmin + 1;
  const std::size_t ncell = static_cast<std::size_t>(nxl_) * ny_ * nz_;
  for (std::size_t i = 0; i < n; ++i)
    cell_of_[i] += static_cast<std::uint32_t>(static_cast<std::size_t>(ixs[i] - ix0_) * ny_ * nz_);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  // 2. Canonical order inside a cell: by global id (insertion sort: a cell holds a few particles).
  for (std::size_t c = 0; c < ncell; ++c) {
    for (std::uint32_t a = cell_start_[c] + 1; a < cell_start_[c + 1]; ++a) {
      const std::uint32_t v = order_[a];
      const std::int64_t g = ps_.gid[v];
      std::uint32_t b = a;
      while (b > cell_start_[c] && ps_.gid[order_[b - 1]] > g) {
        order_[b] = order_[b - 1];
        --b;
      }
      order_[b] = v;
    }
  }
  // 3. Store the owned particles in canonical order (neighbours near in memory).
  std::vector<std::size_t> perm;
  perm.reserve(n_owned);
  for (auto i : order_)
    if (i < n_owned) perm.push_back(i);
  std::vector<std::uint32_t> new_of(n);
  for (std::size_t k = 0; k < n_owned; ++k) new_of[perm[k]] = static_cast<std::uint32_t>(k);
  for (std::size_t i = n_owned; i < n; ++i) new_of[i] = static_cast<std::uint32_t>(i);
  ps_.permute(perm, permute_buffer_);
  std::vector<std::size_t> old_row(record_row_);
  for (std::size_t k = 0; k < n_owned; ++k) record_row_[k] = old_row[perm[k]];
  {
    std::vector<std::uint32_t> c2(n);
    for (std::size_t i = 0; i < n; ++i) c2[new_of[i]] = cell_of_[i];
    cell_of_.swap(c2);
  }
  for (auto &i : order_) i = new_of[i];
  for (int s = 0; s < 2; ++s)
    for (auto &i : ghost_send_[s]) i = new_of[i];

  // Frozen particles (set_freeze_level): wholly below the level at this rebuild. They keep still
  // and only serve as a boundary, so pairs of two frozen particles are left out of the list.
  // The integrator visits only the owned particles in moving_; the others' forces (summed by the
  // force loop from their pairs with moving particles) are zeroed here, their acceleration is 0.
  frozen_.assign(n, 0);
  if (freeze_level_ > -std::numeric_limits<double>::infinity())
    for (std::size_t i = 0; i < n; ++i) frozen_[i] = pos[i].z + ps_.r[i] < freeze_level_;
  moving_.clear();
  acc2_reset_ = true;  // the integrator zeroes them (a restore keeps none until the first step)
  for (std::size_t i = 0; i < n_owned; ++i) {
    if (!frozen_[i]) {
      moving_.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    ps_.v[i] = ps_.w[i] = ps_.f[i] = ps_.t[i] = Vec3{};
  }
  // Cells holding a particle that is not frozen: a frozen particle's stencil visits only these
  // (deep in a frozen bed, none), so the frozen bulk costs a pass, not a neighbour search.
  const bool any_frozen = std::find(frozen_.begin(), frozen_.end(), 1) != frozen_.end();
  cell_live_.assign(ncell, 1);
  if (any_frozen) {
    std::fill(cell_live_.begin(), cell_live_.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (!frozen_[i]) cell_live_[cell_of_[i]] = 1;
  }

  // 4. Half list over the forward stencil, histories looked up by partner id.
  const double skin = skin_;
  // Capacities persist between rebuilds (no allocation once sizes settle, no heap fragmentation);
  // the reserve avoids the 2x slack of push_back growth.
  const std::size_t expect = pairs_.size() + pairs_.size() / 16 + 64;
  pairs_.clear();
  pairs_.reserve(expect);
  const int nyz = ny_ * nz_, nm = mats_.count();
  std::string deep;
  auto deep_pair = [&](std::uint32_t i, std::uint32_t j, double d) {
    deep = "step " + std::to_string(step_) + ": particles " + std::to_string(ps_.gid[i]) + " and " +
           std::to_string(ps_.gid[j]) + " overlap by " + std::to_string(ps_.r[i] + ps_.r[j] - d) +
           " m, more than the smaller radius: the time step " + std::to_string(dt_) +
           " s is far above the stable one for this stiffness (-dem_dt, -dem_dt_safety)";
  };
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = order_[p];
    const std::uint32_t c = cell_of_[i];
    const int cx = static_cast<int>(c / nyz), cy = static_cast<int>((c / nz_) % ny_),
              cz = static_cast<int>(c % nz_);
    const Vec3 xi = pos[i];
    const double ri = ps_.r[i];
    const bool i_ghost = i >= n_owned;
    const std::int64_t gi = ps_.gid[i];
    const bool i_frozen = frozen_[i] != 0;
    auto consider = [&](std::uint32_t q_begin, std::uint32_t q_end) {
      for (std::uint32_t q = q_begin; q < q_end; ++q) {
        const std::uint32_t j = order_[q];
        if ((i_ghost && j >= n_owned) || (frozen_[i] & frozen_[j])) continue;
        const double cut = ri + ps_.r[j] + skin, d2 = norm2(pos[j] - xi);
        if (d2 >= cut * cut) continue;
        // A centre inside the other sphere: an overlap beyond a radius, which no stable step gives.
        const double rbig = std::max(ri, ps_.r[j]);
        if (d2 < rbig * rbig && deep.empty()) deep_pair(i, j, std::sqrt(d2));
        const bool i_is_a = gi < ps_.gid[j];
        const std::uint32_t a = i_is_a ? i : j, b = i_is_a ? j : i;
        const int ma = ps_.mat[a], mb = ps_.mat[b];
        const PairMaterial &pm = mats_.pair(ma, mb);
        const ContactHistory *h = records_.find(record_row_[a], ps_.gid[b]);
        pairs_.push(a, b, normal_stiffness(pm.young_a, ps_.r[a], pm.young_b, ps_.r[b]),
                    static_cast<std::uint16_t>(ma * nm + mb), h ? *h : ContactHistory{});
      }
    };
    if (!i_frozen || cell_live_[c]) consider(static_cast<std::uint32_t>(p + 1), cell_start_[c + 1]);
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = (dx ? -1 : 0); dy <= 1; ++dy)
        for (int dz = (dx || dy ? -1 : 1); dz <= 1; ++dz) {
          const int x2 = cx + dx, y2 = cy + dy, z2 = cz + dz;
          if (x2 >= nxl_ || y2 < 0 || y2 >= ny_ || z2 < 0 || z2 >= nz_) continue;
          const std::size_t c2 = (static_cast<std::size_t>(x2) * ny_ + y2) * nz_ + z2;
          if (i_frozen && !cell_live_[c2]) continue;
          consider(cell_start_[c2], cell_start_[c2 + 1]);
        }
  }

  check_collective(comm_, deep);

  // 5. Wall candidates of the owned particles: the faces within the particle's radius plus the
  // skin (bodies move less than half the skin between rebuilds, particles too); both parts of a
  // split cuboid, whichever side of the split the centre is on (it may cross it).
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  for (std::size_t i = 0; i < n_owned; ++i) {
    if (frozen_[i]) continue;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (!walls_[w].active || !bodies_[walls_[w].body].active) continue;
      const double gap = face_reach(walls_[w], pos[i]).distance;
      if (!(gap < ps_.r[i] + skin)) continue;
      wl_i_.push_back(static_cast<std::uint32_t>(i));
      wl_w_.push_back(static_cast<std::uint32_t>(w));
      const ContactHistory *h = records_.find(record_row_[i], wall_partner_id(static_cast<int>(w)));
      wl_ft_.push_back(h ? h->ft : Vec3{});
    }
  }
  if (!at_build)
    for (std::size_t i = 0; i < n_owned; ++i) ps_.x_build[i] = ps_.x[i];
}

}  // namespace fedem
