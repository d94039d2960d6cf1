// MPI invariants of the distributed DEM engine, run at np = 1, 2 and 3: ownership after
// migration, conservation, ghosts equal to owners, and bitwise-identical results at any rank count
// (compared against a serial run of the same problem on rank 0's MPI_COMM_SELF).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "dem/dem_system.hpp"
#include "dem/particle_io.hpp"
#include "dem_test_util.hpp"

using namespace fedem;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

// All owned (gid, x, v) of every rank, on every rank.
std::map<std::int64_t, std::pair<Vec3, Vec3>> all_owned(const DemSystem &dem, std::int64_t *duplicates) {
  const ParticleStore &ps = dem.particles();
  std::vector<double> mine;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    mine.push_back(static_cast<double>(ps.gid[i]));
    for (Vec3 a : {ps.x[i], ps.v[i]}) {
      mine.push_back(a.x);
      mine.push_back(a.y);
      mine.push_back(a.z);
    }
  }
  int size = 1;
  MPI_Comm_size(dem.comm(), &size);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, dem.comm());
  int total = 0;
  for (int k = 0; k < size; ++k) displs[k] = total, total += counts[k];
  std::vector<double> all(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 dem.comm());
  std::map<std::int64_t, std::pair<Vec3, Vec3>> out;
  *duplicates = 0;
  for (int k = 0; k < total; k += 7) {
    const auto id = static_cast<std::int64_t>(all[k]);
    if (out.count(id)) ++*duplicates;
    out[id] = {{all[k + 1], all[k + 2], all[k + 3]}, {all[k + 4], all[k + 5], all[k + 6]}};
  }
  return out;
}

DemParams params(Box box) {
  DemParams p;
  p.dt = 2e-5;
  p.domain = box;
  p.domain_margin = 0.05;
  return p;
}

}  // namespace

// Particles flying in all directions without gravity, walls or damping: migration every few steps.
TEST(DemMpi, MigrationKeepsEveryParticleOnceAndConservesMomentum) {
  const Box box{{0, 0, 0}, {0.24, 0.05, 0.05}};
  DemParams p = params(box);
  p.gravity = {0, 0, 0};
  p.damping = 0;
  p.balance_every = 3;
  p.balance_tolerance = 1.0;  // rebalance whenever possible: the boundaries move often
  auto init = test::lattice(PETSC_COMM_WORLD, box, 0.0101, 0.0035, 0.0048, 2.0);
  std::int64_t n0 = static_cast<std::int64_t>(init.size());
  MPI_Bcast(&n0, 1, MPI_INT64_T, 0, PETSC_COMM_WORLD);
  ASSERT_GT(n0, 300);
  DemSystem dem(PETSC_COMM_WORLD, p, MaterialTable({Material{}}), {Material{}}, {});
  dem.set_particles(init);
  const Vec3 p0 = dem.total_momentum();
  const std::vector<double> bounds0 = dem.slabs().bounds();
  double scale = 0;
  {
    double local = 0;
    for (std::size_t i = 0; i < dem.particles().n_owned; ++i)
      local += norm(dem.particles().v[i]) / dem.particles().inv_mass[i];
    MPI_Allreduce(&local, &scale, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  }
  for (int block = 0; block < 6; ++block) {
    dem.run(100);
    std::int64_t dup = 0;
    const auto owned = all_owned(dem, &dup);
    EXPECT_EQ(dup, 0) << "a particle is owned twice";
    EXPECT_EQ(static_cast<std::int64_t>(owned.size()), n0);
    EXPECT_EQ(dem.counts().particles, n0);
    const Vec3 pm = dem.total_momentum();
    EXPECT_LT(norm(pm - p0), 1e-12 * scale) << "momentum drift " << norm(pm - p0);
    // Ghosts equal their owners once refreshed.
    dem.sync_ghosts();
    const ParticleStore &ps = dem.particles();
    int mismatched = 0;
    for (std::size_t g = ps.n_owned; g < ps.size(); ++g) {
      auto it = owned.find(ps.gid[g]);
      if (it == owned.end() || norm(it->second.first - ps.x[g]) != 0 ||
          norm(it->second.second - ps.v[g]) != 0)
        ++mismatched;
    }
    EXPECT_EQ(mismatched, 0);
    // Every owned particle lies in its slab as of the last rebuild (they move by less than the
    // skin between rebuilds).
    int outside = 0;
    for (std::size_t i = 0; i < ps.n_owned; ++i)
      if (dem.slabs().owner(ps.x_build[i].x) != dem.slabs().rank()) ++outside;
    EXPECT_EQ(outside, 0);
  }
  EXPECT_GT(dem.rebuild_count(), 5);
  // The slabs followed the work (particles fly apart unevenly): the boundaries moved.
  if (dem.slabs().size() > 1) {
    EXPECT_NE(dem.slabs().bounds(), bounds0);
  }
}

// A bed settles under gravity in a box, then runs 2,000 more steps; the positions are bitwise those
// of the serial run.
TEST(DemMpi, SettledPackingIsBitwiseIdenticalAtAnyRankCount) {
  const Box box{{0, 0, 0}, {0.3, 0.05, 0.12}};
  DemParams p = params(box);
  p.balance_every = 2;
  p.balance_tolerance = 1.0;
  auto walls = test::box_walls(box);
  const auto init_all = [&](MPI_Comm c) {
    return test::random_packing(c, {{0, 0, 0}, {0.3, 0.05, 0.1}}, 1500, 0.0035, 0.001, 0.0015, 0.0055);
  };

  auto run = [&](MPI_Comm c) {
    DemSystem dem(c, p, MaterialTable({Material{}}), {Material{}}, walls);
    dem.set_particles(init_all(c));
    dem.run(3000);  // settle
    dem.run(2000);  // the compared run
    // The ratio of a region (a footing's mechanism: within 0.03 m of the line along y through
    // x = 0.15, z = 0.05), and of a region holding every particle, which is the global ratio but
    // for the walls' and none of the facets' contacts (there are none here): the same bits.
    const double near = dem.unbalanced_force_ratio_near(0.15, 0.05, 0.03);
    const double all = dem.unbalanced_force_ratio_near(0.15, 0.05, 10.0);
    return std::make_tuple(gather_particles(dem), dem.unbalanced_force_ratio(), dem.kinetic_energy(), near,
                           all);
  };
  const auto par_run = run(PETSC_COMM_WORLD);
  if (world_rank() == 0) {
    const auto ser_run = run(MPI_COMM_SELF);
    const auto &par = std::get<0>(par_run), &ser = std::get<0>(ser_run);
    // The global measures (the one that decides equilibrium, the energy) are reproducible too.
    EXPECT_EQ(std::get<1>(par_run), std::get<1>(ser_run)) << "unbalanced force ratio";
    EXPECT_EQ(std::get<2>(par_run), std::get<2>(ser_run)) << "kinetic energy";
    EXPECT_EQ(std::get<3>(par_run), std::get<3>(ser_run)) << "unbalanced force ratio of a region";
    EXPECT_EQ(std::get<4>(par_run), std::get<1>(par_run)) << "a region holding everything: the global ratio";
    EXPECT_GT(std::get<3>(par_run), 0.0);
    EXPECT_NE(std::get<3>(par_run), std::get<1>(par_run));
    EXPECT_GT(std::get<2>(ser_run), 0.0);
    ASSERT_EQ(par.size(), ser.size());
    double max_dx = 0, max_dv = 0;
    for (std::size_t k = 0; k < ser.size(); ++k) {
      ASSERT_EQ(par[k].id, ser[k].id);
      max_dx = std::max({max_dx, std::fabs(par[k].x - ser[k].x), std::fabs(par[k].y - ser[k].y),
                         std::fabs(par[k].z - ser[k].z)});
      max_dv = std::max({max_dv, std::fabs(par[k].vx - ser[k].vx), std::fabs(par[k].vy - ser[k].vy),
                         std::fabs(par[k].vz - ser[k].vz)});
    }
    EXPECT_EQ(max_dx, 0.0) << "positions differ from the serial run";
    EXPECT_EQ(max_dv, 0.0) << "velocities differ from the serial run";
    // The cloud fell and compacted: it is not a trivially static case.
    double zmax = 0;
    for (const auto &q : ser) zmax = std::max(zmax, q.z);
    EXPECT_LT(zmax, 0.094);  // the cloud filled the box to 0.1 m
  }
  MPI_Barrier(PETSC_COMM_WORLD);
}

// set_freeze_level: the particles wholly below the level keep their place and are still, the
// others fall onto them, and the run is still bitwise that of the serial run (the integrator then
// visits only the particles that move, the neighbour search skips the frozen cells).
TEST(DemMpi, FrozenParticlesStayPutAndTheRestIsBitwiseAtAnyRankCount) {
  const Box box{{0, 0, 0}, {0.3, 0.05, 0.12}};
  DemParams p = params(box);
  auto walls = test::box_walls(box);
  const double level = 0.04;
  const auto init_all = [&](MPI_Comm c) {
    return test::random_packing(c, {{0, 0, 0}, {0.3, 0.05, 0.1}}, 1500, 0.0035, 0.001, 0.0015, 0.0055);
  };
  auto run = [&](MPI_Comm c) {
    DemSystem dem(c, p, MaterialTable({Material{}}), {Material{}}, walls);
    dem.set_particles(init_all(c));
    const std::vector<ParticleRow> before = gather_particles(dem);
    dem.set_freeze_level(level);
    dem.run(3000);
    return std::make_tuple(before, gather_particles(dem), dem.unbalanced_force_ratio());
  };
  const auto par_run = run(PETSC_COMM_WORLD);
  if (world_rank() == 0) {
    const auto ser_run = run(MPI_COMM_SELF);
    const auto &before = std::get<0>(ser_run), &par = std::get<1>(par_run), &ser = std::get<1>(ser_run);
    ASSERT_EQ(before.size(), ser.size());
    ASSERT_EQ(par.size(), ser.size());
    EXPECT_EQ(std::get<2>(par_run), std::get<2>(ser_run)) << "unbalanced force ratio";
    int frozen = 0;
    double fell = 0;
    for (std::size_t k = 0; k < ser.size(); ++k) {
      ASSERT_EQ(par[k].id, ser[k].id);
      EXPECT_EQ(par[k].x, ser[k].x);
      EXPECT_EQ(par[k].y, ser[k].y);
      EXPECT_EQ(par[k].z, ser[k].z);
      EXPECT_EQ(par[k].vz, ser[k].vz);
      if (before[k].z + before[k].r < level) {  // frozen from the first step
        ++frozen;
        EXPECT_EQ(ser[k].x, before[k].x);
        EXPECT_EQ(ser[k].y, before[k].y);
        EXPECT_EQ(ser[k].z, before[k].z);
        EXPECT_EQ(ser[k].vx, 0.0);
        EXPECT_EQ(ser[k].vz, 0.0);
      } else {
        fell = std::max(fell, before[k].z - ser[k].z);
      }
    }
    EXPECT_GT(frozen, 300);                // about a third of the cloud
    EXPECT_GT(fell, 0.01);                 // the others fell onto them
    EXPECT_GT(std::get<2>(ser_run), 0.0);  // still settling: the free particles carry net forces
  }
  MPI_Barrier(PETSC_COMM_WORLD);
}

// -dem_balance_weight time: a rank whose core is three times slower (a work clock running three
// times faster per unit of work) is given about a third of the others' particles, and the results
// are still bitwise those of the serial run.
TEST(DemMpi, TimeWeightedBalanceGivesASlowRankLessWork) {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size < 2) GTEST_SKIP() << "needs two ranks or more";
  const Box box{{0, 0, 0}, {0.3, 0.05, 0.12}};
  DemParams p = params(box);
  p.balance_every = 1;
  p.balance_by_time = true;
  auto walls = test::box_walls(box);
  const auto init_all = [&](MPI_Comm c) {
    return test::random_packing(c, {{0, 0, 0}, {0.3, 0.05, 0.1}}, 1500, 0.0035, 0.001, 0.0015, 0.0055);
  };
  auto run = [&](MPI_Comm c, bool slow_last_rank) {
    DemSystem dem(c, p, MaterialTable({Material{}}), {Material{}}, walls);
    dem.set_particles(init_all(c));
    int r = 0, n = 1;
    MPI_Comm_rank(c, &r);
    MPI_Comm_size(c, &n);
    const double factor = slow_last_rank && r == n - 1 ? 3.0 : 1.0;
    // Seconds of work so far: the factor times the owned particles (as of each call) times the
    // steps since the last call.
    double seconds = 0;
    std::int64_t counted_step = 0;
    dem.set_work_clock([&] {
      seconds += factor * 1e-7 * static_cast<double>(dem.step_count() - counted_step) *
                 static_cast<double>(dem.particles().n_owned);
      counted_step = dem.step_count();
      return seconds;
    });
    dem.run(3000);
    const auto owned = static_cast<std::int64_t>(dem.particles().n_owned);
    EXPECT_GT(dem.rebuild_count(), 5);
    return std::make_pair(gather_particles(dem), owned);
  };
  const auto par = run(PETSC_COMM_WORLD, true);
  std::vector<std::int64_t> owned(size);
  MPI_Allgather(&par.second, 1, MPI_INT64_T, owned.data(), 1, MPI_INT64_T, PETSC_COMM_WORLD);
  double fast = 0;
  for (int k = 0; k + 1 < size; ++k) fast += static_cast<double>(owned[k]) / (size - 1);
  const double ratio = static_cast<double>(owned[size - 1]) / fast;
  if (world_rank() == 0) std::printf("slow rank holds %.3f of a fast rank's particles\n", ratio);
  EXPECT_GT(ratio, 0.2);
  EXPECT_LT(ratio, 0.5);
  if (world_rank() == 0) {
    const auto ser = run(MPI_COMM_SELF, false);
    ASSERT_EQ(par.first.size(), ser.first.size());
    double max_dx = 0;
    for (std::size_t k = 0; k < ser.first.size(); ++k)
      max_dx =
          std::max({max_dx, std::fabs(par.first[k].x - ser.first[k].x),
                    std::fabs(par.first[k].y - ser.first[k].y), std::fabs(par.first[k].z - ser.first[k].z)});
    EXPECT_EQ(max_dx, 0.0) << "positions differ from the serial run";
  }
  MPI_Barrier(PETSC_COMM_WORLD);
}
