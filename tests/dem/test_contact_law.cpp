// Analytic checks of the DEM contact laws, damping and integrator (docs/model.md section 1).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstdio>

#include "dem/contact_law.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_io.hpp"
#include "dem_test_util.hpp"

using namespace fedem;

namespace {

constexpr double kPi = 3.14159265358979323846;

DemParams quiet_params(Box box, double dt) {
  DemParams p;
  p.dt = dt;
  p.damping = 0.0;
  p.gravity = {0, 0, 0};
  p.domain = box;
  p.domain_margin = 0.1;
  return p;
}

Material sand() {
  return Material{};
}  // Table 1 defaults

}  // namespace

// Two equal spheres meet head-on without damping: the contact lasts pi*sqrt(m*/KN) and they
// leave with the impact speed.
TEST(ContactLaw, HeadOnCollisionMatchesSpringPeriod) {
  const Box box{{0, 0, 0}, {0.3, 0.1, 0.1}};
  const double r = 0.005, v0 = 0.5, dt = 1e-7;
  DemSystem dem(PETSC_COMM_WORLD, quiet_params(box, dt), MaterialTable({sand()}), {sand()}, {});
  std::vector<ParticleInit> p(2);
  p[0].gid = 1, p[0].r = r, p[0].x = {0.1, 0.05, 0.05}, p[0].v = {v0, 0, 0};
  p[1].gid = 2, p[1].r = r, p[1].x = {0.1 + 2 * r + 1e-5, 0.05, 0.05}, p[1].v = {-v0, 0, 0};
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) p.clear();
  dem.set_particles(p);
  const double m = sphere_mass(r, sand().density);
  const double kn = normal_stiffness(sand().young, r, sand().young, r);
  const double tc = kPi * std::sqrt(0.5 * m / kn);
  long long in_contact = 0;
  for (int k = 0; k < 6000; ++k) {
    dem.step();
    if (dem.counts().contacts > 0) ++in_contact;
  }
  const double measured = in_contact * dt;
  std::printf("head-on: contact time %.6e s, analytic pi*sqrt(m*/KN) = %.6e s (%.2e relative, dt = %.0e s)\n",
              measured, tc, std::fabs(measured / tc - 1), dt);
  EXPECT_NEAR(measured, tc, 3 * dt) << "contact time " << measured << " s, analytic " << tc << " s";
  // Each sphere leaves with the impact speed (elastic, undamped).
  const Vec3 pm = dem.total_momentum();
  EXPECT_NEAR(pm.x, 0.0, 1e-12);
  const double ke = dem.kinetic_energy();
  const double v_after = std::sqrt(ke / m);
  std::printf("head-on: rebound speed / impact speed = %.8f\n", v_after / v0);
  // Leapfrog keeps the energy of a linear spring up to O((omega dt)^2), omega = sqrt(KN/m*) (here
  // 1.65e4 1/s, (omega dt)^2 = 2.7e-6): the spring switches on and off at whole steps, within dt
  // of the true contact, and the energy of the missed or extra stretch is of that order.
  // Measured 3.2e-7.
  const double omega_dt = std::sqrt(kn / (0.5 * m)) * dt;
  EXPECT_NEAR(v_after / v0, 1.0, omega_dt * omega_dt) << "rebound speed " << v_after;
}

// Tangential spring: |FT| = KT * accumulated slip while it sticks, then exactly FN*tan(phi).
TEST(ContactLaw, TangentialStickThenSlipAtCoulombLimit) {
  const Material m = sand();
  const PairMaterial pm = mix(m, m);
  const double ra = 0.005, rb = 0.004, dn = 1e-5, vt = 0.1, dt = 1e-6;
  const Vec3 xa{0, 0, 0}, xb{0, 0, ra + rb - dn};
  const double kn = normal_stiffness(m.young, ra, m.young, rb), kt = m.kt_kn * kn;
  const double fn = kn * dn, limit = m.friction * fn;
  ContactHistory h;
  PairForce out;
  bool slipped = false;
  for (int k = 1; k <= 400; ++k) {
    ASSERT_TRUE(sphere_sphere(pm, kn, xa, xb, {}, {vt, 0, 0}, {}, {}, ra, rb, dt, h, out));
    EXPECT_NEAR(out.fn, fn, 1e-12 * fn);
    const double elastic = kt * vt * dt * k;
    const double ft = norm(out.force_on_b - out.fn * Vec3{0, 0, 1});
    if (elastic < limit) {
      EXPECT_NEAR(ft, elastic, 1e-9 * limit) << "stick phase, step " << k;
    } else {
      slipped = true;
      EXPECT_NEAR(ft, limit, 1e-12 * limit) << "slip phase, step " << k;
    }
    EXPECT_LT(out.force_on_b.x, 0.0);  // opposes B's sliding
  }
  EXPECT_TRUE(slipped);
}

// Rolling moment: elastic Kr*theta, capped at eta*FN*(rA+rB)/2, elastic unloading after the cap.
TEST(ContactLaw, RollingMomentCapAndElasticUnloading) {
  const Material m = sand();
  const double ra = 0.005, rb = 0.006, dt = 1e-6, omega = 50.0;
  const Vec3 n{0, 0, 1};
  const double kn = normal_stiffness(m.young, ra, m.young, rb), kt = m.kt_kn * kn;
  const double fn = kn * 2e-5;
  const double rmean = 0.5 * (ra + rb);
  const double kr = m.rolling_beta * rmean * rmean * kt, mlim = m.rolling_eta * fn * rmean;
  Vec3 theta;
  int k = 0;
  bool capped = false;
  for (; k < 200000 && !capped; ++k) {
    const Vec3 mr =
        rolling_moment(n, {}, {0, omega, 0}, ra, rb, fn, kt, m.rolling_beta, m.rolling_eta, dt, theta);
    const double elastic = kr * omega * dt * (k + 1);
    if (elastic < mlim) {
      ASSERT_NEAR(norm(mr), elastic, 1e-9 * mlim);
      ASSERT_LT(mr.y, 0.0);  // resists B rolling about +y
    } else {
      EXPECT_NEAR(norm(mr), mlim, 1e-12 * mlim);
      capped = true;
    }
  }
  ASSERT_TRUE(capped);
  for (int j = 0; j < 10; ++j)  // keep rolling: stays at the cap
    EXPECT_NEAR(
        norm(rolling_moment(n, {}, {0, omega, 0}, ra, rb, fn, kt, m.rolling_beta, m.rolling_eta, dt, theta)),
        mlim, 1e-12 * mlim);
  for (int j = 1; j <= 10; ++j) {  // reverse: the moment falls elastically at once
    const Vec3 mr =
        rolling_moment(n, {}, {0, -omega, 0}, ra, rb, fn, kt, m.rolling_beta, m.rolling_eta, dt, theta);
    EXPECT_NEAR(norm(mr), mlim - kr * omega * dt * j, 1e-9 * mlim);
  }
  // The twist part of a relative rotation (along n) is not rolling.
  Vec3 t2;
  EXPECT_EQ(norm(rolling_moment(n, {}, {0, 0, omega}, ra, rb, fn, kt, m.rolling_beta, m.rolling_eta, dt, t2)),
            0.0);
}

// Cundall local damping scales the net force by (1 - lambda) when it drives the motion and by
// (1 + lambda) when it opposes it: free fall and a throw upwards, exactly.
TEST(Damping, LocalDampingScalesNetForceAsSpecified) {
  const Box box{{0, 0, 0}, {0.2, 0.2, 10}};
  const double dt = 1e-4, lambda = 0.2, g = 9.81;
  for (double v0 : {0.0, 1.0}) {
    DemParams p = quiet_params(box, dt);
    p.gravity = {0, 0, -g};
    p.damping = lambda;
    DemSystem dem(PETSC_COMM_WORLD, p, MaterialTable({sand()}), {sand()}, {});
    std::vector<ParticleInit> one(1);
    one[0].gid = 7, one[0].r = 0.005, one[0].x = {0.1, 0.1, 5.0}, one[0].v = {0, 0, v0};
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank != 0) one.clear();
    dem.set_particles(one);
    double v = v0;
    for (int k = 0; k < 300; ++k) {
      dem.step();
      const double factor = v == 0 ? 1.0 : (v < 0 ? 1.0 - lambda : 1.0 + lambda);
      v += -g * factor * dt;
      const double m = sphere_mass(0.005, sand().density);
      EXPECT_NEAR(dem.kinetic_energy(), 0.5 * m * v * v, 1e-12 * (1 + 0.5 * m * v * v)) << "step " << k;
    }
    // v0 = 0: after 300 steps -g*dt*(1 + 299*(1-lambda)).
    if (v0 == 0.0) {
      EXPECT_NEAR(v, -g * dt * (1 + 299 * (1 - lambda)), 1e-12);
    }
  }
}

// A sphere settles on the floor: overlap m*g/KN (KN = E r against a wall of the same modulus) and
// the floor carries its weight.
TEST(Walls, SphereRestsOnFloorWithStaticOverlap) {
  const Box box{{0, 0, 0}, {0.1, 0.1, 0.1}};
  const double r = 0.005;
  DemParams p = quiet_params(box, 2e-6);
  p.gravity = {0, 0, -9.81};
  p.damping = 0.3;
  auto walls = test::box_walls(box);
  DemSystem dem(PETSC_COMM_WORLD, p, MaterialTable({sand()}), {sand()}, walls);
  std::vector<ParticleInit> one(1);
  one[0].gid = 1, one[0].r = r, one[0].x = {0.05, 0.05, r + 1e-4};
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) one.clear();
  dem.set_particles(one);
  dem.run(60000);
  const double m = sphere_mass(r, sand().density);
  const double kn = normal_stiffness(sand().young, r, sand().young, r);
  const Vec3 floor = dem.wall_force(4);
  std::printf("sphere on floor: floor force / weight - 1 = %.2e\n", -floor.z / (m * 9.81) - 1);
  EXPECT_NEAR(-floor.z / (m * 9.81), 1.0, 1e-6) << "floor force " << floor.z;
  if (rank == 0) {
    const double overlap = r - dem.particles().x[0].z;
    EXPECT_NEAR(overlap / (m * 9.81 / kn), 1.0, 1e-6);
  }
}

// A column of spheres settles until the floor carries the total weight (to 1e-6 relative).
TEST(Walls, ColumnSettlesUntilFloorCarriesWeight) {
  const Box box{{0, 0, 0}, {0.05, 0.05, 0.5}};
  DemParams p = quiet_params(box, 1e-5);
  p.gravity = {0, 0, -9.81};
  p.damping = 0.2;
  DemSystem dem(PETSC_COMM_WORLD, p, MaterialTable({sand()}), {sand()}, test::box_walls(box));
  std::vector<ParticleInit> col;
  double z = 0, weight = 0;
  for (int k = 0; k < 10; ++k) {
    ParticleInit q;
    q.gid = k + 1;
    q.r = 0.004 + 0.0002 * ((k * 7) % 10);
    z += q.r + 2e-4;
    q.x = {0.025, 0.025, z};
    z += q.r;
    weight += sphere_mass(q.r, sand().density) * 9.81;
    col.push_back(q);
  }
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) col.clear();
  dem.set_particles(col);
  // Settled: the floor force stays within 1e-7 of the weight over two consecutive checks.
  double carried = 0;
  int settled = 0;
  for (int block = 0; block < 200 && settled < 2; ++block) {
    dem.run(1000);
    carried = -dem.wall_force(4).z;
    settled = std::fabs(carried / weight - 1.0) < 1e-7 ? settled + 1 : 0;
  }
  std::printf("column of 10: after %lld steps floor force / total weight - 1 = %.2e\n",
              static_cast<long long>(dem.step_count()), carried / weight - 1);
  EXPECT_GT(dem.step_count(), 500);
  EXPECT_NEAR(carried / weight, 1.0, 1e-6)
      << "after " << dem.step_count() << " steps the floor carries " << carried << " N of " << weight << " N";
  EXPECT_LT(dem.unbalanced_force_ratio(), 1e-5);
}

// Contact histories survive neighbour rebuilds: an oblique frictional collision, whose outcome
// (the spins it leaves) depends on the tangential and rolling history built up during the
// contact, ends bit for bit the same whether or not the neighbour lists are rebuilt at every step
// of the contact. A lost or zeroed history would change it.
TEST(History, ContactHistorySurvivesRebuilds) {
  const Box box{{0, 0, 0}, {0.3, 0.1, 0.1}};
  const double r = 0.005;
  auto run = [&](bool rebuild_every_step) {
    DemSystem dem(PETSC_COMM_WORLD, quiet_params(box, 2e-7), MaterialTable({sand()}), {sand()}, {});
    std::vector<ParticleInit> two(2);
    two[0].gid = 1, two[0].r = r, two[0].x = {0.1, 0.05, 0.05}, two[0].v = {1.0, 0, 0};
    two[1].gid = 2, two[1].r = r, two[1].x = {0.1 + 1.8 * r, 0.05 + 0.9 * r, 0.05}, two[1].v = {-1.0, 0, 0};
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank != 0) two.clear();
    dem.set_particles(two);
    for (int k = 0; k < 3000; ++k) {
      if (rebuild_every_step) dem.force_rebuild();
      dem.step();
    }
    EXPECT_EQ(dem.counts().contacts, 0);  // they have separated
    std::vector<double> spin_z;
    const ParticleStore &ps = dem.particles();
    for (std::size_t i = 0; i < ps.n_owned; ++i) spin_z.push_back(ps.w[i].z);
    return std::make_pair(gather_particles(dem), spin_z);
  };
  const auto plain = run(false), rebuilt = run(true);
  ASSERT_EQ(plain.first.size(), rebuilt.first.size());
  for (std::size_t k = 0; k < plain.first.size(); ++k) {
    EXPECT_EQ(plain.first[k].x, rebuilt.first[k].x);
    EXPECT_EQ(plain.first[k].y, rebuilt.first[k].y);
    EXPECT_EQ(plain.first[k].vx, rebuilt.first[k].vx);
    EXPECT_EQ(plain.first[k].vy, rebuilt.first[k].vy);
  }
  ASSERT_EQ(plain.second.size(), rebuilt.second.size());
  for (std::size_t k = 0; k < plain.second.size(); ++k) {
    std::printf("oblique collision: particle spin %.9e rad/s (rebuilt every step: %.9e)\n", plain.second[k],
                rebuilt.second[k]);
    EXPECT_EQ(plain.second[k], rebuilt.second[k]);
    EXPECT_GT(std::fabs(plain.second[k]), 1.0);  // friction acted during the contact
  }
}

// The rotation field (ParticleStore::rot, the spin integrated since the displacement reference):
// a sphere launched along the floor slides, then rolls without slipping at 5/7 of its launch
// speed (no rolling resistance), so once it rolls the angle it turns about y is the distance it
// travels over its radius. The reference reset zeroes it.
TEST(Rotation, RollingSphereTurnsByDistanceOverRadius) {
  const Box box{{0, 0, 0}, {0.3, 0.1, 0.1}};
  const double r = 0.005, v0 = 0.1, dt = 2e-6;
  DemParams p = quiet_params(box, dt);
  p.gravity = {0, 0, -9.81};
  Material m = sand();
  m.rolling_beta = 0;
  DemSystem dem(PETSC_COMM_WORLD, p, MaterialTable({m}), {m}, test::box_walls(box));
  std::vector<ParticleInit> one(1);
  const double m_s = sphere_mass(r, m.density);
  const double kn = normal_stiffness(m.young, r, m.young, r);
  one[0].gid = 1, one[0].r = r, one[0].x = {0.05, 0.05, r - m_s * 9.81 / kn}, one[0].v = {v0, 0, 0};
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) one.clear();
  dem.set_particles(one);
  // Sliding lasts 2 v0 / (7 mu g) = 3.0 ms (mu = 0.68): after 10 ms it rolls.
  dem.run(5000);
  dem.reset_reference_positions();
  // The one sphere's values, wherever it is owned, on every rank (one owner: a sum is a copy).
  auto owned = [&dem](auto get) {
    const ParticleStore &ps = dem.particles();
    double a = ps.n_owned == 1 ? get(ps) : 0.0, b = 0;
    MPI_Allreduce(&a, &b, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return b;
  };
  const double rot0 = owned([](const ParticleStore &ps) { return norm(ps.rot[0]); });
  dem.run(20000);
  const double dx = owned([](const ParticleStore &ps) { return ps.x[0].x - ps.x_ref[0].x; });
  const double turned = owned([](const ParticleStore &ps) { return ps.rot[0].y; });
  const double v = owned([](const ParticleStore &ps) { return ps.v[0].x; });
  std::printf("rolling sphere: travelled %.6e m, r * rotation %.6e m (%.2e relative), speed / v0 %.4f\n", dx,
              r * turned, std::fabs(r * turned / dx - 1), v / v0);
  EXPECT_EQ(rot0, 0.0);
  EXPECT_NEAR(v / v0, 5.0 / 7.0, 5e-3);
  EXPECT_GT(dx, 2e-3);
  // Rolling along +x turns it about +y.
  EXPECT_NEAR(r * turned / dx, 1.0, 2e-3);
}
