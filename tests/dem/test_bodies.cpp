// Rigid bodies (dem/body.hpp, wall.hpp): the faces' geometry against closed forms, a body's
// material used as given (a rough footing is not capped by the particles' friction), prescribed
// motion, the stress servo on a settled bed (the footing's), and particles added and removed in a
// running system.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "dem/dem_system.hpp"
#include "dem/particle_io.hpp"
#include "dem_test_util.hpp"
#include "mpi/reduce.hpp"

using namespace fedem;

namespace {

constexpr double kEps = 1e-15;  // geometry is a few additions and one sqrt: round-off of metres

Wall rectangle(Vec3 c, Vec3 n, Vec3 u, double hu, double hv) {
  Wall w;
  w.shape = FaceShape::rectangle;
  w.point = c;
  w.normal = n;
  w.axis_u = u;
  w.half = {hu, hv, 0};
  return w;
}

Wall cuboid(Vec3 c, Vec3 half) {
  Wall w;
  w.shape = FaceShape::cuboid;
  w.point = c;
  w.half = half;
  return w;
}

void expect_vec(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Grains sliding on a body's face: no damping, no rolling resistance, a fixed step.
DemParams sliding_params(const Box &box, double dt) {
  DemParams p;
  p.dt = dt;
  p.damping = 0;
  p.domain = box;
  p.domain_margin = 0.1;
  p.rolling = false;
  return p;
}

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

}  // namespace

// A one-sided plate: over its face the plane's distance and normal; beyond an edge or a corner the
// distance to that edge or corner; behind it, nothing.
TEST(FaceGeometry, RectangleFaceEdgeCornerAndBehind) {
  // A 0.2 x 0.1 m plate in z = 0 facing +z, axis_u = x (so the other axis is z x x = y).
  const Wall w = rectangle({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.1, 0.05);
  FaceGap g = face_gap(w, {0.03, -0.02, 0.004});
  EXPECT_NEAR(g.distance, 0.004, kEps);
  expect_vec(g.n, {0, 0, -1}, 0);
  g = face_gap(w, {0.1 + 0.003, 0.0, 0.004});  // beyond the x edge: 3-4-5
  EXPECT_NEAR(g.distance, 0.005, kEps);
  expect_vec(g.n, {-0.6, 0, -0.8}, 1e-12);
  g = face_gap(w, {-0.1 - 0.001, 0.05 + 0.002, 0.002});  // beyond a corner
  EXPECT_NEAR(g.distance, 0.003, kEps);
  expect_vec(g.n, {1.0 / 3, -2.0 / 3, -2.0 / 3}, 1e-12);
  EXPECT_TRUE(std::isinf(face_gap(w, {0, 0, -0.001}).distance));
}

// A solid box: beyond one face that face's plane, beyond an edge or corner the closest point, and a
// centre inside is pushed out through the nearest face (the overlap then exceeds the radius).
TEST(FaceGeometry, CuboidFacesEdgesCornersInside) {
  const Wall w = cuboid({1, 2, 3}, {0.1, 0.2, 0.3});
  FaceGap g = face_gap(w, {1.05, 2.1, 3.3 + 0.004});  // above the top face
  EXPECT_NEAR(g.distance, 0.004, 1e-14);
  expect_vec(g.n, {0, 0, -1}, 0);
  g = face_gap(w, {0.9 - 0.003, 2.0, 2.7 - 0.004});  // beyond the x0/z0 edge
  EXPECT_NEAR(g.distance, 0.005, 1e-14);
  expect_vec(g.n, {0.6, 0, 0.8}, 1e-12);
  g = face_gap(w, {1.1 + 0.002, 2.2 + 0.002, 3.3 + 0.001});  // beyond the corner
  EXPECT_NEAR(g.distance, 0.003, 1e-14);
  expect_vec(g.n, {-2.0 / 3, -2.0 / 3, -1.0 / 3}, 1e-12);
  g = face_gap(w, {1.0, 2.19, 3.0});  // inside, 0.01 below the y1 face
  EXPECT_NEAR(g.distance, -0.01, 1e-14);
  expect_vec(g.n, {0, -1, 0}, 0);
}

// A cuboid split at its bottom plane (the footing as a plate): a centre below that plane (under
// the bottom face, beyond its edge, beyond its corner) touches only the base part, any other only
// the rest, each with the whole cuboid's distance; the neighbour list's reach sees both parts.
TEST(FaceGeometry, SplitCuboidPartsTouchOnce) {
  Wall base = cuboid({1, 2, 3}, {0.1, 0.2, 0.3}), rest = base;
  base.part = CuboidPart::base;
  rest.part = CuboidPart::above_base;
  const Wall whole = cuboid({1, 2, 3}, {0.1, 0.2, 0.3});
  const Vec3 below[] = {
      {1.05, 2.1, 2.7 - 0.004}, {0.9 - 0.003, 2.0, 2.7 - 0.004}, {1.1 + 0.002, 2.2 + 0.002, 2.7 - 0.001}};
  const Vec3 above[] = {{0.9 - 0.003, 2.0, 2.7 + 0.004}, {1.05, 2.1, 3.3 + 0.004}, {1.0, 2.19, 3.0}};
  for (const Vec3 &x : below) {
    EXPECT_EQ(face_gap(base, x).distance, face_gap(whole, x).distance);
    EXPECT_TRUE(std::isinf(face_gap(rest, x).distance));
    EXPECT_EQ(face_reach(rest, x).distance, face_gap(whole, x).distance);
  }
  for (const Vec3 &x : above) {
    EXPECT_EQ(face_gap(rest, x).distance, face_gap(whole, x).distance);
    EXPECT_TRUE(std::isinf(face_gap(base, x).distance));
    EXPECT_EQ(face_reach(base, x).distance, face_gap(whole, x).distance);
  }
}

// The footing as a plate (one body of the two parts, each its own material, the servo on the
// base): a grain pressed against the base and moving along it is braked by the base's friction
// 1.0 FN, a grain against the smooth side by nothing; the base's load is the first grain's alone,
// the body's both grains'.
TEST(BodyMaterial, SplitFootingRoughBaseSmoothSides) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Box box{{0, 0, 0}, {1.0, 0.1, 0.5}};
  DemParams p = sliding_params(box, 1e-6);
  p.gravity = {0, 0, 0};
  Material sand, wall = sand;
  wall.friction = 0;
  DemSystem dem(comm, p, MaterialTable({sand}), {wall}, test::box_walls(box));
  const double r = 0.005, dn = 1e-4;
  // The footing: x in [0.4, 0.6], z in [0.2, 0.3], across the width.
  Wall face = cuboid({0.5, 0.05, 0.25}, {0.1, 0.05, 0.05}), base = face, sides = face;
  base.part = CuboidPart::base;
  sides.part = CuboidPart::above_base;
  Material rough = sand, smooth = sand;
  rough.friction = 1.0;
  smooth.friction = 0;
  std::vector<ParticleInit> two(2);
  two[0].gid = 1, two[0].r = r, two[0].x = {0.5, 0.05, 0.2 - r + dn},
  two[0].v = {10, 0, 0};  // under the base
  two[1].gid = 2, two[1].r = r, two[1].x = {0.6 + r - dn, 0.05, 0.25}, two[1].v = {0, 0, 10};  // beside it
  if (rank_of(comm) != 0) two.clear();
  const int k = dem.add_body("footing", {base, sides}, {rough, smooth}, face.point, {0});
  dem.set_particles(two);
  dem.run(60);  // the springs reach the Coulomb cap within about 40 steps
  const BodyLoad on_base = dem.body_load(k, true), on_all = dem.body_load(k);
  const double fn = normal_stiffness(rough.young, r, rough.young, r) * dn;
  std::printf("split footing: base load (%.6g, %.6g, %.6g) N, body (%.6g, %.6g, %.6g) N, kn dn = %.6g N\n",
              on_base.force.x, on_base.force.y, on_base.force.z, on_all.force.x, on_all.force.y,
              on_all.force.z, fn);
  // The base: pushed up by about kn dn (the grain moves off a little), dragged along +x by 1.0 of it.
  EXPECT_NEAR(on_base.force.z, fn, 0.3 * fn);
  EXPECT_NEAR(on_base.force.x / on_base.force.z, 1.0, 1e-9);
  EXPECT_EQ(on_base.contacts, 1);
  // The side: pushed along -x, no drag along z (smooth).
  EXPECT_EQ(on_all.contacts, 2);
  EXPECT_NEAR(on_all.force.x - on_base.force.x, -fn, 0.3 * fn);
  EXPECT_EQ(on_all.force.z, on_base.force.z);
}

// A body states its contacts' friction: a sphere sliding on a floor of friction 1.0 is braked by
// exactly |FT| = 1.0 FN, not by the particles' 0.68 (the old min rule): while it slides (until
// 2 v0 / (7 mu g), when it starts to roll) it decelerates at mu g = 1.0 g.
TEST(BodyMaterial, FloorFrictionIsUsedAsGiven) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Box box{{0, 0, 0}, {1.0, 0.1, 0.1}};
  const DemParams p = sliding_params(box, 2e-6);
  Material particle;  // Table 1: friction 0.68
  Material floor = particle;
  floor.friction = 1.0;
  std::vector<Wall> walls = test::box_walls(box);  // only the floor (walls[4]) is touched
  DemSystem dem(comm, p, MaterialTable({particle}), {floor}, walls);
  const double r = 0.005, v0 = 0.5, g = 9.81;
  std::vector<ParticleInit> one(1);
  one[0].gid = 1, one[0].r = r;
  const double kn = normal_stiffness(floor.young, r, floor.young, r);
  const double m = sphere_mass(r, particle.density);
  one[0].x = {0.2, 0.05, r - m * g / kn};  // at its static overlap: no bounce
  one[0].v = {v0, 0, 0};
  if (rank_of(comm) != 0) one.clear();
  dem.set_particles(one);
  const double t_slide = 2 * v0 / (7 * 1.0 * g);  // 7.3 ms
  const auto steps = static_cast<std::int64_t>(0.5 * t_slide / p.dt);
  double max_ratio = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    dem.step();
    const Vec3 f = dem.wall_force(4);  // on the floor
    max_ratio = std::max(max_ratio, std::hypot(f.x, f.y) / -f.z);
  }
  double v = 0;
  if (rank_of(comm) == 0) v = dem.particles().v[0].x;
  MPI_Bcast(&v, 1, MPI_DOUBLE, 0, comm);
  const double mu = (v0 - v) / (g * dem.time());
  std::printf("sliding on a floor of friction 1.0: max |FT|/FN = %.12f, deceleration / g = %.6f\n", max_ratio,
              mu);
  // The Coulomb cap holds to round-off. The deceleration: the spring reaches the cap within the
  // first step (kt v0 dt > mu FN), so mu g from the start but for that step (1/steps = 5e-4).
  EXPECT_NEAR(max_ratio, 1.0, 1e-9);
  EXPECT_NEAR(mu, 1.0, 1e-3);
}

// Prescribed motion: x(t) = x0 + v t + A sin(2 pi f t) from where the law was set, the faces moved
// with it and their contact velocity the step's displacement over dt.
TEST(BodyMotion, PrescribedDisplacementFollowsTheLaw) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Box box{{0, 0, 0}, {0.1, 0.1, 0.1}};
  DemParams p;
  p.dt = 1e-4;
  p.domain = box;
  p.gravity = {0, 0, 0};
  DemSystem dem(comm, p, MaterialTable({Material{}}), {Material{}}, test::box_walls(box));
  std::vector<ParticleInit> one(1);
  one[0].gid = 1, one[0].r = 0.005, one[0].x = {0.05, 0.05, 0.05};
  if (rank_of(comm) != 0) one.clear();
  dem.set_particles(one);
  dem.run(7);
  BodyMotion m;
  m.kind = MotionKind::prescribed;
  m.velocity = {0, 0.01, 0};
  m.amplitude = {0.002, 0, 0};
  m.frequency = 20;
  const double t0 = dem.time();
  dem.set_body_motion(0, m);
  dem.run(123);
  // The displacement is the law's at the start of the last step (the faces are placed before the
  // forces), its velocity the law's chord over that step.
  const double t = dem.time() - p.dt, tau = t - t0, w = 2 * 3.14159265358979323846 * m.frequency;
  const Body &b = dem.body(0);
  EXPECT_NEAR(b.displacement.x, 0.002 * std::sin(w * tau), 1e-15);
  EXPECT_NEAR(b.displacement.y, 0.01 * tau, 1e-15);
  EXPECT_NEAR(b.velocity.x, 0.002 * (std::sin(w * (tau + p.dt)) - std::sin(w * tau)) / p.dt, 1e-12);
  const Wall &x0 = dem.walls()[0];
  EXPECT_EQ(x0.point.x, b.displacement.x);  // the x0 wall was at x = 0
  EXPECT_EQ(x0.velocity.y, b.velocity.y);
}

namespace {

// A settled bed under a rigid strip footing driven by the servo to `target` (Pa); returns the
// footing's pressure at the last `checks` checks, 500 steps apart, and its displacement (bits).
struct ServoRun {
  std::vector<double> pressure;
  Vec3 displacement;
  double stiffness = 0;
};

ServoRun servo_on_bed(MPI_Comm comm, double target, int checks) {
  const Box box{{0, 0, 0}, {0.15, 0.3, 0.3}};
  DemParams p;
  p.dt = 2e-5;
  p.domain = box;
  p.domain_margin = 0.05;
  Material sand;
  Material wall = sand;
  wall.friction = 0;
  DemSystem dem(comm, p, MaterialTable({sand}), {wall}, test::box_walls(box));
  dem.set_particles(read_particles_text(comm, FEDEM_TEST_DATA "/bed_4k.txt"));
  dem.run(2000);  // the bed was packed elsewhere: let it find its rest here
  // The footing: 50 mm x the full width, on the highest particle top under it.
  const double b = 0.05, cx = 0.075;
  const ParticleStore &ps = dem.particles();
  double top = 0;
  for (std::size_t i = 0; i < ps.n_owned; ++i)
    if (std::fabs(ps.x[i].x - cx) < 0.5 * b + ps.r[i]) top = std::max(top, ps.x[i].z + ps.r[i]);
  top = global_max(comm, top);
  Wall face;
  face.shape = FaceShape::cuboid;
  face.point = {cx, 0.15, top + 0.01};
  face.half = {0.5 * b, 0.15, 0.01};
  Material rough = sand;
  rough.friction = 1.0;
  const int k = dem.add_body("footing", {face}, rough, face.point);
  BodyMotion servo;
  servo.kind = MotionKind::servo;
  servo.axis = {0, 0, -1};
  servo.target = target;
  servo.area = b * 0.3;
  servo.gain = 0.5;
  servo.max_step = 0.02 * p.dt;  // 2 cm/s at most
  dem.set_body_motion(k, servo);
  dem.run(12000);
  ServoRun out;
  for (int c = 0; c < checks; ++c) {
    dem.run(300);
    const BodyLoad l = dem.body_load(k);
    out.pressure.push_back(dem.body(k).servo_pressure(l));
    out.stiffness = l.stiffness;
  }
  out.displacement = dem.body(k).displacement;
  return out;
}

}  // namespace

// The footing's servo on a settled bed holds 20 kPa within 1 % at every check once seated (the
// tolerance asked of it: the grains' rattle moves the contact forces by a fraction of a percent),
// and follows the same path bit for bit at any rank count (its load is an exact sum).
TEST(BodyServo, HoldsTheTargetPressureOnASettledBed) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const double target = 20e3;
  const ServoRun run = servo_on_bed(comm, target, 10);
  double worst = 0;
  for (double s : run.pressure) worst = std::max(worst, std::fabs(s / target - 1));
  if (rank_of(comm) == 0)
    std::printf("servo at 20 kPa: worst |sigma/target - 1| over 10 checks = %.2e, footing down %.4f mm\n",
                worst, -1e3 * run.displacement.z);
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(run.stiffness, 0);
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size > 1) {
    Vec3 serial{};
    int ok = 1;
    if (rank_of(comm) == 0) {
      const ServoRun one = servo_on_bed(MPI_COMM_SELF, target, 10);
      serial = one.displacement;
      ok = std::memcmp(&serial, &run.displacement, sizeof serial) == 0 && one.pressure == run.pressure;
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
    EXPECT_TRUE(ok) << "the servo's path differs from the serial run's";
  }
}

// Particles added to and removed from a running system: the count follows, the removed ones are
// exactly those the predicate names, and the others keep their state bit for bit.
TEST(Particles, AddedAndRemovedWhileRunning) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const Box box{{0, 0, 0}, {0.2, 0.1, 0.2}};
  DemParams p;
  p.dt = 2e-5;
  p.domain = box;
  p.domain_margin = 0.05;
  DemSystem dem(comm, p, MaterialTable({Material{}}), {Material{}}, test::box_walls(box));
  dem.set_particles(test::lattice(comm, {{0, 0, 0}, {0.2, 0.1, 0.06}}, 0.012, 0.004, 0.005, 0.01, 7));
  dem.run(300);
  const std::int64_t n0 = dem.counts().particles;
  std::vector<ParticleInit> more;
  if (rank_of(comm) == 0)
    for (int k = 0; k < 20; ++k) {
      ParticleInit q;
      q.gid = 100000 + k;
      q.r = 0.006;
      q.x = {0.01 + 0.009 * k, 0.05, 0.15};
      more.push_back(q);
    }
  dem.add_particles(more);
  EXPECT_EQ(dem.counts().particles, n0 + 20);
  dem.run(200);
  DemState before;
  dem.export_state(before);
  auto high = [](std::int64_t, Vec3 x, double r) { return x.z + r > 0.1; };
  std::int64_t expected = 0;
  for (std::size_t i = 0; i < before.size(); ++i) expected += high(before.id[i], before.x[i], before.r[i]);
  expected = global_sum(comm, expected);
  const std::int64_t removed = dem.remove_particles(high);
  EXPECT_EQ(removed, expected);
  EXPECT_EQ(removed, 20);  // the added ones, still falling above the bed
  EXPECT_EQ(dem.counts().particles, n0);
  DemState after;
  dem.export_state(after);
  // Every particle kept is unchanged to the bit (ids are unique: match by id).
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t i = 0; i < before.size(); ++i) at[before.id[i]] = i;
  int same = 1;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const std::size_t j = at.at(after.id[i]);
    same &= std::memcmp(&after.x[i], &before.x[j], sizeof(Vec3)) == 0 &&
            std::memcmp(&after.v[i], &before.v[j], sizeof(Vec3)) == 0 && !high(0, after.x[i], after.r[i]);
  }
  EXPECT_EQ(global_min(comm, static_cast<double>(same)), 1.0);
}
