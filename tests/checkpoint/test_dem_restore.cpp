// DemSystem::export_state / restore_state at np = 1, 2, 3: a run restored from its state goes on
// bitwise like the uninterrupted run, whether the state was taken with a rebuild pending or not,
// whether each rank restores its own share, one rank gives everything, or rank 0 alone restores
// the whole state on MPI_COMM_SELF (another rank count); and through a checkpoint file whose
// contact records all lie in one rank's share.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cstring>
#include <map>

#include "../dem/dem_test_util.hpp"
#include "app/checkpointing.hpp"
#include "app/dem_checkpoint.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_io.hpp"
#include "mpi/bit_cast.hpp"

using namespace fedem;

namespace {

int rank_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}

// Every rank's particles of `s` on rank 0 of `comm` (scalars kept); empty elsewhere.
DemState gather(MPI_Comm comm, const DemState &s) {
  std::vector<double> mine;
  for (std::size_t k = 0; k < s.size(); ++k) {
    mine.push_back(bits_as_double(s.id[k]));
    mine.push_back(s.mat[k]);
    mine.push_back(s.r[k]);
    for (const Vec3 &a : {s.x[k], s.v[k], s.w[k], s.x_ref[k], s.x_build[k]})
      mine.insert(mine.end(), {a.x, a.y, a.z});
    mine.push_back(static_cast<double>(s.records.offset[k + 1] - s.records.offset[k]));
    for (std::size_t q = s.records.offset[k]; q < s.records.offset[k + 1]; ++q) {
      const ContactHistory &h = s.records.hist[q];
      mine.insert(mine.end(), {bits_as_double(s.records.partner[q]), h.ft.x, h.ft.y, h.ft.z, h.roll.x,
                               h.roll.y, h.roll.z});
    }
  }
  int size = 1;
  MPI_Comm_size(comm, &size);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  int total = 0;
  for (int k = 0; k < size; ++k) displs[k] = total, total += counts[k];
  std::vector<double> all(rank_of(comm) == 0 ? total : 0);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm);
  DemState out = s;
  out.clear();
  for (std::size_t p = 0; p < all.size();) {
    out.id.push_back(bits_as_int64(all[p]));
    out.mat.push_back(static_cast<int>(all[p + 1]));
    out.r.push_back(all[p + 2]);
    p += 3;
    for (auto *col : {&out.x, &out.v, &out.w, &out.x_ref, &out.x_build}) {
      col->push_back({all[p], all[p + 1], all[p + 2]});
      p += 3;
    }
    const auto nrec = static_cast<std::size_t>(all[p++]);
    for (std::size_t q = 0; q < nrec; ++q, p += 7)
      out.records.add(bits_as_int64(all[p]),
                      {{all[p + 1], all[p + 2], all[p + 3]}, {all[p + 4], all[p + 5], all[p + 6]}});
    out.records.close_particle();
  }
  return out;
}

// A gathered state as id -> every bit of the particle and its records (sorted by partner).
std::map<std::int64_t, std::vector<std::int64_t>> canonical(const DemState &s) {
  std::map<std::int64_t, std::vector<std::int64_t>> out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::vector<std::int64_t> &v = out[s.id[k]];
    v.push_back(s.mat[k]);
    v.push_back(bits_as_int64(s.r[k]));
    for (const Vec3 &a : {s.x[k], s.v[k], s.w[k], s.x_ref[k], s.x_build[k]})
      for (double c : {a.x, a.y, a.z}) v.push_back(bits_as_int64(c));
    std::map<std::int64_t, std::vector<std::int64_t>> rec;
    for (std::size_t q = s.records.offset[k]; q < s.records.offset[k + 1]; ++q) {
      const ContactHistory &h = s.records.hist[q];
      for (double c : {h.ft.x, h.ft.y, h.ft.z, h.roll.x, h.roll.y, h.roll.z})
        rec[s.records.partner[q]].push_back(bits_as_int64(c));
    }
    for (const auto &[partner, bits_of_h] : rec) {
      v.push_back(partner);
      v.insert(v.end(), bits_of_h.begin(), bits_of_h.end());
    }
  }
  return out;
}

// The settled bed of the CLI tests: lasting contacts with history, rebuilds every few tens of
// steps, slabs rebalanced at every second rebuild.
const Box kBox{{0, 0, 0}, {0.15, 0.3, 0.3}};

DemParams params() {
  DemParams p;
  p.dt = 2e-5;
  p.domain = kBox;
  p.domain_margin = 0.05;
  p.balance_every = 2;
  p.balance_tolerance = 1.0;
  return p;
}

std::unique_ptr<DemSystem> make(MPI_Comm c) {
  return std::make_unique<DemSystem>(c, params(), MaterialTable({Material{}}),
                                     std::vector<Material>{Material{}}, test::box_walls(kBox));
}

std::vector<ParticleInit> bed(MPI_Comm c) {
  return read_particles_text(c, std::string(FEDEM_TEST_DATA) + "/bed_4k.txt");
}

}  // namespace

TEST(DemRestore, GoesOnBitwiseWithAndWithoutAPendingRebuild) {
  const MPI_Comm world = PETSC_COMM_WORLD;
  auto a = make(world);
  a->set_particles(bed(world));
  a->run(200);
  DemState states[2];
  std::int64_t pairs_at[2];
  for (int pending = 0; pending < 2; ++pending) {
    while (a->rebuild_pending() != static_cast<bool>(pending)) a->step();
    a->export_state(states[pending]);
    pairs_at[pending] = a->counts().list_pairs;
    EXPECT_EQ(states[pending].need_rebuild, static_cast<bool>(pending));
  }
  const std::int64_t end = a->step_count() + 300;
  a->run(end - a->step_count());
  DemState final_a;
  a->export_state(final_a);
  const auto expected = canonical(gather(world, final_a));
  const bool root = rank_of(world) == 0;
  if (root) {
    EXPECT_EQ(expected.size(), 4000u);
    std::size_t with_records = 0;
    for (const auto &[id, v] : expected) with_records += v.size() > 17;
    EXPECT_GT(with_records, 500u) << "the state must carry contact histories";
  }

  for (int pending = 0; pending < 2; ++pending) {
    const DemState &s = states[pending];
    const DemState all = gather(world, s);
    DemState none = s;
    none.clear();
    // Each rank its own share; then everything from rank 0 (restore_state sends it on).
    for (int how = 0; how < 2; ++how) {
      auto b = make(world);
      b->restore_state(how == 0 ? s : (root ? all : none));
      EXPECT_EQ(b->step_count(), s.step);
      EXPECT_EQ(b->rebuild_pending(), static_cast<bool>(pending));
      EXPECT_EQ(b->counts().list_pairs, pairs_at[pending]) << "the restored lists are the interrupted run's";
      b->run(end - b->step_count());
      DemState final_b;
      b->export_state(final_b);
      const auto got = canonical(gather(world, final_b));
      if (root) {
        EXPECT_TRUE(got == expected) << "pending " << pending << ", restore " << how;
      }
    }
    // Another rank count: rank 0 alone.
    if (root) {
      auto c = make(MPI_COMM_SELF);
      c->restore_state(all);
      EXPECT_EQ(c->counts().list_pairs, pairs_at[pending]);
      c->run(end - c->step_count());
      DemState final_c;
      c->export_state(final_c);
      EXPECT_TRUE(canonical(final_c) == expected) << "pending " << pending << ", restored on one rank";
    }
    MPI_Barrier(world);
  }
}

TEST(DemRestore, ExportChangesNothing) {
  const MPI_Comm world = PETSC_COMM_WORLD;
  auto run = [&](bool export_every_step) {
    auto d = make(world);
    d->set_particles(bed(world));
    DemState s;
    for (int k = 0; k < 300; ++k) {
      d->step();
      if (export_every_step) d->export_state(s);
    }
    d->export_state(s);
    return canonical(gather(world, s));
  };
  const auto plain = run(false), exported = run(true);
  if (rank_of(world) == 0) {
    EXPECT_TRUE(plain == exported);
  }
}

// The DEM section through a real checkpoint file, when every contact record lies in one rank's
// even share of the ids: 30 particles on a line along x, only particles 1 and 2 touching (a
// frictional contact, sliding, so its record carries a tangential force). Rank 0's share of the
// ids (1-15 at np = 2, 1-10 at np = 3) then holds all the records and the other ranks read none:
// the read took two different collectives before (a hang or a false verdict). Restored, the state
// is the writer's bit for bit.
TEST(DemRestore, ThroughAFileWhoseRecordsAllLieInOneRanksShare) {
  const MPI_Comm world = PETSC_COMM_WORLD;
  const Box box{{0, 0, 0}, {0.3, 0.05, 0.05}};
  DemParams p;
  p.dt = 1e-6;
  p.domain = box;
  p.domain_margin = 0.05;
  p.gravity = {0, 0, 0};
  auto make_line = [&] {
    return std::make_unique<DemSystem>(world, p, MaterialTable({Material{}}),
                                       std::vector<Material>{Material{}}, std::vector<Wall>{});
  };
  std::vector<ParticleInit> line;
  if (rank_of(world) == 0)
    for (int k = 0; k < 30; ++k) {
      ParticleInit q;
      q.gid = k + 1;
      q.r = 0.004;
      q.x = {0.005 + 0.0099 * k, 0.025, 0.025};
      if (k == 1) q.x.x = 0.005 + 0.0079;  // 0.1 mm of overlap with particle 1
      if (k == 1) q.v = {0, 0.05, 0};      // sliding past it
      line.push_back(q);
    }
  auto a = make_line();
  a->set_particles(line);
  a->run(20);
  int size = 1;
  MPI_Comm_size(world, &size);
  const std::string path = "dem_restore_one_share_np" + std::to_string(size) + ".h5";
  {
    CheckpointWriter w(world, path, a->step_count(), a->time());
    write_dem_checkpoint(w, *a);
    w.commit();
  }
  DemState sa;
  a->export_state(sa);
  const auto expected = canonical(gather(world, sa));
  if (rank_of(world) == 0) {
    std::size_t records = 0;
    for (const auto &[id, v] : expected) records += (v.size() - 17) / 7;
    EXPECT_EQ(records, 1u) << "one contact, between particles 1 and 2";
  }
  auto b = make_line();
  {
    CheckpointReader r(world, path);
    read_dem_checkpoint(r, *b);
  }
  DemState sb;
  b->export_state(sb);
  const auto got = canonical(gather(world, sb));
  if (rank_of(world) == 0) {
    EXPECT_TRUE(got == expected);
  }
}
