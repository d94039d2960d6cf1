// The measurement kernels against answers known in closed form: the fabric tensor of a known set
// of branch vectors, exact sphere-box volumes (halves, quarters, eighths, caps, quadrature
// references), the porosity 1 - pi/6 of a simple cubic packing, and the clipping of branch
// segments by the stress boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/box_porosity.hpp"
#include "dem/box_stress.hpp"
#include "dem/fabric.hpp"
#include "dem/sphere_box_volume.hpp"

using namespace fedem;

namespace {

const double kPi = 3.14159265358979323846;

// A contact of unit length along `n` (not necessarily normalised) with its contact point at `p`.
PairContact contact_at(Vec3 p, Vec3 n) {
  const Vec3 u = (1.0 / norm(n)) * n;
  PairContact c;
  c.ra = c.rb = 0.5;
  c.xa = p - 0.5 * u;
  c.xb = p + 0.5 * u;
  return c;
}

}  // namespace

// Eight contacts: 3 along x (one of them pointing -x), 1 along y, 2 at 30 degrees in the xy plane,
// 2 along z (one pointing -z). Sum n n^T / 8 = [[9/16, sqrt(3)/16, 0], [sqrt(3)/16, 3/16, 0],
// [0, 0, 1/4]]: principal values 3/8 +- sqrt(3)/8 and 1/4, the major axis at 15 degrees from x.
TEST(Fabric, KnownBranchVectors) {
  const Box region{{0, 0, 0}, {1, 1, 1}};
  const double c30 = std::sqrt(3.0) / 2;
  std::vector<PairContact> cs = {
      contact_at({0.5, 0.5, 0.5}, {1, 0, 0}),     contact_at({0.1, 0.2, 0.3}, {1, 0, 0}),
      contact_at({0.9, 0.2, 0.3}, {-1, 0, 0}),    contact_at({0.5, 0.5, 0.5}, {0, 1, 0}),
      contact_at({0.3, 0.3, 0.3}, {c30, 0.5, 0}), contact_at({0.7, 0.3, 0.3}, {c30, 0.5, 0}),
      contact_at({0.5, 0.1, 0.9}, {0, 0, 1}),     contact_at({0.0, 0.0, 0.0}, {0, 0, -1})};
  // Outside the region (by their contact point): beyond it, and on its upper faces (half-open).
  cs.push_back(contact_at({1.5, 0.5, 0.5}, {0, 1, 1}));
  cs.push_back(contact_at({1.0, 0.5, 0.5}, {0, 1, 1}));
  cs.push_back(contact_at({0.5, 0.5, 1.0}, {0, 1, 1}));
  const Fabric f = fabric_from_sums(fabric_sums(cs, region, 5));
  ASSERT_EQ(f.contacts, 8);
  // Round-off: a few ulps of the normals' products (the sums themselves are exact).
  const double tol = 1e-15;
  EXPECT_NEAR(f.phi[0][0], 9.0 / 16, tol);
  EXPECT_NEAR(f.phi[1][1], 3.0 / 16, tol);
  EXPECT_NEAR(f.phi[2][2], 0.25, tol);
  EXPECT_NEAR(f.phi[0][1], std::sqrt(3.0) / 16, tol);
  EXPECT_NEAR(f.phi[1][0], std::sqrt(3.0) / 16, tol);
  EXPECT_NEAR(f.phi[0][2], 0.0, tol);
  EXPECT_NEAR(f.phi[1][2], 0.0, tol);
  EXPECT_NEAR(f.phi[0][0] + f.phi[1][1] + f.phi[2][2], 1.0, tol);
  EXPECT_NEAR(f.eigenvalues[0], 0.375 + std::sqrt(3.0) / 8, 1e-14);
  EXPECT_NEAR(f.eigenvalues[1], 0.25, 1e-14);
  EXPECT_NEAR(f.eigenvalues[2], 0.375 - std::sqrt(3.0) / 8, 1e-14);
  const double a = 15.0 * kPi / 180;
  EXPECT_NEAR(f.eigenvectors[0].x, std::cos(a), 1e-12);
  EXPECT_NEAR(f.eigenvectors[0].y, std::sin(a), 1e-12);
  EXPECT_NEAR(f.eigenvectors[0].z, 0.0, 1e-12);
  EXPECT_NEAR(std::fabs(f.eigenvectors[1].z), 1.0, 1e-12);
  // Roses, 5 bins of 36 degrees. xz: the x contacts and the 30-degree ones project on 0 deg, the z
  // ones on 90 deg, the y one not at all. yz: y and 30-degree ones on 0, z on 90, x none. xy: x and
  // 30-degree ones in [0, 36), y on 90.
  const std::vector<std::int64_t> xz{5, 0, 2, 0, 0}, yz{3, 0, 2, 0, 0}, xy{5, 0, 1, 0, 0};
  for (int b = 0; b < 5; ++b) {
    EXPECT_EQ(f.rose[kRoseXZ * 5 + b], xz[b]) << "xz bin " << b;
    EXPECT_EQ(f.rose[kRoseYZ * 5 + b], yz[b]) << "yz bin " << b;
    EXPECT_EQ(f.rose[kRoseXY * 5 + b], xy[b]) << "xy bin " << b;
  }
}

// An isotropic set: the 3 axes (sum n n^T = I) and 4 body diagonals of a cube (sum 4/3 I) give
// Phi = I/3 to round-off.
TEST(Fabric, IsotropicSet) {
  FabricSums s;
  s.bins = 18;
  s.rose.assign(3 * 18, 0);
  const double q = 1 / std::sqrt(3.0);
  for (Vec3 n : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) add_normal(n, s);
  for (Vec3 n : {Vec3{q, q, q}, Vec3{q, -q, q}, Vec3{-q, q, q}, Vec3{q, q, -q}}) add_normal(n, s);
  const Fabric f = fabric_from_sums(s);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(f.phi[i][j], i == j ? 1.0 / 3 : 0.0, 1e-15);
  for (double e : f.eigenvalues) EXPECT_NEAR(e, 1.0 / 3, 1e-14);
}

TEST(SphereBoxVolume, WholeHalvesQuartersEighths) {
  const Vec3 c{0.31, -0.12, 0.07};
  const double r = 0.0051, v = sphere_volume(r), big = 1.0;
  // Relative round-off of a handful of asin/atan evaluations.
  const double tol = 1e-14 * v;
  EXPECT_EQ(sphere_box_volume(c, r, {{-big, -big, -big}, {big, big, big}}), v);
  EXPECT_EQ(sphere_box_volume(c, r, {{c.x + r, -big, -big}, {big, big, big}}), 0.0);  // touching from outside
  EXPECT_NEAR(sphere_box_volume(c, r, {{c.x, -big, -big}, {big, big, big}}), v / 2, tol);
  EXPECT_NEAR(sphere_box_volume(c, r, {{-big, -big, -big}, {big, c.y, big}}), v / 2, tol);
  EXPECT_NEAR(sphere_box_volume(c, r, {{-big, -big, c.z}, {big, big, big}}), v / 2, tol);
  EXPECT_NEAR(sphere_box_volume(c, r, {{c.x, c.y, -big}, {big, big, big}}), v / 4, tol);
  EXPECT_NEAR(sphere_box_volume(c, r, {{-big, c.y, c.z}, {c.x, big, big}}), v / 8, tol);
  // The eight octants add up to the sphere.
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    const Box b{{k & 1 ? c.x : -big, k & 2 ? c.y : -big, k & 4 ? c.z : -big},
                {k & 1 ? big : c.x, k & 2 ? big : c.y, k & 4 ? big : c.z}};
    sum += sphere_box_volume(c, r, b);
  }
  EXPECT_NEAR(sum, v, tol);
}

// A box face at distance d from the centre cuts a cap of height h = r - d: pi h^2 (3r - h) / 3.
TEST(SphereBoxVolume, SphericalCaps) {
  const double r = 2.0, big = 10.0;
  for (double d : {-1.9, -1.0, -0.3, 0.0, 0.25, 1.0, 1.7, 1.99}) {
    const double h = r - d;
    const double cap = kPi * h * h * (3 * r - h) / 3;
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, r, {{-big, -big, d}, {big, big, big}}), cap,
                1e-14 * 8 * r * r * r)
        << "d = " << d;
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, r, {{-big, d, -big}, {big, big, big}}), cap,
                1e-14 * 8 * r * r * r)
        << "d = " << d;
  }
}

// General boxes against a nested adaptive quadrature (mpmath.quad at 25 digits of the chord
// lengths of the ball over x, then z, split at every kink): the formula to round-off.
TEST(SphereBoxVolume, QuadratureReferences) {
  struct Case {
    Vec3 c;
    double r;
    Box box;
    double volume;
  };
  const Case cases[] = {
      {{0.1, -0.2, 0.3}, 1.0, {{-0.5, -0.9, 0.2}, {0.7, 0.4, 1.5}}, 1.4849402532509767241},
      {{0.0, 0.0, 0.0}, 0.5, {{0.1, -0.2, -0.45}, {0.3, 0.6, 0.05}}, 0.055962804571854659693},
      {{1.0, 2.0, 3.0}, 0.003, {{0.998, 1.999, 2.9985}, {1.0015, 2.0025, 3.004}}, 4.8407134091336521879e-8},
      {{0.0, 0.0, 0.0}, 1.0, {{0.6, 0.6, 0.3}, {2.0, 2.0, 2.0}}, 0.00097080893528534502269},
      {{0.0, 0.0, 0.0}, 2.0, {{-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3}}, 0.216},
  };
  for (const Case &k : cases) {
    const double v = sphere_box_volume(k.c, k.r, k.box);
    // 1e-13 of the sphere's volume: the round-off of the eight corner terms (each of the order of
    // the sphere's volume) and of the centre's subtraction from the faces.
    EXPECT_NEAR(v, k.volume, 1e-13 * sphere_volume(k.r)) << "r = " << k.r;
  }
}

// Volumes add: splitting a box by any plane keeps the total (random boxes and cuts).
TEST(SphereBoxVolume, AdditiveUnderSplits) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (int t = 0; t < 2000; ++t) {
    Box b{{u(rng), u(rng), u(rng)}, {0, 0, 0}};
    b.hi = {b.lo.x + std::fabs(u(rng)) + 0.01, b.lo.y + std::fabs(u(rng)) + 0.01,
            b.lo.z + std::fabs(u(rng)) + 0.01};
    const int axis = t % 3;
    const double lo = axis == 0 ? b.lo.x : axis == 1 ? b.lo.y : b.lo.z;
    const double hi = axis == 0 ? b.hi.x : axis == 1 ? b.hi.y : b.hi.z;
    const double cut = lo + (hi - lo) * (0.5 + 0.5 * u(rng) / 1.3);
    Box a = b, c = b;
    (axis == 0 ? a.hi.x : axis == 1 ? a.hi.y : a.hi.z) = cut;
    (axis == 0 ? c.lo.x : axis == 1 ? c.lo.y : c.lo.z) = cut;
    const double whole = sphere_box_volume({0, 0, 0}, 1.0, b);
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, a) + sphere_box_volume({0, 0, 0}, 1.0, c), whole, 2e-14);
    EXPECT_GE(whole, 0.0);
    EXPECT_LE(whole, sphere_volume(1.0) * (1 + 1e-15));
  }
}

// A simple cubic packing of touching spheres has porosity 1 - pi/6 in any box whose edges are
// whole multiples of the lattice spacing, wherever it sits: the box cuts spheres anywhere (through
// their centres, near their poles), and the parts add up to whole spheres.
TEST(BoxPorosity, SimpleCubicPacking) {
  const double r = 0.005, s = 2 * r;
  std::vector<Vec3> x;
  std::vector<double> rad;
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 14; ++j)
      for (int k = 0; k < 14; ++k) {
        x.push_back({(i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s});
        rad.push_back(r);
      }
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double expected = 1.0 - kPi / 6;
  for (int t = 0; t < 6; ++t) {
    // Boxes of 4 x 3 x 2 spacings; the grid of 2 x 2 x 2 of them starts at a random offset (the
    // first case on the centres' planes: every sphere on a face is cut in halves, quarters, eighths).
    const Vec3 o = t == 0 ? Vec3{3.5 * s, 3.5 * s, 3.5 * s}
                          : Vec3{(2 + 2 * u(rng)) * s, (2 + 2 * u(rng)) * s, (2 + 2 * u(rng)) * s};
    BoxGrid g;
    ASSERT_EQ(make_box_grid({o, o + Vec3{8 * s, 6 * s, 4 * s}}, {4 * s, 3 * s, 2 * s}, g), "");
    const auto p = box_porosity(MPI_COMM_SELF, g, x.data(), rad.data(), x.size());
    // The exact sums leave the round-off of each sphere's volume (1e-14 relative) summed over
    // the few dozen spheres a box cuts.
    for (const BoxPorosity &b : p) EXPECT_NEAR(b.porosity, expected, 1e-12) << "offset case " << t;
  }
}

// A box that cuts one sphere through its centre holds half of it.
TEST(BoxPorosity, BoxCuttingSpheresInHalf) {
  const double r = 0.004;
  const std::vector<Vec3> x{{0.0, 0.01, 0.01}, {0.02, 0.01, 0.01}};  // on the box's lower and upper x faces
  const std::vector<double> rad{r, r};
  BoxGrid g;
  ASSERT_EQ(make_box_grid({{0, 0, 0}, {0.02, 0.02, 0.02}}, {0.02, 0.02, 0.02}, g), "");
  const auto p = box_porosity(MPI_COMM_SELF, g, x.data(), rad.data(), x.size());
  EXPECT_NEAR(p[0].solid_volume, sphere_volume(r), 1e-14 * sphere_volume(r));
  EXPECT_NEAR(p[0].porosity, 1.0 - sphere_volume(r) / 8e-6, 1e-14);
  EXPECT_EQ(p[0].particles, 2);
}

TEST(BoxStress, SegmentClipping) {
  const Box b{{0, 0, 0}, {1, 1, 1}};
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({0.2, 0.5, 0.5}, {0.8, 0.5, 0.5}, b), 1.0);
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({-0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, b), 0.5);
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({-1, -1, 0.5}, {2, 2, 0.5}, b), 1.0 / 3);
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({2, 0.5, 0.5}, {3, 0.5, 0.5}, b), 0.0);
  // In a face plane: the lower face belongs to the box, the upper one does not.
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({0.2, 0.5, 0.0}, {0.8, 0.5, 0.0}, b), 1.0);
  EXPECT_DOUBLE_EQ(segment_fraction_in_box({0.2, 0.5, 1.0}, {0.8, 0.5, 1.0}, b), 0.0);
  // A grid shares a straddling bar in proportion: the fractions over all boxes add to 1.
  BoxGrid g;
  ASSERT_EQ(make_box_grid({{0, 0, 0}, {0.3, 0.2, 0.1}}, {0.05, 0.1, 0.025}, g), "");
  StressSums s(g.count());
  add_bar(g, {0.045, 0.09, 0.015}, {0.06, 0.11, 0.03}, {0, 0, 1}, s);  // l_z f_z = 0.015 N m
  double total = 0;
  std::int64_t boxes = 0;
  for (std::size_t k = 0; k < g.count(); ++k) total += s.lf[9 * k + 8].value(), boxes += s.contacts[k];
  EXPECT_NEAR(total, 0.015, 1e-17);
  EXPECT_EQ(boxes, 4);  // it crosses x = 0.05, y = 0.1 and z = 0.025 at 1/3, 1/2 and 2/3 of its length
}

TEST(BoxGrid, WholeBoxesOnly) {
  BoxGrid g;
  EXPECT_EQ(make_box_grid({{0, 0, 0}, {1.1, 0.3, 0.9}}, {0.05, 0.3, 0.025}, g), "");
  EXPECT_EQ(g.n[0], 22);
  EXPECT_EQ(g.n[1], 1);
  EXPECT_EQ(g.n[2], 36);
  EXPECT_NE(make_box_grid({{0, 0, 0}, {1.1, 0.3, 0.9}}, {0.07, 0.3, 0.025}, g), "");
  EXPECT_NE(make_box_grid({{0, 0, 0}, {1.1, 0.3, 0.9}}, {0.05, 0.0, 0.025}, g), "");
}
