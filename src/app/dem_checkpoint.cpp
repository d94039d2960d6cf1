#include "app/dem_checkpoint.hpp"

#include <algorithm>
#include <utility>

#include "mpi/all_to_all.hpp"
#include "mpi/sort_owners.hpp"

namespace fedem {

namespace {

// A body's motion as one row of doubles (dataset dem/bodies).
constexpr int kBodyWidth = 29;

void put(std::vector<double> &row, Vec3 a) {
  row.insert(row.end(), {a.x, a.y, a.z});
}
Vec3 take(const double *&p) {
  const Vec3 a{p[0], p[1], p[2]};
  p += 3;
  return a;
}

void body_row(const Body &b, std::vector<double> &row) {
  const BodyMotion &m = b.motion;
  put(row, b.displacement);
  put(row, b.velocity);
  put(row, b.displacement_at_build);
  row.push_back(static_cast<double>(m.kind));
  put(row, m.velocity);
  put(row, m.amplitude);
  row.push_back(m.frequency);
  put(row, m.axis);
  row.insert(row.end(), {m.target, m.area, m.gain, m.max_step, b.motion_t0});
  put(row, b.motion_x0);
  row.push_back(b.active ? 1.0 : 0.0);
}

Body body_from_row(const double *p) {
  Body b;
  BodyMotion &m = b.motion;
  b.displacement = take(p);
  b.velocity = take(p);
  b.displacement_at_build = take(p);
  m.kind = static_cast<MotionKind>(static_cast<int>(*p++));
  m.velocity = take(p);
  m.amplitude = take(p);
  m.frequency = *p++;
  m.axis = take(p);
  m.target = *p++;
  m.area = *p++;
  m.gain = *p++;
  m.max_step = *p++;
  b.motion_t0 = *p++;
  b.motion_x0 = take(p);
  b.active = *p++ != 0;
  return b;
}

}  // namespace

std::string write_dem_checkpoint(CheckpointWriter &w, const DemSystem &dem) {
  DemState s;
  dem.export_state(s);
  return write_dem_state(w, std::move(s), "dem");
}

std::string write_dem_state(CheckpointWriter &w, DemState s, const std::string &group) {
  MPI_Comm comm = w.comm();
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::int64_t local[2] = {static_cast<std::int64_t>(s.size()),
                           static_cast<std::int64_t>(s.records.partner.size())},
               total[2] = {0, 0};
  MPI_Allreduce(local, total, 2, MPI_INT64_T, MPI_SUM, comm);
  w.group(group);
  w.attribute(group, "step", s.step);
  w.attribute(group, "time", s.time);
  w.attribute(group, "dt", s.dt);
  w.attribute(group, "skin", s.skin);
  w.attribute(group, "max_radius", s.max_radius);
  w.attribute(group, "rebuilds", s.rebuilds);
  w.attribute(group, "last_rebuild_step", s.last_rebuild_step);
  w.attribute(group, "need_rebuild", static_cast<std::int64_t>(s.need_rebuild));
  w.attribute(group, "max_imbalance", s.max_imbalance);
  w.attribute(group, "freeze_level", s.freeze_level);
  w.attribute(group, "ranks", static_cast<std::int64_t>(size));
  w.attribute(group, "particles", total[0]);
  w.attribute(group, "records", total[1]);
  w.write(group + "/slab_bounds", rank == 0 ? s.slab_bounds : std::vector<double>());
  std::vector<double> bodies;
  if (rank == 0)
    for (const Body &b : s.bodies) body_row(b, bodies);
  w.write(group + "/bodies", bodies, kBodyWidth);
  const std::string note = "dem: " + std::to_string(total[0]) + " particles, " + std::to_string(total[1]) +
                           " contact records, lists of step " + std::to_string(s.last_rebuild_step) +
                           ", rebuild pending: " + (s.need_rebuild ? "yes" : "no");

  // Rows in id order whatever the rank count: every particle goes to the rank that holds its id
  // in a sort by id, then each rank writes its run in order.
  if (size > 1) {
    const std::vector<int> dest = key_owners(comm, s.id);
    std::vector<int> counts(size, 0), at(size, 0);
    for (std::size_t k = 0; k < s.size(); ++k) counts[dest[k]] += static_cast<int>(s.packed_size(k));
    for (int r = 1; r < size; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<double> send(static_cast<std::size_t>(at[size - 1] + counts[size - 1]));
    for (std::size_t k = 0; k < s.size(); ++k) {
      s.pack(k, &send[at[dest[k]]]);
      at[dest[k]] += static_cast<int>(s.packed_size(k));
    }
    s = DemState{};  // its memory back before the receive buffer takes as much
    const std::vector<double> in = exchange_all(comm, send, counts);
    send = std::vector<double>();
    for (const double *p = in.data(), *end = p + in.size(); p < end;) p = s.unpack(p);
  }
  const std::size_t n = s.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });

  // Column by column through the order, in one reused buffer of doubles.
  std::vector<double> col;
  auto scalars = [&](const std::vector<double> &from) -> const std::vector<double> & {
    col.resize(n);
    for (std::size_t k = 0; k < n; ++k) col[k] = from[order[k]];
    return col;
  };
  auto vectors = [&](const std::vector<Vec3> &from) -> const std::vector<double> & {
    col.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 &a = from[order[k]];
      col[3 * k] = a.x, col[3 * k + 1] = a.y, col[3 * k + 2] = a.z;
    }
    return col;
  };
  std::vector<std::int64_t> ids(n), partner;
  std::vector<int> mat(n), nrec(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = s.id[order[k]];
    mat[k] = s.mat[order[k]];
  }
  w.write(group + "/id", ids);
  w.write(group + "/material", mat);
  w.write(group + "/radius", scalars(s.r));
  w.write(group + "/x", vectors(s.x), 3);
  w.write(group + "/v", vectors(s.v), 3);
  w.write(group + "/w", vectors(s.w), 3);
  w.write(group + "/x_ref", vectors(s.x_ref), 3);
  w.write(group + "/rot", vectors(s.rot), 3);
  w.write(group + "/x_build", vectors(s.x_build), 3);
  // Each particle's records by partner: their order in memory follows the rank's list.
  partner.reserve(s.records.partner.size());
  col.clear();
  col.reserve(6 * s.records.partner.size());
  std::vector<std::size_t> rec;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    rec.clear();
    for (std::size_t q = s.records.offset[i]; q < s.records.offset[i + 1]; ++q) rec.push_back(q);
    std::sort(rec.begin(), rec.end(),
              [&](std::size_t a, std::size_t b) { return s.records.partner[a] < s.records.partner[b]; });
    nrec[k] = static_cast<int>(rec.size());
    for (std::size_t q : rec) {
      const ContactHistory &h = s.records.hist[q];
      partner.push_back(s.records.partner[q]);
      col.insert(col.end(), {h.ft.x, h.ft.y, h.ft.z, h.roll.x, h.roll.y, h.roll.z});
    }
  }
  w.write(group + "/record_count", nrec);
  w.write(group + "/record_partner", partner);
  w.write(group + "/record_history", col, 6);
  return note;
}

void read_dem_checkpoint(const CheckpointReader &r, DemSystem &dem) {
  dem.restore_state(read_dem_state(r, "dem"));
}

DemState read_dem_state(const CheckpointReader &r, const std::string &group) {
  MPI_Comm comm = r.comm();
  DemState s;
  s.step = r.int_attribute(group, "step");
  s.time = r.real_attribute(group, "time");
  s.dt = r.real_attribute(group, "dt");
  s.skin = r.real_attribute(group, "skin");
  s.max_radius = r.real_attribute(group, "max_radius");
  s.rebuilds = r.int_attribute(group, "rebuilds");
  s.last_rebuild_step = r.int_attribute(group, "last_rebuild_step");
  s.need_rebuild = r.int_attribute(group, "need_rebuild") != 0;
  s.max_imbalance = r.real_attribute(group, "max_imbalance");
  s.freeze_level = r.real_attribute(group, "freeze_level");
  const std::int64_t particles = r.int_attribute(group, "particles");
  const std::int64_t records = r.int_attribute(group, "records");
  r.read(group + "/slab_bounds", 0, r.rows(group + "/slab_bounds", 1), 1, s.slab_bounds);
  std::vector<double> bodies;
  r.read(group + "/bodies", 0, r.rows(group + "/bodies", kBodyWidth), kBodyWidth, bodies);
  for (std::size_t k = 0; k + kBodyWidth <= bodies.size(); k += kBodyWidth)
    s.bodies.push_back(body_from_row(&bodies[k]));
  r.check(r.rows(group + "/id", 1) != particles || r.rows(group + "/record_partner", 1) != records
              ? "is corrupt: its '" + group + "' datasets disagree with its particle and record counts"
              : "");

  std::int64_t first = 0, count = 0;
  even_rows(comm, particles, &first, &count);
  // Straight into the state's arrays: a Vec3 is three doubles, a ContactHistory six.
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(ContactHistory) == 6 * sizeof(double),
                "Vec3 and ContactHistory are plain doubles");
  const auto n = static_cast<std::size_t>(count);
  std::vector<int> nrec;
  r.read(group + "/id", first, count, 1, s.id);
  r.read(group + "/material", first, count, 1, s.mat);
  r.read(group + "/radius", first, count, 1, s.r);
  for (auto [name, col] : {std::pair{group + "/x", &s.x},
                           {group + "/v", &s.v},
                           {group + "/w", &s.w},
                           {group + "/x_ref", &s.x_ref},
                           {group + "/x_build", &s.x_build}}) {
    col->resize(n);
    r.read(name, first, count, 3, reinterpret_cast<double *>(col->data()));
  }
  // The rotations since the displacement reference; a file written before they were kept (the
  // shipped packings among them) has none: they count from zero.
  s.rot.assign(n, Vec3{});
  if (r.has(group + "/rot"))
    r.read(group + "/rot", first, count, 3, reinterpret_cast<double *>(s.rot.data()));
  r.read(group + "/record_count", first, count, 1, nrec);
  // This rank's records follow those of the particles before its share.
  std::int64_t mine = 0, before = 0, total = 0;
  std::string bad;
  for (int c : nrec) {
    if (c < 0) bad = "is corrupt: a negative record count";
    mine += c;
  }
  MPI_Exscan(&mine, &before, 1, MPI_INT64_T, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) before = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm);
  r.check(!bad.empty() ? bad : (total != records ? "is corrupt: its record counts do not add up" : ""));
  r.read(group + "/record_partner", before, mine, 1, s.records.partner);
  s.records.hist.resize(static_cast<std::size_t>(mine));
  r.read(group + "/record_history", before, mine, 6, reinterpret_cast<double *>(s.records.hist.data()));
  s.records.offset.assign(1, 0);
  s.records.offset.reserve(n + 1);
  for (int c : nrec) s.records.offset.push_back(s.records.offset.back() + static_cast<std::size_t>(c));
  return s;
}

}  // namespace fedem
