// DemSystem's collective measurements: counts, momentum, kinetic energy, weight, the unbalanced
// force ratio, wall forces, the contacts for output, and the memory the engine holds.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/contact_batch.hpp"
#include "dem/dem_system.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

DemCounts DemSystem::counts() const {
  std::int64_t local[4] = {static_cast<std::int64_t>(ps_.n_owned), n_contacts_, n_wall_contacts_, 0};
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_.a[k] < ps_.n_owned) ++local[3];
  std::int64_t g[4];
  MPI_Allreduce(local, g, 4, MPI_INT64_T, MPI_SUM, comm_);
  return {g[0], g[1], g[2], g[3]};
}

Vec3 DemSystem::total_momentum() const {
  double local[3] = {0, 0, 0}, g[3];
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const double m = 1.0 / ps_.inv_mass[i];
    local[0] += m * ps_.v[i].x;
    local[1] += m * ps_.v[i].y;
    local[2] += m * ps_.v[i].z;
  }
  MPI_Allreduce(local, g, 3, MPI_DOUBLE, MPI_SUM, comm_);
  return {g[0], g[1], g[2]};
}

double DemSystem::kinetic_energy() const {
  // A fixed-point sum against a bound agreed by all ranks: the same bits at any rank count.
  auto energy = [this](std::size_t i) {
    return 0.5 * norm2(ps_.v[i]) / ps_.inv_mass[i] + 0.5 * norm2(ps_.w[i]) / ps_.inv_inertia[i];
  };
  double mx = 0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) mx = std::max(mx, energy(i));
  mx = global_max(comm_, mx);
  const std::int64_t n = global_sum(comm_, static_cast<std::int64_t>(ps_.n_owned));
  if (mx == 0 || n == 0) return 0.0;
  FixedPointSum sum(mx * static_cast<double>(n));
  for (std::size_t i = 0; i < ps_.n_owned; ++i) sum.add(energy(i));
  return sum.finish(comm_);
}

double DemSystem::weight() const {
  ExactSum s;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) s.add(-p_.gravity.z / ps_.inv_mass[i]);
  return global_sum_value(comm_, s);
}

double DemSystem::unbalanced_force_ratio() {
  return unbalanced_ratio([](Vec3) { return true; }, true);
}

double DemSystem::unbalanced_force_ratio_near(double x, double z, double radius) {
  const double r2 = radius * radius;
  return unbalanced_ratio([=](Vec3 p) { return (p.x - x) * (p.x - x) + (p.z - z) * (p.z - z) <= r2; }, false);
}

template <class Within>
double DemSystem::unbalanced_ratio(Within within, bool with_external) {
  ensure_ghosts_current();
  // Reproducible at any rank count (it decides when a stage is in equilibrium): every term goes
  // into a fixed-point sum against a bound agreed by all ranks.
  // Net force of each particle in the last step, from the acceleration the integrator kept.
  // Frozen particles (set_freeze_level) are left out: they are held, not in equilibrium.
  std::vector<double> net, fn;
  if (acc2_.size() == ps_.n_owned)
    for (std::size_t i = 0; i < ps_.n_owned; ++i)
      if (!frozen_[i] && within(ps_.x[i])) net.push_back(std::sqrt(acc2_[i]) / ps_.inv_mass[i]);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const std::uint32_t a = pairs_.a[k], b = pairs_.b[k];
    if (a >= ps_.n_owned) continue;  // each pair once: on the rank owning A
    const double dn = ps_.r[a] + ps_.r[b] - norm(ps_.x[b] - ps_.x[a]);
    if (dn > 0 && within(0.5 * (ps_.x[a] + ps_.x[b]))) fn.push_back(pairs_.kn[k] * dn);
  }
  for (std::size_t m = 0; m < wl_i_.size(); ++m) {
    const std::uint32_t i = wl_i_[m];
    const Wall &wall = walls_[wl_w_[m]];
    const double dn = ps_.r[i] - face_gap(wall, ps_.x[i]).distance;
    const PairMaterial &pm = wall_pair_[wl_w_[m] * mats_.count() + ps_.mat[i]];
    if (dn > 0 && within(ps_.x[i]))
      fn.push_back(normal_stiffness(pm.young_a, ps_.r[i], pm.young_b, ps_.r[i]) * dn);
  }
  if (with_external && external_ != nullptr) external_->normal_forces(fn);
  double mx_local = 0;
  for (double v : net) mx_local = std::max(mx_local, v);
  for (double v : fn) mx_local = std::max(mx_local, v);
  const double mx = global_max(comm_, mx_local);
  const std::int64_t n = global_sum(comm_, static_cast<std::int64_t>(net.size()));
  const std::int64_t nc = global_sum(comm_, static_cast<std::int64_t>(fn.size()));
  // No step since set_particles or restore_state (no net forces yet), or nothing in contact.
  if (n == 0 || nc == 0 || mx == 0) return std::numeric_limits<double>::infinity();
  FixedPointSum s_net(mx * static_cast<double>(n)), s_fn(mx * static_cast<double>(nc));
  for (double v : net) s_net.add(v);
  for (double v : fn) s_fn.add(v);
  const double sum_net = s_net.finish(comm_), sum_fn = s_fn.finish(comm_);
  if (sum_fn == 0) return std::numeric_limits<double>::infinity();
  return (sum_net / static_cast<double>(n)) / (sum_fn / static_cast<double>(nc));
}

Vec3 DemSystem::wall_force(int k) const {
  finish_wall_sums();
  ExactSum s[3] = {wall_sums_[k * kWallSums], wall_sums_[k * kWallSums + 1], wall_sums_[k * kWallSums + 2]};
  sum_over_ranks(comm_, s, 3);
  return {s[0].value(), s[1].value(), s[2].value()};
}

std::vector<DemSystem::ContactView> DemSystem::contacts() {
  ensure_ghosts_current();
  std::vector<ContactView> out;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const std::uint32_t a = pairs_.a[k], b = pairs_.b[k];
    if (a >= ps_.n_owned) continue;  // the rank owning A reports the pair
    const Vec3 d = ps_.x[b] - ps_.x[a];
    const double dn = ps_.r[a] + ps_.r[b] - norm(d);
    if (dn <= 0) continue;
    out.push_back({ps_.gid[a], ps_.gid[b], d, pairs_.kn[k] * dn, pairs_.history(k).ft});
  }
  return out;
}

std::size_t DemSystem::memory_bytes() const {
  auto cap = [](const auto &v) { return v.capacity() * sizeof(v[0]); };
  std::size_t b = ps_.bytes() + cap(permute_buffer_);
  b += cap(records_.offset) + cap(records_.partner) + cap(records_.hist) + cap(record_row_);
  b += cap(cell_start_) + cap(cell_of_) + cap(order_) + pairs_.bytes() + sizeof(ContactBatch);
  b += cap(wl_i_) + cap(wl_w_) + cap(wl_ft_) + cap(wall_terms_) + cap(buf_.send[0]) + cap(buf_.send[1]) +
       cap(buf_.recv[0]) + cap(buf_.recv[1]);
  return b;
}

}  // namespace fedem
