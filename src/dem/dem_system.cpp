// DemSystem: set-up (set_particles), the state's export and restore, the neighbour rebuild and
// the contact records it carries, the step and the integration. The other parts of the engine:
// bodies.cpp, neighbor_list.cpp, migration.cpp, force_loop.cpp, dem_measurements.cpp.
#include "dem/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "dem/contact_batch.hpp"
#include "dem/dem_internal.hpp"
#include "mpi/all_to_all.hpp"
#include "mpi/bit_cast.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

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

}  // namespace

DemSystem::DemSystem(MPI_Comm comm, const DemParams &p, MaterialTable particle_materials,
                     std::vector<Material> wall_materials, std::vector<Wall> walls)
    : comm_(comm),
      p_(p),
      mats_(without_rolling_if(!p.rolling, std::move(particle_materials))),
      wall_mats_(std::move(wall_materials)),
      walls_(std::move(walls)),
      batch_(std::make_unique<ContactBatch>()) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &nranks_);
  // Body 0, the box: the walls given, fixed unless a study moves them (a shaking packing box).
  Body box;
  box.name = "box";
  box.reference = p_.domain.lo;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (walls_[w].material < 0 || walls_[w].material >= static_cast<int>(wall_mats_.size()))
      throw Error("wall " + walls_[w].name + " has no material " + std::to_string(walls_[w].material), true);
    walls_[w].body = 0;
    wall_origin_.push_back(walls_[w].point);
    box.faces.push_back(static_cast<int>(w));
  }
  bodies_.push_back(box);
  set_wall_pairs();
  if (const char *hook = std::getenv("FEDEM_TEST_NAN_VELOCITY"))
    if (std::sscanf(hook, "%lld:%lld", reinterpret_cast<long long *>(&nan_hook_id_),
                    reinterpret_cast<long long *>(&nan_hook_step_)) != 2)
      nan_hook_id_ = nan_hook_step_ = -1;
}

DemSystem::~DemSystem() = default;

void DemSystem::set_mass(std::size_t i) {
  const double m = sphere_mass(ps_.r[i], mats_[ps_.mat[i]].density);
  ps_.inv_mass[i] = 1.0 / m;
  ps_.inv_inertia[i] = 1.0 / (0.4 * m * ps_.r[i] * ps_.r[i]);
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

  // Send every particle to its owner (once, all-to-all of the initial data only).
  const std::vector<double> rbuf = send_to_owners(mine);
  const std::size_t received = rbuf.size() / kInitValues;
  ps_.resize(0);
  records_.clear();
  record_row_.clear();
  // Room for the owned particles and a ghost layer of about a tenth: no growth slack later.
  ps_.reserve(received * 11 / 10 + 64);
  for (std::size_t k = 0; k < received; ++k) append_received(&rbuf[k * kInitValues]);
  ps_.n_owned = ps_.size();

  dt_ = p_.dt > 0 ? p_.dt : pwave_dt();
  pairs_.clear();
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  order_.clear();
  rebuild();
}

void DemSystem::start_empty(double max_radius, double mean_radius, double min_radius) {
  if (!(max_radius > 0) || !(mean_radius > 0) || !(min_radius > 0))
    throw Error("start_empty: radii must be > 0 (internal error)", true);
  rmax_ = max_radius;
  skin_ = p_.skin > 0 ? p_.skin : 0.2 * mean_radius;
  set_grid();
  double rho_over_e = 0;
  for (const Material &m : mats_.all()) rho_over_e = std::max(rho_over_e, m.density / m.young);
  dt_ = p_.dt > 0 ? p_.dt : p_.dt_safety * min_radius * std::sqrt(rho_over_e);
  ps_.resize(0);
  ps_.n_owned = 0;
  records_.clear();
  record_row_.clear();
  pairs_.clear();
  wl_i_.clear();
  wl_w_.clear();
  wl_ft_.clear();
  order_.clear();
  rebuild();
}

void DemSystem::add_particles(const std::vector<ParticleInit> &mine) {
  std::string bad;
  double rmax = 0;
  for (const auto &q : mine) {
    if (!bad.empty()) break;
    bad = particle_problem(q.gid, q.mat, q.r, q.x, mats_.count(), p_.domain, 0.0);
    rmax = std::max(rmax, q.r);
  }
  check_collective(comm_, bad);
  if (global_sum(comm_, static_cast<std::int64_t>(mine.size())) == 0) return;
  PhaseScope scope(t_migrate_);
  build_records();  // the histories out of the lists, into the particles' records
  check_domain();
  ps_.resize(ps_.n_owned);
  rmax = global_max(comm_, rmax);
  if (rmax > rmax_) {  // a wider ghost layer and larger cells; the slabs stay where they are
    const std::vector<double> bounds = slabs_->bounds();
    rmax_ = rmax;
    set_grid();
    slabs_->set_bounds(bounds);
  }
  // Each new particle to the owner of its position, as set_particles sends them.
  const std::vector<double> rbuf = send_to_owners(mine);
  const std::size_t added = rbuf.size() / kInitValues;
  if (ps_.size() + added > ps_.x.capacity()) ps_.reserve((ps_.size() + added) * 11 / 10 + 64);
  for (std::size_t k = 0; k < added; ++k) append_received(&rbuf[k * kInitValues]);
  ps_.n_owned = ps_.size();
  finish_rebuild();
}

std::vector<double> DemSystem::send_to_owners(const std::vector<ParticleInit> &mine) const {
  std::vector<int> dest(mine.size()), counts(nranks_, 0), at(nranks_, 0);
  for (std::size_t k = 0; k < mine.size(); ++k) counts[dest[k] = slabs_->owner(mine[k].x.x)] += kInitValues;
  for (int r = 1; r < nranks_; ++r) at[r] = at[r - 1] + counts[r - 1];
  std::vector<double> send(mine.size() * kInitValues);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const ParticleInit &q = mine[k];
    const double row[kInitValues] = {bits_as_double(q.gid),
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
    std::copy(row, row + kInitValues, &send[at[dest[k]]]);
    at[dest[k]] += kInitValues;
  }
  return exchange_all(comm_, send, counts);
}

void DemSystem::append_received(const double *in) {
  const std::size_t i = ps_.size();
  ps_.resize(i + 1);
  ps_.gid[i] = bits_as_int64(in[0]);
  ps_.mat[i] = static_cast<int>(in[1]);
  ps_.r[i] = in[2];
  in += 3;
  ps_.x[i] = get3(in);
  ps_.v[i] = get3(in);
  ps_.w[i] = get3(in);
  ps_.x_ref[i] = ps_.x_build[i] = ps_.x[i];
  ps_.rot[i] = ps_.f[i] = ps_.t[i] = Vec3{};
  set_mass(i);
  records_.close_particle();
  record_row_.push_back(records_.offset.size() - 2);
}

void DemSystem::set_particle_materials(const std::vector<Material> &materials) {
  if (static_cast<int>(materials.size()) != mats_.count())
    throw Error("set_particle_materials: " + std::to_string(materials.size()) + " materials for " +
                    std::to_string(mats_.count()) + " (internal error)",
                true);
  mats_ = without_rolling_if(!p_.rolling, MaterialTable(materials));
  for (std::size_t i = 0; i < ps_.size(); ++i) set_mass(i);
  set_wall_pairs();
  need_rebuild_ = true;  // the lists hold each pair's stiffness and material pair
}

void DemSystem::set_dt(double dt) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw Error("set_dt: the time step must be > 0 and finite (internal error)", true);
  dt_ = dt;
}

void DemSystem::reset_reference_positions() {
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    ps_.x_ref[i] = ps_.x[i];
    ps_.rot[i] = Vec3{};
  }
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
  s.bodies = bodies_;
  s.freeze_level = freeze_level_;
  const std::size_t n = ps_.n_owned;
  s.id.assign(ps_.gid.begin(), ps_.gid.begin() + n);
  s.mat.assign(ps_.mat.begin(), ps_.mat.begin() + n);
  s.r.assign(ps_.r.begin(), ps_.r.begin() + n);
  s.x.assign(ps_.x.begin(), ps_.x.begin() + n);
  s.v.assign(ps_.v.begin(), ps_.v.begin() + n);
  s.w.assign(ps_.w.begin(), ps_.w.begin() + n);
  s.x_ref.assign(ps_.x_ref.begin(), ps_.x_ref.begin() + n);
  s.rot.assign(ps_.rot.begin(), ps_.rot.begin() + n);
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
  if (bad.empty() && !mine.bodies.empty() && mine.bodies.size() != bodies_.size())
    bad = "the state has " + std::to_string(mine.bodies.size()) + " bodies, the system " +
          std::to_string(bodies_.size()) + " (a checkpoint of another study?)";
  check_collective(comm_, bad);
  if (global_sum(comm_, static_cast<std::int64_t>(mine.size())) == 0)
    throw Error("no particles to restore", true);
  if (!mine.bodies.empty()) {
    // The motion comes from the state; the faces are the study's (defined again identically).
    for (std::size_t k = 0; k < bodies_.size(); ++k) {
      const std::vector<int> faces = bodies_[k].faces, servo_faces = bodies_[k].servo_faces;
      const std::string name = bodies_[k].name;
      const Vec3 reference = bodies_[k].reference;
      bodies_[k] = mine.bodies[k];
      bodies_[k].faces = faces;
      bodies_[k].servo_faces = servo_faces;
      bodies_[k].name = name;
      bodies_[k].reference = reference;
    }
  }
  step_ = mine.step;
  time_ = mine.time;
  dt_ = p_.dt > 0 ? p_.dt : mine.dt;
  skin_ = mine.skin;
  rmax_ = mine.max_radius;
  rebuilds_ = mine.rebuilds;
  last_rebuild_step_ = mine.last_rebuild_step;
  max_imbalance_ = mine.max_imbalance;
  freeze_level_ = mine.freeze_level;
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
    // The candidates of the interrupted run: its bodies where they were at the last rebuild.
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      place_faces(static_cast<int>(k), bodies_[k].displacement_at_build);
    sort_and_build_lists(true);
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      place_faces(static_cast<int>(k), bodies_[k].displacement);
  }
  need_rebuild_ = mine.need_rebuild;
  ghosts_current_ = true;  // the ghosts were sent with their current positions and velocities
  restoring_ = true;
  hand_histories_to_external();
  restoring_ = false;
}

void DemSystem::set_clock(std::int64_t step, double time) {
  for (Body &b : bodies_) b.motion_t0 += time - time_;
  last_rebuild_step_ += step - step_;
  step_ = step;
  time_ = time;
}

void DemSystem::rebuild() {
  PhaseScope s(t_migrate_);
  check_collective(comm_, deep_overlap_);
  build_records();
  check_domain();  // before the balance, which bins the positions
  if (p_.balance_every > 0 && nranks_ > 1 && rebuilds_ > 0 && rebuilds_ % p_.balance_every == 0) balance();
  ps_.resize(ps_.n_owned);  // drop the ghosts
  finish_rebuild();
}

void DemSystem::finish_rebuild() {
  {
    PhaseScope s(t_migrate_);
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
  for (Body &b : bodies_) b.displacement_at_build = b.displacement;
  ++rebuilds_;
  last_rebuild_step_ = step_;
  need_rebuild_ = false;
  ghosts_current_ = true;
  hand_histories_to_external();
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

void DemSystem::step() {
  if (step_ + 1 == nan_hook_step_)
    for (std::size_t i = 0; i < ps_.n_owned; ++i)
      if (ps_.gid[i] == nan_hook_id_) ps_.v[i].x = std::numeric_limits<double>::quiet_NaN();
  move_prescribed_bodies();
  if (need_rebuild_)
    rebuild();
  else
    refresh_ghosts();
  compute_forces();
  integrate();
  move_servo_bodies();
  // A body that moved more than half the skin since the last rebuild (bodies are the same on every
  // rank): with the particles' own half skin, a contact can then not have been missed.
  for (const Body &b : bodies_)
    if (norm2(b.displacement - b.displacement_at_build) > 0.25 * skin_ * skin_) need_rebuild_ = true;
  ++step_;
  time_ += dt_;
}

void DemSystem::integrate() {
  double max_d2 = 0;
  {
    PhaseScope s(t_integ_);
    const double dt = dt_, lambda = p_.damping;
    const double keep = 1.0 / (1.0 + p_.viscous * dt);  // exactly 1 without viscous damping
    const Vec3 g = p_.gravity;
    // Cundall local damping: each component of the net force (torque) is scaled by
    // 1 - lambda*sign(F_k v_k), v the stored mid-step velocity (spin); branch-free.
    auto damp = [lambda](double a, double v) {
      const double p = a * v;
      return a * (1.0 - lambda * static_cast<double>((p > 0) - (p < 0)));
    };
    Vec3 *xs = ps_.x.data(), *vs = ps_.v.data(), *ws = ps_.w.data(), *fs = ps_.f.data(), *ts = ps_.t.data();
    Vec3 *rs = ps_.rot.data();
    const Vec3 *xb = ps_.x_build.data();
    const double *im = ps_.inv_mass.data(), *ii = ps_.inv_inertia.data();
    if (acc2_reset_ || acc2_.size() != ps_.n_owned) acc2_.assign(ps_.n_owned, 0.0);
    acc2_reset_ = false;
    double *acc2 = acc2_.data();
    auto advance = [&](std::size_t i) {
      Vec3 &v = vs[i], &w = ws[i], &x = xs[i];
      const Vec3 a = im[i] * fs[i] + g;
      acc2[i] = norm2(a);  // for the unbalanced force (a measurement)
      const Vec3 al = ii[i] * ts[i];
      fs[i] = ts[i] = Vec3{};  // zeroed here, where they are read last: no separate pass
      v.x = keep * (v.x + dt * damp(a.x, v.x));
      v.y = keep * (v.y + dt * damp(a.y, v.y));
      v.z = keep * (v.z + dt * damp(a.z, v.z));
      x += dt * v;
      w.x = keep * (w.x + dt * damp(al.x, w.x));
      w.y = keep * (w.y + dt * damp(al.y, w.y));
      w.z = keep * (w.z + dt * damp(al.z, w.z));
      rs[i] += dt * w;
      const double d2 = norm2(x - xb[i]);
      // A NaN (a non-finite force or velocity) counts as infinitely far: the rebuild it asks for
      // reports the particle (check_domain).
      max_d2 = d2 <= max_d2 ? max_d2 : (d2 == d2 ? d2 : std::numeric_limits<double>::infinity());
    };
    // Frozen particles (set_freeze_level) are not visited: still, their acceleration 0 (set at the
    // rebuild), the forces the force loop adds to them never read (a rebuild zeroes them).
    if (moving_.size() == ps_.n_owned)
      for (std::size_t i = 0; i < ps_.n_owned; ++i) advance(i);
    else
      for (const std::uint32_t i : moving_) advance(i);
    if (!deep_overlap_.empty()) max_d2 = std::numeric_limits<double>::infinity();  // rebuild: report it
  }
  ghosts_current_ = false;
  PhaseScope s(t_sync_);
  need_rebuild_ = global_max(comm_, max_d2) > 0.25 * skin_ * skin_;
}

}  // namespace fedem
