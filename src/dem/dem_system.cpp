#include "dem/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "mpi/all_to_all.hpp"
#include "mpi/bit_cast.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

void put(std::vector<double> &out, Vec3 a) {
  out.push_back(a.x);
  out.push_back(a.y);
  out.push_back(a.z);
}
Vec3 get3(const double *&in) {
  Vec3 a{in[0], in[1], in[2]};
  in += 3;
  return a;
}
std::string vec_str(Vec3 a) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << a.x << ", " << a.y << ", " << a.z << ")";
  return s.str();
}

// What is wrong with a particle given to set_particles or restore_state ("" if nothing).
std::string particle_problem(std::int64_t gid, int mat, double r, Vec3 x, int nmat, const Box &d,
                             double margin) {
  if (!(r > 0) || !std::isfinite(r))
    return "particle " + std::to_string(gid) + " has radius " + std::to_string(r) + " (must be > 0)";
  if (mat < 0 || mat >= nmat)
    return "particle " + std::to_string(gid) + " has material " + std::to_string(mat) + " but only " +
           std::to_string(nmat) + " are defined (-dem_material_count)";
  if (!(x.x >= d.lo.x - margin && x.x <= d.hi.x + margin && x.y >= d.lo.y - margin &&
        x.y <= d.hi.y + margin && x.z >= d.lo.z - margin && x.z <= d.hi.z + margin))
    return "particle " + std::to_string(gid) + " at " + vec_str(x) + " is outside the box " + vec_str(d.lo) +
           " - " + vec_str(d.hi) + " (-dem_box)";
  return "";
}

// -dem_rolling 0: the rolling kernel runs with beta_r = 0 (no moment), keeping the loop branch-free.
MaterialTable without_rolling_if(bool off, MaterialTable t) {
  if (!off) return t;
  std::vector<Material> m = t.all();
  for (auto &x : m) x.rolling_beta = 0.0;
  return MaterialTable(m);
}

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

DemSystem::DemSystem(MPI_Comm comm, const DemParams &p, MaterialTable particle_materials,
                     std::vector<Material> wall_materials, std::vector<Wall> walls)
    : comm_(comm),
      p_(p),
      mats_(without_rolling_if(!p.rolling, std::move(particle_materials))),
      wall_mats_(std::move(wall_materials)),
      walls_(std::move(walls)) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &nranks_);
  const int nm = mats_.count();
  wall_pair_.resize(walls_.size() * nm);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (walls_[w].material < 0 || walls_[w].material >= static_cast<int>(wall_mats_.size()))
      throw Error("wall " + walls_[w].name + " has no material " + std::to_string(walls_[w].material), true);
    for (int m = 0; m < nm; ++m) {
      // The particle is A, the wall B.
      wall_pair_[w * nm + m] = mix(mats_[m], wall_mats_[walls_[w].material]);
    }
  }
  wall_force_.assign(walls_.size(), Vec3{});
}

void DemSystem::set_mass(std::size_t i) {
  const double m = sphere_mass(ps_.r[i], mats_[ps_.mat[i]].density);
  ps_.inv_mass[i] = 1.0 / m;
  ps_.inv_inertia[i] = 1.0 / (0.4 * m * ps_.r[i] * ps_.r[i]);
}

void DemSystem::pack_particle(std::size_t i, std::vector<double> &out, bool with_ref,
                              bool with_wall_records) const {
  out.push_back(bits_as_double(ps_.gid[i]));
  out.push_back(ps_.mat[i]);
  out.push_back(ps_.r[i]);
  put(out, ps_.x[i]);
  put(out, ps_.v[i]);
  put(out, ps_.w[i]);
  if (with_ref) {
    put(out, ps_.x_ref[i]);
    put(out, ps_.x_build[i]);
  }
  const std::size_t row = record_row_[i];
  const std::size_t count_at = out.size();
  out.push_back(0);
  std::size_t n = 0;
  for (std::size_t k = records_.offset[row]; k < records_.offset[row + 1]; ++k) {
    if (!with_wall_records && records_.partner[k] < 0) continue;
    out.push_back(bits_as_double(records_.partner[k]));
    put(out, records_.hist[k].ft);
    put(out, records_.hist[k].roll);
    ++n;
  }
  out[count_at] = static_cast<double>(n);
}

void DemSystem::reserve_for_received(bool with_ref) {
  // Exact room for what the receive buffers hold (pack_particle's layout, that of DemState::pack
  // when with_ref, without x_ref and x_build otherwise), so that appending never doubles a
  // capacity: the records and the particle arrays are the largest arrays.
  const std::size_t head = DemState::kPackedHead - 1 - (with_ref ? 0 : 6),
                    per_record = DemState::kPackedRecord;
  std::size_t particles = 0, records = 0;
  for (const std::vector<double> &b : buf_.recv)
    for (std::size_t p = 0; p < b.size(); ++particles) {
      const auto n = static_cast<std::size_t>(b[p + head]);
      records += n;
      p += head + 1 + per_record * n;
    }
  auto grow = [](auto &v, std::size_t n) {
    if (v.size() + n > v.capacity()) v.reserve((v.size() + n) * 17 / 16);
  };
  grow(records_.partner, records);
  grow(records_.hist, records);
  grow(records_.offset, particles);
  grow(record_row_, particles);
  if (ps_.size() + particles > ps_.x.capacity()) ps_.reserve((ps_.size() + particles) * 17 / 16);
}

void DemSystem::append_particle(const double *&in, bool with_ref) {
  const std::size_t i = ps_.size();
  ps_.resize(i + 1);
  ps_.gid[i] = bits_as_int64(*in++);
  ps_.mat[i] = static_cast<int>(*in++);
  ps_.r[i] = *in++;
  ps_.x[i] = get3(in);
  ps_.v[i] = get3(in);
  ps_.w[i] = get3(in);
  if (with_ref) {
    ps_.x_ref[i] = get3(in);
    ps_.x_build[i] = get3(in);
  } else {
    ps_.x_ref[i] = ps_.x_build[i] = ps_.x[i];
  }
  ps_.f[i] = ps_.t[i] = Vec3{};
  set_mass(i);
  const auto n = static_cast<std::size_t>(*in++);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t partner = bits_as_int64(*in++);
    ContactHistory h;
    h.ft = get3(in);
    h.roll = get3(in);
    records_.add(partner, h);
  }
  records_.close_particle();
  record_row_.push_back(records_.offset.size() - 2);
}

double DemSystem::pwave_dt() const {
  double local = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const Material &m = mats_[ps_.mat[i]];
    local = std::min(local, ps_.r[i] * std::sqrt(m.density / m.young));
  }
  return p_.dt_safety * global_min(comm_, local);
}

void DemSystem::set_grid() {
  const Box &d = p_.domain;
  ghost_width_ = 2.0 * rmax_ + skin_;
  cell_ = ghost_width_;
  nx_ = std::max(1, static_cast<int>(std::ceil((d.hi.x - d.lo.x) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((d.hi.y - d.lo.y) / cell_)));
  nz_ = std::max(1, static_cast<int>(std::ceil((d.hi.z - d.lo.z) / cell_)));
  slabs_ = std::make_unique<SlabDecomposition>(comm_, d.lo.x, d.hi.x, ghost_width_);
}

void DemSystem::set_particles(const std::vector<ParticleInit> &mine) {
  // Validate and gather the global facts the grid and the decomposition need.
  std::string bad;
  double rmax = 0, rsum = 0;
  const Box &d = p_.domain;
  for (const auto &q : mine) {
    if (!bad.empty()) break;
    bad = particle_problem(q.gid, q.mat, q.r, q.x, mats_.count(), d, 0.0);
    rmax = std::max(rmax, q.r);
    rsum += q.r;
  }
  check_collective(comm_, bad);
  const std::int64_t n_total = global_sum(comm_, static_cast<std::int64_t>(mine.size()));
  if (n_total == 0) throw Error("no particles to simulate (-dem_particles_file is empty?)", true);
  rmax_ = global_max(comm_, rmax);
  double rsum_g = 0;
  MPI_Allreduce(&rsum, &rsum_g, 1, MPI_DOUBLE, MPI_SUM, comm_);
  skin_ = p_.skin > 0 ? p_.skin : 0.2 * rsum_g / n_total;
  set_grid();

  // Initial slabs: balanced by particle count.
  const int nbins = std::max(64, 8 * nx_);
  std::vector<std::int64_t> hist(nbins, 0);
  const double bw = (d.hi.x - d.lo.x) / nbins;
  for (const auto &q : mine)
    hist[std::min(nbins - 1, std::max(0, static_cast<int>((q.x.x - d.lo.x) / bw)))] += 1;
  slabs_->balance(hist);

  // Send every particle to its owner (once, all-to-all of the initial data only), 12 values each.
  constexpr int per = 12;
  std::vector<int> dest(mine.size()), counts(nranks_, 0), at(nranks_, 0);
  for (std::size_t k = 0; k < mine.size(); ++k) counts[dest[k] = slabs_->owner(mine[k].x.x)] += per;
  for (int r = 1; r < nranks_; ++r) at[r] = at[r - 1] + counts[r - 1];
  std::vector<double> send(mine.size() * per);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const ParticleInit &q = mine[k];
    double *o = &send[at[dest[k]]];
    at[dest[k]] += per;
    const double row[per] = {bits_as_double(q.gid),
                             static_cast<double>(q.mat),
                             q.r,
                             q.x.x,
                             q.x.y,
                             q.x.z,
                             q.v.x,
                             q.v.y,
                             q.v.z,
                             q.w.x,
                             q.w.y,
                             q.w.z};
    std::copy(row, row + per, o);
  }
  const std::vector<double> rbuf = exchange_all(comm_, send, counts);
  send = std::vector<double>();
  const int rtotal = static_cast<int>(rbuf.size());
  ps_.resize(0);
  records_.clear();
  record_row_.clear();
  // Room for the owned particles and a ghost layer of about a tenth: no growth slack later.
  ps_.reserve(static_cast<std::size_t>(rtotal / per) * 11 / 10 + 64);
  for (int k = 0; k < rtotal; k += per) {
    const std::size_t i = ps_.size();
    ps_.resize(i + 1);
    const double *in = &rbuf[k];
    ps_.gid[i] = bits_as_int64(in[0]);
    ps_.mat[i] = static_cast<int>(in[1]);
    ps_.r[i] = in[2];
    in += 3;
    ps_.x[i] = get3(in);
    ps_.v[i] = get3(in);
    ps_.w[i] = get3(in);
    ps_.x_ref[i] = ps_.x_build[i] = ps_.x[i];
    set_mass(i);
    records_.close_particle();
    record_row_.push_back(i);
  }
  ps_.n_owned = ps_.size();

  dt_ = p_.dt > 0 ? p_.dt : pwave_dt();
  pairs_.clear();
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  order_.clear();
  rebuild();
}

void DemState::clear() {
  id.clear();
  mat.clear();
  r.clear();
  for (auto *a : {&x, &v, &w, &x_ref, &x_build}) a->clear();
  records.clear();
}

double *DemState::pack(std::size_t k, double *o) const {
  *o++ = bits_as_double(id[k]);
  *o++ = mat[k];
  *o++ = r[k];
  for (const Vec3 &a : {x[k], v[k], w[k], x_ref[k], x_build[k]}) {
    *o++ = a.x;
    *o++ = a.y;
    *o++ = a.z;
  }
  const std::size_t first = records.offset[k], last = records.offset[k + 1];
  *o++ = static_cast<double>(last - first);
  for (std::size_t q = first; q < last; ++q) {
    const ContactHistory &h = records.hist[q];
    const double rec[kPackedRecord] = {
        bits_as_double(records.partner[q]), h.ft.x, h.ft.y, h.ft.z, h.roll.x, h.roll.y, h.roll.z};
    o = std::copy(rec, rec + kPackedRecord, o);
  }
  return o;
}

const double *DemState::unpack(const double *in) {
  id.push_back(bits_as_int64(*in++));
  mat.push_back(static_cast<int>(*in++));
  r.push_back(*in++);
  for (auto *col : {&x, &v, &w, &x_ref, &x_build}) col->push_back(get3(in));
  const auto n = static_cast<std::size_t>(*in++);
  for (std::size_t q = 0; q < n; ++q) {
    const std::int64_t partner = bits_as_int64(*in++);
    ContactHistory h;
    h.ft = get3(in);
    h.roll = get3(in);
    records.add(partner, h);
  }
  records.close_particle();
  return in;
}

void DemSystem::export_state(DemState &s) const {
  s.step = step_;
  s.time = time_;
  s.dt = dt_;
  s.skin = skin_;
  s.max_radius = rmax_;
  s.rebuilds = rebuilds_;
  s.last_rebuild_step = last_rebuild_step_;
  s.need_rebuild = need_rebuild_;
  s.max_imbalance = max_imbalance_;
  s.slab_bounds = slabs_->bounds();
  const std::size_t n = ps_.n_owned;
  s.id.assign(ps_.gid.begin(), ps_.gid.begin() + n);
  s.mat.assign(ps_.mat.begin(), ps_.mat.begin() + n);
  s.r.assign(ps_.r.begin(), ps_.r.begin() + n);
  s.x.assign(ps_.x.begin(), ps_.x.begin() + n);
  s.v.assign(ps_.v.begin(), ps_.v.begin() + n);
  s.w.assign(ps_.w.begin(), ps_.w.begin() + n);
  s.x_ref.assign(ps_.x_ref.begin(), ps_.x_ref.begin() + n);
  s.x_build.assign(ps_.x_build.begin(), ps_.x_build.begin() + n);
  // The records a rebuild now would carry: the pairs' histories live in the list between rebuilds.
  std::vector<ExternalHistory> ext;
  collect_records(s.records, ext);
}

void DemSystem::restore_state(const DemState &mine) {
  const Box &d = p_.domain;
  std::string bad;
  for (std::size_t k = 0; k < mine.size() && bad.empty(); ++k)
    bad = particle_problem(mine.id[k], mine.mat[k], mine.r[k], mine.x_build[k], mats_.count(), d,
                           p_.domain_margin);
  check_collective(comm_, bad);
  if (global_sum(comm_, static_cast<std::int64_t>(mine.size())) == 0)
    throw Error("no particles to restore", true);
  step_ = mine.step;
  time_ = mine.time;
  dt_ = p_.dt > 0 ? p_.dt : mine.dt;
  skin_ = mine.skin;
  rmax_ = mine.max_radius;
  rebuilds_ = mine.rebuilds;
  last_rebuild_step_ = mine.last_rebuild_step;
  max_imbalance_ = mine.max_imbalance;
  set_grid();
  if (mine.slab_bounds.size() == static_cast<std::size_t>(nranks_) + 1) {
    slabs_->set_bounds(mine.slab_bounds);
  } else {  // another rank count: slabs balanced by particle count, as set_particles does
    const int nbins = std::max(64, 8 * nx_);
    std::vector<std::int64_t> hist(nbins, 0);
    const double bw = (d.hi.x - d.lo.x) / nbins;
    for (const Vec3 &xb : mine.x_build)
      hist[std::min(nbins - 1, std::max(0, static_cast<int>((xb.x - d.lo.x) / bw)))] += 1;
    slabs_->balance(hist);
  }

  // Every particle to the owner of its position at the last rebuild, where the interrupted run
  // had it until its next rebuild, with all its records (DemState::pack writes the layout
  // append_particle reads). Those that stay here skip the exchange buffers (at np = 1, all).
  std::vector<int> dest(mine.size()), counts(nranks_, 0), at(nranks_, 0);
  std::size_t staying = 0;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    dest[k] = slabs_->owner(mine.x_build[k].x);
    if (dest[k] == rank_)
      ++staying;
    else
      counts[dest[k]] += static_cast<int>(mine.packed_size(k));
  }
  for (int r = 1; r < nranks_; ++r) at[r] = at[r - 1] + counts[r - 1];
  std::vector<double> send(static_cast<std::size_t>(at[nranks_ - 1] + counts[nranks_ - 1]));
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (dest[k] == rank_) continue;
    mine.pack(k, &send[at[dest[k]]]);
    at[dest[k]] += static_cast<int>(mine.packed_size(k));
  }
  const std::vector<double> rbuf = exchange_all(comm_, send, counts);
  send = std::vector<double>();
  ps_.resize(0);
  records_.clear();
  record_row_.clear();
  constexpr std::size_t head = DemState::kPackedHead, per_record = DemState::kPackedRecord;
  std::size_t received = staying;  // room for them and a ghost layer of about a tenth, as set_particles
  for (std::size_t p = 0; p < rbuf.size();
       p += head + per_record * static_cast<std::size_t>(rbuf[p + head - 1]))
    ++received;
  ps_.reserve(received * 11 / 10 + 64);
  std::vector<double> one;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (dest[k] != rank_) continue;
    one.resize(mine.packed_size(k));
    mine.pack(k, one.data());
    const double *in = one.data();
    append_particle(in, true);
  }
  for (const double *in = rbuf.data(), *end = in + rbuf.size(); in < end;) append_particle(in, true);
  ps_.n_owned = ps_.size();

  pairs_.clear();
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  order_.clear();
  {
    PhaseScope s(t_ghost_);
    exchange_ghosts(true);
  }
  {
    PhaseScope s(t_neigh_);
    sort_and_build_lists(true);
  }
  need_rebuild_ = mine.need_rebuild;
  ghosts_current_ = true;  // the ghosts were sent with their current positions and velocities
  restoring_ = true;
  hand_histories_to_external();
  restoring_ = false;
}

void DemSystem::collect_records(ContactRecords &out, std::vector<ExternalHistory> &ext) const {
  const std::size_t n_owned = ps_.n_owned;
  std::vector<std::size_t> &cnt = out.offset;
  cnt.assign(n_owned + 1, 0);
  const std::size_t npairs = pairs_.size();
  // A pair's history goes with its lower-id particle A: A's owner computes every pair of A, and
  // A's ghost copies carry A's records to every rank that can see the pair.
  for (std::size_t k = 0; k < npairs; ++k)
    if (pairs_.a[k] < n_owned && pairs_.has_history(k)) ++cnt[pairs_.a[k] + 1];
  for (std::size_t m = 0; m < wl_i_.size(); ++m)
    if (wl_ft_[m].x != 0 || wl_ft_[m].y != 0 || wl_ft_[m].z != 0) ++cnt[wl_i_[m] + 1];
  ext.clear();
  if (external_ != nullptr) external_->save_histories(ext);
  for (const ExternalHistory &e : ext) {
    if (e.particle >= n_owned || e.key < 0)
      throw Error("external contact history for particle " + std::to_string(e.particle) + " key " +
                  std::to_string(e.key) + " (internal error)");
    ++cnt[e.particle + 1];
  }
  for (std::size_t i = 0; i < n_owned; ++i) cnt[i + 1] += cnt[i];
  out.partner.resize(cnt[n_owned]);
  out.hist.resize(cnt[n_owned]);
  std::vector<std::size_t> fill(cnt.begin(), cnt.end() - 1);
  for (std::size_t k = 0; k < npairs; ++k) {
    const std::uint32_t a = pairs_.a[k];
    if (a >= n_owned || !pairs_.has_history(k)) continue;
    out.partner[fill[a]] = ps_.gid[pairs_.b[k]];
    out.hist[fill[a]++] = pairs_.history(k);
  }
  for (std::size_t m = 0; m < wl_i_.size(); ++m) {
    if (!(wl_ft_[m].x != 0 || wl_ft_[m].y != 0 || wl_ft_[m].z != 0)) continue;
    const std::uint32_t i = wl_i_[m];
    out.partner[fill[i]] = wall_partner_id(static_cast<int>(wl_w_[m]));
    out.hist[fill[i]++] = ContactHistory{wl_ft_[m], Vec3{}};
  }
  for (const ExternalHistory &e : ext) {
    out.partner[fill[e.particle]] = external_partner_id(e.key);
    out.hist[fill[e.particle]++] = ContactHistory{e.ft, Vec3{}};
  }
}

void DemSystem::build_records() {
  collect_records(records_, ext_hist_);
  record_row_.resize(ps_.n_owned);
  for (std::size_t i = 0; i < ps_.n_owned; ++i) record_row_[i] = i;
}

void DemSystem::check_domain() const {
  const Box &d = p_.domain;
  const double m = p_.domain_margin;
  std::string bad;
  for (std::size_t i = 0; i < ps_.n_owned && bad.empty(); ++i) {
    const Vec3 x = ps_.x[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
      bad = "particle " + std::to_string(ps_.gid[i]) + " has a non-finite position at step " +
            std::to_string(step_) + ": the time step is too large for the contact stiffness (-dem_dt)";
    else if (x.x < d.lo.x - m || x.x > d.hi.x + m || x.y < d.lo.y - m || x.y > d.hi.y + m ||
             x.z < d.lo.z - m || x.z > d.hi.z + m)
      bad = "particle " + std::to_string(ps_.gid[i]) + " left the domain at step " + std::to_string(step_) +
            ": it is at " + vec_str(x) + ", the box is " + vec_str(d.lo) + " - " + vec_str(d.hi) +
            " (add walls, enlarge -dem_box or -dem_box_margin, or reduce -dem_dt)";
    else if (norm(x - ps_.x_build[i]) > slabs_->min_width())
      bad = "particle " + std::to_string(ps_.gid[i]) + " moved " + std::to_string(norm(x - ps_.x_build[i])) +
            " m since the last neighbour rebuild, more than a slab (" + std::to_string(slabs_->min_width()) +
            " m): the time step is too large (-dem_dt)";
  }
  check_collective(comm_, bad);
}

void DemSystem::migrate() {
  for (int pass = 0; pass <= nranks_; ++pass) {
    buf_.send[0].clear();
    buf_.send[1].clear();
    // The particles that stay, and their records, are compacted in place (no second copy of the
    // records: the peak memory of a rebuild). This needs record rows increasing with the particle
    // index, as build_records() and the previous pass leave them: particle k's records then never
    // overwrite records still to be read, and offset[k + 1] is written only after the offsets of
    // particle i >= k have been read.
    std::size_t k = 0, kept_records = 0;
    std::int64_t sent = 0;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) {
      const int o = slabs_->owner(ps_.x[i].x);
      if (o == rank_) {
        if (k != i) ps_.copy(i, k);
        const std::size_t row = record_row_[i];
        if (i > 0 && row <= record_row_[i - 1])
          throw Error("migration: record rows out of order (internal error)");
        const std::size_t begin = records_.offset[row], end = records_.offset[row + 1];
        for (std::size_t q = begin; q < end; ++q, ++kept_records) {
          records_.partner[kept_records] = records_.partner[q];
          records_.hist[kept_records] = records_.hist[q];
        }
        records_.offset[k + 1] = kept_records;
        ++k;
      } else {
        pack_particle(i, buf_.send[o < rank_ ? 0 : 1], true, true);
        ++sent;
      }
    }
    records_.offset.resize(k + 1);
    records_.partner.resize(kept_records);
    records_.hist.resize(kept_records);
    if (global_sum(comm_, sent) == 0) break;
    if (pass == nranks_) throw Error("particle migration did not settle (internal error)", true);
    ps_.resize(k);
    ps_.n_owned = k;
    record_row_.resize(k);
    for (std::size_t i = 0; i < k; ++i) record_row_[i] = i;
    exchange_with_neighbors(comm_, slabs_->left(), slabs_->right(), buf_, false);
    reserve_for_received(true);
    for (int s = 0; s < 2; ++s) {
      const double *in = buf_.recv[s].data(), *end = in + buf_.recv[s].size();
      while (in < end) append_particle(in, true);
    }
    ps_.n_owned = ps_.size();
  }
}

void DemSystem::balance() {
  const Box &d = p_.domain;
  const int nbins = std::max(64, 8 * nx_);
  const double bw = (d.hi.x - d.lo.x) / nbins;
  std::vector<std::int64_t> hist(nbins, 0);
  std::vector<std::int64_t> work(ps_.size(), 1);
  // Work of a particle: 1 + its neighbour-list pairs (the force loop's cost).
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    ++work[pairs_.a[k]];
    ++work[pairs_.b[k]];
  }
  std::int64_t scale = 1;
  if (p_.balance_by_time) {
    // This rank's seconds per unit of work since the last check, relative to the mean over the
    // ranks, as an integer weight (1/1024 resolution). Without a measurement on every rank (no
    // step yet), the counts alone.
    const double now = work_clock_ ? work_clock_() : t_force_.seconds() + t_integ_.seconds();
    const double seconds = now - work_clock_at_balance_;
    work_clock_at_balance_ = now;
    std::int64_t units = 0;
    for (std::size_t i = 0; i < ps_.n_owned; ++i) units += work[i];
    const double rate = units > 0 ? seconds / static_cast<double>(units) : 0.0;
    double sum_rate = 0;
    MPI_Allreduce(&rate, &sum_rate, 1, MPI_DOUBLE, MPI_SUM, comm_);
    const double mean_rate = sum_rate / nranks_;
    if (global_min(comm_, units > 0 && seconds > 0 ? 1.0 : 0.0) > 0 && mean_rate > 0)
      scale = std::max<std::int64_t>(1, std::llround(1024.0 * rate / mean_rate));
  }
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const int b = std::min(nbins - 1, std::max(0, static_cast<int>((ps_.x[i].x - d.lo.x) / bw)));
    hist[b] += work[i] * scale;
  }
  const double imb = slabs_->imbalance(hist);
  max_imbalance_ = std::max(max_imbalance_, imb);
  if (imb > p_.balance_tolerance) slabs_->balance(hist);
}

void DemSystem::exchange_ghosts(bool at_build) {
  const double lo = slabs_->lo(), hi = slabs_->hi();
  // A restore selects with the positions of the last rebuild and sends them along, so that the
  // receiver bins and tests its ghosts with them too.
  const std::vector<Vec3> &pos = at_build ? ps_.x_build : ps_.x;
  for (int s = 0; s < 2; ++s) {
    ghost_send_[s].clear();
    buf_.send[s].clear();
  }
  const bool has[2] = {slabs_->left() != MPI_PROC_NULL, slabs_->right() != MPI_PROC_NULL};
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const double x = pos[i].x;
    if (has[0] && x < lo + ghost_width_) ghost_send_[0].push_back(static_cast<std::uint32_t>(i));
    if (has[1] && x >= hi - ghost_width_) ghost_send_[1].push_back(static_cast<std::uint32_t>(i));
  }
  for (int s = 0; s < 2; ++s)
    for (auto i : ghost_send_[s]) pack_particle(i, buf_.send[s], at_build, false);
  exchange_with_neighbors(comm_, slabs_->left(), slabs_->right(), buf_, false);
  reserve_for_received(at_build);
  for (int s = 0; s < 2; ++s) {
    const std::size_t before = ps_.size();
    const double *in = buf_.recv[s].data(), *end = in + buf_.recv[s].size();
    while (in < end) append_particle(in, at_build);
    ghost_recv_count_[s] = ps_.size() - before;
  }
}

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

  // 4. Half list over the forward stencil, histories looked up by partner id.
  const double skin = skin_;
  // Capacities persist between rebuilds (no allocation once sizes settle, no heap fragmentation);
  // the reserve avoids the 2x slack of push_back growth.
  const std::size_t expect = pairs_.size() + pairs_.size() / 16 + 64;
  pairs_.clear();
  pairs_.reserve(expect);
  const int nyz = ny_ * nz_, nm = mats_.count();
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = order_[p];
    const std::uint32_t c = cell_of_[i];
    const int cx = static_cast<int>(c / nyz), cy = static_cast<int>((c / nz_) % ny_),
              cz = static_cast<int>(c % nz_);
    const Vec3 xi = pos[i];
    const double ri = ps_.r[i];
    const bool i_ghost = i >= n_owned;
    const std::int64_t gi = ps_.gid[i];
    auto consider = [&](std::uint32_t q_begin, std::uint32_t q_end) {
      for (std::uint32_t q = q_begin; q < q_end; ++q) {
        const std::uint32_t j = order_[q];
        if (i_ghost && j >= n_owned) continue;
        const double cut = ri + ps_.r[j] + skin;
        if (norm2(pos[j] - xi) >= cut * cut) continue;
        const bool i_is_a = gi < ps_.gid[j];
        const std::uint32_t a = i_is_a ? i : j, b = i_is_a ? j : i;
        const int ma = ps_.mat[a], mb = ps_.mat[b];
        const PairMaterial &pm = mats_.pair(ma, mb);
        const ContactHistory *h = records_.find(record_row_[a], ps_.gid[b]);
        pairs_.push(a, b, normal_stiffness(pm.young_a, ps_.r[a], pm.young_b, ps_.r[b]),
                    static_cast<std::uint16_t>(ma * nm + mb), h ? *h : ContactHistory{});
      }
    };
    consider(static_cast<std::uint32_t>(p + 1), cell_start_[c + 1]);
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = (dx ? -1 : 0); dy <= 1; ++dy)
        for (int dz = (dx || dy ? -1 : 1); dz <= 1; ++dz) {
          const int x2 = cx + dx, y2 = cy + dy, z2 = cz + dz;
          if (x2 >= nxl_ || y2 < 0 || y2 >= ny_ || z2 < 0 || z2 >= nz_) continue;
          const std::size_t c2 = (static_cast<std::size_t>(x2) * ny_ + y2) * nz_ + z2;
          consider(cell_start_[c2], cell_start_[c2 + 1]);
        }
  }

  // 5. Wall candidates of the owned particles.
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  for (std::size_t i = 0; i < n_owned; ++i) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const double gap = dot(pos[i] - walls_[w].point, walls_[w].normal);
      if (gap >= ps_.r[i] + skin) continue;
      wl_i_.push_back(static_cast<std::uint32_t>(i));
      wl_w_.push_back(static_cast<std::uint32_t>(w));
      const ContactHistory *h = records_.find(record_row_[i], wall_partner_id(static_cast<int>(w)));
      wl_ft_.push_back(h ? h->ft : Vec3{});
    }
  }
  if (!at_build)
    for (std::size_t i = 0; i < n_owned; ++i) ps_.x_build[i] = ps_.x[i];
}

void DemSystem::rebuild() {
  {
    PhaseScope s(t_migrate_);
    build_records();
    if (p_.balance_every > 0 && nranks_ > 1 && rebuilds_ > 0 && rebuilds_ % p_.balance_every == 0) balance();
    ps_.resize(ps_.n_owned);  // drop the ghosts
    check_domain();
    migrate();
  }
  {
    PhaseScope s(t_ghost_);
    exchange_ghosts(false);
  }
  {
    PhaseScope s(t_neigh_);
    sort_and_build_lists(false);
  }
  ++rebuilds_;
  last_rebuild_step_ = step_;
  need_rebuild_ = false;
  ghosts_current_ = true;
  hand_histories_to_external();
}

void DemSystem::hand_histories_to_external() {
  if (external_ == nullptr) return;
  ext_hist_.clear();
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    const std::size_t row = record_row_[i];
    const std::size_t first = ext_hist_.size();
    for (std::size_t k = records_.offset[row]; k < records_.offset[row + 1]; ++k)
      if (is_external_partner(records_.partner[k]))
        ext_hist_.push_back(
            {static_cast<std::uint32_t>(i), external_key(records_.partner[k]), records_.hist[k].ft});
    std::sort(ext_hist_.begin() + static_cast<std::ptrdiff_t>(first), ext_hist_.end(),
              [](const ExternalHistory &a, const ExternalHistory &b) { return a.key < b.key; });
  }
  external_->rebuilt(*this, ext_hist_);
}

void DemSystem::refresh_ghosts() {
  PhaseScope s(t_ghost_);
  ghosts_current_ = true;
  for (int side = 0; side < 2; ++side) {
    auto &out = buf_.send[side];
    out.resize(9 * ghost_send_[side].size());
    double *o = out.data();
    for (auto i : ghost_send_[side]) {
      const Vec3 &x = ps_.x[i], &v = ps_.v[i], &w = ps_.w[i];
      o[0] = x.x, o[1] = x.y, o[2] = x.z, o[3] = v.x, o[4] = v.y, o[5] = v.z;
      o[6] = w.x, o[7] = w.y, o[8] = w.z;
      o += 9;
    }
    buf_.recv[side].resize(9 * ghost_recv_count_[side]);
  }
  exchange_with_neighbors(comm_, slabs_->left(), slabs_->right(), buf_, true);
  std::size_t g = ps_.n_owned;
  for (int side = 0; side < 2; ++side) {
    const double *in = buf_.recv[side].data();
    for (std::size_t k = 0; k < ghost_recv_count_[side]; ++k, ++g, in += 9) {
      ps_.x[g] = Vec3{in[0], in[1], in[2]};
      ps_.v[g] = Vec3{in[3], in[4], in[5]};
      ps_.w[g] = Vec3{in[6], in[7], in[8]};
    }
  }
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
  ContactBatch &c = batch_;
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
  std::fill(wall_force_.begin(), wall_force_.end(), Vec3{});
  std::int64_t nwall = 0;
  const int nm = mats_.count();
  WallForce wf;
  for (std::size_t m = 0; m < wl_i_.size(); ++m) {
    const std::uint32_t i = wl_i_[m], wi = wl_w_[m];
    if (!sphere_wall(wall_pair_[wi * nm + mat[i]], walls_[wi], x[i], v[i], w[i], rad[i], dt, wl_ft_[m], wf))
      continue;
    f[i] += wf.force;
    t[i] += wf.torque;
    wall_force_[wi] -= wf.force;
    ++nwall;
  }
  n_contacts_ = ncontact;
  n_wall_contacts_ = nwall;
  if (external_ != nullptr) external_->add_forces(*this, f, t);
}

void DemSystem::integrate() {
  double max_d2 = 0;
  {
    PhaseScope s(t_integ_);
    const double dt = dt_, lambda = p_.damping;
    const Vec3 g = p_.gravity;
    // Cundall local damping: each component of the net force (torque) is scaled by
    // 1 - lambda*sign(F_k v_k), v the stored mid-step velocity (spin); branch-free.
    auto damp = [lambda](double a, double v) {
      const double p = a * v;
      return a * (1.0 - lambda * static_cast<double>((p > 0) - (p < 0)));
    };
    const std::size_t n_owned = ps_.n_owned;
    Vec3 *xs = ps_.x.data(), *vs = ps_.v.data(), *ws = ps_.w.data(), *fs = ps_.f.data(), *ts = ps_.t.data();
    const Vec3 *xb = ps_.x_build.data();
    const double *im = ps_.inv_mass.data(), *ii = ps_.inv_inertia.data();
    acc2_.resize(n_owned);
    double *acc2 = acc2_.data();
    for (std::size_t i = 0; i < n_owned; ++i) {
      Vec3 &v = vs[i], &w = ws[i], &x = xs[i];
      const Vec3 a = im[i] * fs[i] + g;
      acc2[i] = norm2(a);  // for the unbalanced force (a measurement)
      const Vec3 al = ii[i] * ts[i];
      fs[i] = ts[i] = Vec3{};  // zeroed here, where they are read last: no separate pass
      v.x += dt * damp(a.x, v.x);
      v.y += dt * damp(a.y, v.y);
      v.z += dt * damp(a.z, v.z);
      x += dt * v;
      w.x += dt * damp(al.x, w.x);
      w.y += dt * damp(al.y, w.y);
      w.z += dt * damp(al.z, w.z);
      const double d2 = norm2(x - xb[i]);
      max_d2 = d2 > max_d2 ? d2 : max_d2;
    }
  }
  ghosts_current_ = false;
  PhaseScope s(t_sync_);
  need_rebuild_ = global_max(comm_, max_d2) > 0.25 * skin_ * skin_;
}

void DemSystem::step() {
  if (need_rebuild_)
    rebuild();
  else
    refresh_ghosts();
  compute_forces();
  integrate();
  ++step_;
  time_ += dt_;
}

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

double DemSystem::unbalanced_force_ratio() {
  ensure_ghosts_current();
  // Reproducible at any rank count (it decides when a stage is in equilibrium): every term goes
  // into a fixed-point sum against a bound agreed by all ranks.
  // Net force of each particle in the last step, from the acceleration the integrator kept.
  std::vector<double> net(acc2_.size() == ps_.n_owned ? ps_.n_owned : 0), fn;
  for (std::size_t i = 0; i < net.size(); ++i) net[i] = std::sqrt(acc2_[i]) / ps_.inv_mass[i];
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const std::uint32_t a = pairs_.a[k], b = pairs_.b[k];
    if (a >= ps_.n_owned) continue;  // each pair once: on the rank owning A
    const double dn = ps_.r[a] + ps_.r[b] - norm(ps_.x[b] - ps_.x[a]);
    if (dn > 0) fn.push_back(pairs_.kn[k] * dn);
  }
  for (std::size_t m = 0; m < wl_i_.size(); ++m) {
    const std::uint32_t i = wl_i_[m];
    const Wall &wall = walls_[wl_w_[m]];
    const double dn = ps_.r[i] - dot(ps_.x[i] - wall.point, wall.normal);
    const PairMaterial &pm = wall_pair_[wl_w_[m] * mats_.count() + ps_.mat[i]];
    if (dn > 0) fn.push_back(normal_stiffness(pm.young_a, ps_.r[i], pm.young_b, ps_.r[i]) * dn);
  }
  if (external_ != nullptr) external_->normal_forces(fn);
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
  double local[3] = {wall_force_[k].x, wall_force_[k].y, wall_force_[k].z}, g[3];
  MPI_Allreduce(local, g, 3, MPI_DOUBLE, MPI_SUM, comm_);
  return {g[0], g[1], g[2]};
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
  std::size_t b = cap(ps_.gid) + cap(ps_.mat) + cap(ps_.r) + cap(ps_.inv_mass) + cap(ps_.inv_inertia) +
                  cap(ps_.x) + cap(ps_.v) + cap(ps_.w) + cap(ps_.f) + cap(ps_.t) + cap(ps_.x_ref) +
                  cap(ps_.x_build) + cap(permute_buffer_);
  b += cap(records_.offset) + cap(records_.partner) + cap(records_.hist) + cap(record_row_);
  b += cap(cell_start_) + cap(cell_of_) + cap(order_) + pairs_.bytes() + sizeof(batch_);
  b += cap(wl_i_) + cap(wl_w_) + cap(wl_ft_) + cap(buf_.send[0]) + cap(buf_.send[1]) + cap(buf_.recv[0]) +
       cap(buf_.recv[1]);
  return b;
}

}  // namespace fedem
