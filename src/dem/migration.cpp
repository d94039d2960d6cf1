// DemSystem's particles between ranks: particles and their contact records packed into buffers of
// doubles (and DemState's packing, which restore_state and the checkpoints use), the domain check
// before a migration, the migration itself, the load balance of the slabs, and the ghosts (their
// exchange at a rebuild, their refresh every step).
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/dem_internal.hpp"
#include "dem/dem_system.hpp"
#include "mpi/bit_cast.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

// One particle's records as pack_particle and DemState::pack write them (their count, then per
// record the partner's bits, ft and roll), appended to `r` as the record list of a new particle.
void unpack_records(const double *&in, ContactRecords &r) {
  const auto n = static_cast<std::size_t>(*in++);
  for (std::size_t q = 0; q < n; ++q) {
    const std::int64_t partner = bits_as_int64(*in++);
    ContactHistory h;
    h.ft = get3(in);
    h.roll = get3(in);
    r.add(partner, h);
  }
  r.close_particle();
}

}  // namespace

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
    put(out, ps_.rot[i]);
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
  // when with_ref, without x_ref, rot and x_build otherwise), so that appending never doubles a
  // capacity: the records and the particle arrays are the largest arrays.
  const std::size_t head = DemState::kPackedHead - 1 - (with_ref ? 0 : 9),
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
    ps_.rot[i] = get3(in);
    ps_.x_build[i] = get3(in);
  } else {
    ps_.x_ref[i] = ps_.x_build[i] = ps_.x[i];
    ps_.rot[i] = Vec3{};
  }
  ps_.f[i] = ps_.t[i] = Vec3{};
  set_mass(i);
  unpack_records(in, records_);
  record_row_.push_back(records_.offset.size() - 2);
}

void DemState::clear() {
  id.clear();
  mat.clear();
  r.clear();
  for (auto *a : {&x, &v, &w, &x_ref, &rot, &x_build}) a->clear();
  records.clear();
}

double *DemState::pack(std::size_t k, double *o) const {
  *o++ = bits_as_double(id[k]);
  *o++ = mat[k];
  *o++ = r[k];
  for (const Vec3 &a : {x[k], v[k], w[k], x_ref[k], rot[k], x_build[k]}) {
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
  for (auto *col : {&x, &v, &w, &x_ref, &rot, &x_build}) col->push_back(get3(in));
  unpack_records(in, records);
  return in;
}

void DemSystem::check_domain() const {
  const Box &d = p_.domain;
  const double m = p_.domain_margin;
  std::string bad;
  auto finite = [](Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); };
  // The hint of a state that blew up: the step against the P-wave estimate of docs/model.md.
  auto hint = [&] {
    double pwave = std::numeric_limits<double>::infinity();  // this rank's share of pwave_dt()
    for (std::size_t k = 0; k < ps_.n_owned; ++k) {
      const Material &mat = mats_[ps_.mat[k]];
      pwave = std::min(pwave, p_.dt_safety * ps_.r[k] * std::sqrt(mat.density / mat.young));
    }
    return " (dt = " + std::to_string(dt_) + " s, the P-wave estimate " + std::to_string(pwave) +
           " s): the time step is too large for the contact stiffness, or a force was not finite "
           "(-dem_dt, -dem_dt_safety, -dem_young)";
  };
  for (std::size_t i = 0; i < ps_.n_owned && bad.empty(); ++i) {
    const Vec3 x = ps_.x[i];
    // The message's head is built only for a particle that fails (not one string per particle).
    auto who = [&] { return "step " + std::to_string(step_) + ": particle " + std::to_string(ps_.gid[i]); };
    if (!finite(ps_.v[i]) || !finite(ps_.w[i]))
      bad = who() + " has a velocity that is not finite" + hint();
    else if (!finite(x))
      bad = who() + " has a position that is not finite" + hint();
    else if (x.x < d.lo.x - m || x.x > d.hi.x + m || x.y < d.lo.y - m || x.y > d.hi.y + m ||
             x.z < d.lo.z - m || x.z > d.hi.z + m)
      bad = who() + " left the domain: it is at " + vec_str(x) + ", the box is " + vec_str(d.lo) + " - " +
            vec_str(d.hi) + " (add walls, enlarge -dem_box or -dem_box_margin, or reduce -dem_dt)";
    else if (norm(x - ps_.x_build[i]) > slabs_->min_width())
      bad = who() + " moved " + std::to_string(norm(x - ps_.x_build[i])) +
            " m since the last neighbour rebuild, more than a slab (" + std::to_string(slabs_->min_width()) +
            " m): the time step is too large (-dem_dt)";
  }
  check_collective(comm_, bad);
}

// Keeps the owned particles for which keep(i) is true, compacted in place with their records
// (no second copy of the records: the peak memory of a rebuild); the others are handed to
// drop(i) first. This needs record rows increasing with the particle index, as build_records()
// and migrate() leave them: particle k's records then never overwrite records still to be read,
// and offset[k + 1] is written only after the offsets of particle i >= k have been read. Returns
// the particles kept.
template <class Keep, class Drop>
std::size_t DemSystem::compact_owned(Keep keep, Drop drop) {
  std::size_t k = 0, kept_records = 0;
  for (std::size_t i = 0; i < ps_.n_owned; ++i) {
    if (!keep(i)) {
      drop(i);
      continue;
    }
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
  }
  records_.offset.resize(k + 1);
  records_.partner.resize(kept_records);
  records_.hist.resize(kept_records);
  return k;
}

void DemSystem::migrate() {
  for (int pass = 0; pass <= nranks_; ++pass) {
    buf_.send[0].clear();
    buf_.send[1].clear();
    std::int64_t sent = 0;
    const std::size_t k = compact_owned([&](std::size_t i) { return slabs_->owner(ps_.x[i].x) == rank_; },
                                        [&](std::size_t i) {
                                          const int o = slabs_->owner(ps_.x[i].x);
                                          pack_particle(i, buf_.send[o < rank_ ? 0 : 1], true, true);
                                          ++sent;
                                        });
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

std::int64_t DemSystem::remove_particles(const std::function<bool(std::int64_t, Vec3, double)> &remove) {
  PhaseScope scope(t_migrate_);
  build_records();
  check_domain();
  ps_.resize(ps_.n_owned);
  std::int64_t removed = 0;
  const std::size_t k = compact_owned([&](std::size_t i) { return !remove(ps_.gid[i], ps_.x[i], ps_.r[i]); },
                                      [&](std::size_t) { ++removed; });
  ps_.resize(k);
  ps_.n_owned = k;
  record_row_.resize(k);
  for (std::size_t i = 0; i < k; ++i) record_row_[i] = i;
  finish_rebuild();
  return global_sum(comm_, removed);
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

}  // namespace fedem
