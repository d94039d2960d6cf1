// Love-Weber stress (Eq. 14) of a regular packing under a known uniform load: a simple cubic
// lattice of equal spheres, each pair of neighbours overlapping by delta, pressed by six walls
// that each overlap the outer spheres by delta too. Without gravity every contact carries the same
// force F = kn delta and the packing is in static equilibrium from the start, so the stress is the
// wall load over the wall area: sigma_zz = (force on the top wall) / (its area inside the
// container), likewise along x and y. Run at np = 1 and 3: the boxes are the same bits at both.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "dem/box_stress.hpp"
#include "dem/measured_contacts.hpp"
#include "dem_test_util.hpp"

using namespace fedem;

namespace {

constexpr int kNx = 6, kNy = 5, kNz = 8;
constexpr double kR = 0.005, kDelta = 2e-5, kS = 2 * kR - kDelta;  // m; the lattice spacing s

// The lattice's cells are [i s, (i + 1) s] (centre in the middle); the walls sit delta/2 inside
// the outer cell faces, so that they overlap the outer spheres by delta.
Box container() {
  const double h = 0.5 * kDelta;
  return {{h, h, h}, {kNx * kS - h, kNy * kS - h, kNz * kS - h}};
}

std::unique_ptr<DemSystem> lattice_between_walls(MPI_Comm comm) {
  DemParams p;
  p.dt = 1e-6;
  p.gravity = {0, 0, 0};
  p.domain = container();
  p.domain_margin = 0.01;
  Material m;  // the walls' modulus is the particles': every contact has kn = E r
  auto dem = std::make_unique<DemSystem>(comm, p, MaterialTable({m}), std::vector<Material>{m},
                                         test::box_walls(container(), true));
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<ParticleInit> init;
  if (rank == 0)
    for (int i = 0; i < kNx; ++i)
      for (int j = 0; j < kNy; ++j)
        for (int k = 0; k < kNz; ++k) {
          ParticleInit q;
          q.gid = 1 + (static_cast<std::int64_t>(i) * kNy + j) * kNz + k;
          q.r = kR;
          q.x = {(i + 0.5) * kS, (j + 0.5) * kS, (k + 0.5) * kS};
          init.push_back(q);
        }
  dem->set_particles(init);
  dem->run(5);  // static: the forces are balanced from the start
  return dem;
}

std::vector<BoxStress> stresses(DemSystem &dem, const BoxGrid &g) {
  return reduce_box_stress(dem.comm(), g, stress_sums(g, measured_contacts(dem)));
}

}  // namespace

TEST(LoveWeber, SimpleCubicLatticeUnderWallLoad) {
  const auto owner = lattice_between_walls(PETSC_COMM_WORLD);
  DemSystem &dem = *owner;
  const Box c = container();
  const double fz = dem.wall_force(5).z;  // z1, the top wall: pushed up by the particles
  const double fx = dem.wall_force(1).x, fy = dem.wall_force(3).y;
  const double sz = fz / ((c.hi.x - c.lo.x) * (c.hi.y - c.lo.y));
  const double sx = fx / ((c.hi.y - c.lo.y) * (c.hi.z - c.lo.z));
  const double sy = fy / ((c.hi.x - c.lo.x) * (c.hi.z - c.lo.z));
  const double contact_force = Material{}.young * kR * kDelta;  // kn = E r for equal spheres
  ASSERT_NEAR(fz, kNx * kNy * contact_force, 1e-9 * fz);        // the load is what it should be
  ASSERT_GT(sz, 0);

  // The lattice's own cells tiled by boxes: 2 x 1 x 2 whole-cell boxes (3 x 5 x 4 cells each), and
  // 2 x 1 x 3 boxes whose faces cut the vertical contacts anywhere (8/3 cells high).
  const Box cells{{0, 0, 0}, {kNx * kS, kNy * kS, kNz * kS}};
  BoxGrid aligned, cut;
  ASSERT_EQ(make_box_grid(cells, {3 * kS, 5 * kS, 4 * kS}, aligned), "");
  ASSERT_EQ(make_box_grid(cells, {3 * kS, 5 * kS, kNz * kS / 3}, cut), "");
  const auto sa = stresses(dem, aligned), sc = stresses(dem, cut);
  // Each contact force over its cell's face, s^2: what the boxes must give up to round-off (the
  // wall load differs from it by delta over the container's width, 6e-4 here).
  const double cell_stress = contact_force / (kS * kS);
  for (const auto *set : {&sa, &sc})
    for (const BoxStress &b : *set) {
      // The brief's criterion: the wall load within 2 %.
      EXPECT_NEAR(b.sigma[2][2], sz, 0.02 * sz);
      EXPECT_NEAR(b.sigma[2][2], cell_stress, 1e-9 * cell_stress);  // the clipped bars add up exactly
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (i != j) {
            EXPECT_NEAR(b.sigma[i][j], 0.0, 1e-9 * sz);
          }
    }
  // Every box touches walls: their contacts count (bars from the outer centres to the wall contact
  // points, half a cell), without which sigma_xx would lose a sixth and sigma_zz an eighth.
  for (const BoxStress &b : sa) {
    EXPECT_NEAR(b.sigma[0][0], sx, 0.02 * sx);
    EXPECT_NEAR(b.sigma[1][1], sy, 0.02 * sy);
    EXPECT_NEAR(b.sigma[0][0], cell_stress, 1e-9 * cell_stress);
    EXPECT_NEAR(b.sigma[1][1], cell_stress, 1e-9 * cell_stress);
  }

  // The same bits at any rank count: a serial run of the same lattice on rank 0.
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    const auto serial = lattice_between_walls(MPI_COMM_SELF);
    const auto ref = stresses(*serial, cut);
    for (std::size_t b = 0; b < ref.size(); ++b)
      EXPECT_EQ(std::memcmp(ref[b].sigma, sc[b].sigma, sizeof ref[b].sigma), 0) << "box " << b;
  }
}
