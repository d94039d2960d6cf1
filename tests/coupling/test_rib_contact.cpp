// Sharp features of a geogrid rib (docs/model.md section 3): a particle on a rib's edge and on its
// corner is caught as one edge / vertex contact, one that rolls over the edge from the top face to
// the side face keeps a constant force, and one in a concave corner is pushed by both walls.
// Also the closest-point kernel region by region. Serial (np = 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling_test_util.hpp"
#include "fem/geogrid_mesh.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

// A rib segment of 4 bricks: 10 mm x 3 mm x 1.3 mm (geogrid_mesh's SS-0 rib), top face at z = kT.
constexpr double kL = 10e-3, kW = 3e-3, kT = 1.3e-3;
const hex8::Material kRib{1.4e9, 0.3, 910};

struct Rib {
  FeMesh mesh;
  FeModel model;
  InterfaceFacets facets;
  FacetGrid grid;
  explicit Rib(HexMesh m, double margin = 2.1e-3)
      : mesh(PETSC_COMM_WORLD, m),
        model(mesh, {kRib}, hex8::Kinematics::small_strain),
        facets(InterfaceFacets::from_fe_model(model)) {
    grid.build(facets, margin, 2.5e-3);
  }
  std::int64_t node_at(Vec3 x) const {
    for (std::uint32_t s = 0; s < facets.num_nodes(); ++s)
      if (norm(facets.node_position(s) - x) < 1e-12) return facets.node_id(s);
    return -1;
  }
};

constexpr double kR = 2e-3, kDn = 1e-5;  // particle radius and overlap, m

StepResult touch_at(const Rib &rib, Vec3 x) {
  FacetContacts fc(interface_params());
  OneParticle p;
  p.radius = kR;
  p.x = x;
  return press(fc, rib.facets, rib.grid, p, 1e-6);
}

double kn() {
  return normal_stiffness(38e6, kR, 38e6, kR);
}

}  // namespace

TEST(ClosestPoint, EveryVoronoiRegionOfATriangle) {
  const Triangle t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  struct Case {
    Vec3 p;
    FacetFeature feature;
    Vec3 point;
  };
  const Case cases[] = {
      {{0.2, 0.3, 0.5}, FacetFeature::face, {0.2, 0.3, 0}},
      {{-1, -1, 1}, FacetFeature::vertex_a, {0, 0, 0}},
      {{2, -0.5, 1}, FacetFeature::vertex_b, {1, 0, 0}},
      {{-0.5, 2, 1}, FacetFeature::vertex_c, {0, 1, 0}},
      {{0.4, -1, 1}, FacetFeature::edge_ab, {0.4, 0, 0}},
      {{0.8, 0.8, -1}, FacetFeature::edge_bc, {0.5, 0.5, 0}},
      {{-1, 0.3, 0.2}, FacetFeature::edge_ca, {0, 0.3, 0}},
      {{0.5, 0, 1}, FacetFeature::edge_ab, {0.5, 0, 0}},  // on the edge itself: the edge, not the face
  };
  for (const Case &c : cases) {
    const ClosestPoint cp = closest_point_on_triangle(c.p, t);
    EXPECT_EQ(static_cast<int>(cp.feature), static_cast<int>(c.feature));
    EXPECT_LT(norm(cp.point - c.point), 1e-15);
    const Vec3 rebuilt = cp.w[0] * t.a + cp.w[1] * t.b + cp.w[2] * t.c;
    EXPECT_LT(norm(rebuilt - cp.point), 1e-15);
    EXPECT_NEAR(cp.w[0] + cp.w[1] + cp.w[2], 1.0, 1e-15);
  }
}

TEST(RibContact, EdgeContactIsCaughtOnceAndSplitAlongTheEdge) {
  Rib rib(box_mesh(4, 1, 1, {0, 0, 0}, {kL, kW, kT}));
  const Vec3 d = (1 / std::sqrt(2.0)) * Vec3{0, -1, 1};  // outward, between the top and front faces
  const Vec3 edge_point{3.3e-3, 0, kT};
  const StepResult res = touch_at(rib, edge_point + (kR - kDn) * d);
  ASSERT_EQ(res.contacts.size(), 1u);
  EXPECT_EQ(feature_dimension(res.contacts[0].feature), 1);
  EXPECT_TRUE(near_rel(res.contacts[0].fn, kn() * kDn, 1e-9));
  EXPECT_LT(norm(res.force - (kn() * kDn) * d), 1e-9 * kn() * kDn);
  // Linear along the quad edge from x = 2.5 mm to 5 mm: 0.68 and 0.32 of the force.
  const std::vector<NodalForce> nodes = sum_by_node(res.nodal);
  const std::int64_t n0 = rib.node_at({2.5e-3, 0, kT}), n1 = rib.node_at({5e-3, 0, kT});
  double f0 = 0, f1 = 0, others = 0;
  for (const NodalForce &n : nodes) {
    const double along = -dot(n.force, d) / (kn() * kDn);
    if (n.node == n0)
      f0 = along;
    else if (n.node == n1)
      f1 = along;
    else
      others += std::abs(along);
  }
  std::printf("[rib edge] one edge contact: FN = %.6e N (kn dn = %.6e), split %.6f / %.6f, elsewhere %.1e\n",
              res.contacts[0].fn, kn() * kDn, f0, f1, others);
  EXPECT_NEAR(f0, 0.68, 1e-9);
  EXPECT_NEAR(f1, 0.32, 1e-9);
  EXPECT_LT(others, 1e-12);
}

TEST(RibContact, CornerContactIsCaughtOnceOnTheCornerNode) {
  Rib rib(box_mesh(4, 1, 1, {0, 0, 0}, {kL, kW, kT}));
  const Vec3 d = (1 / std::sqrt(3.0)) * Vec3{-1, -1, 1};
  const Vec3 corner{0, 0, kT};
  FacetContacts fc(interface_params());
  OneParticle p;
  p.radius = kR;
  p.x = corner + (kR - kDn) * d;
  const StepResult res = press(fc, rib.facets, rib.grid, p, 1e-6);
  ASSERT_EQ(res.contacts.size(), 1u) << fc.touching_pairs() << " facets touched";
  EXPECT_EQ(feature_dimension(res.contacts[0].feature), 0);
  EXPECT_LT(norm(res.force - (kn() * kDn) * d), 1e-9 * kn() * kDn);
  const std::vector<NodalForce> nodes = sum_by_node(res.nodal);
  const std::int64_t nc = rib.node_at(corner);
  double on_corner = 0, others = 0;
  for (const NodalForce &n : nodes) (n.node == nc ? on_corner : others) += norm(n.force) / (kn() * kDn);
  std::printf(
      "[rib corner] %lld facets touched, one vertex contact: %.12f of the force on the corner node, %.1e "
      "elsewhere\n",
      (long long)fc.touching_pairs(), on_corner, others);
  EXPECT_GE(fc.touching_pairs(), 3);  // top, front and end faces all reach the corner
  EXPECT_NEAR(on_corner, 1.0, 1e-9);
  EXPECT_LT(others, 1e-12);
}

TEST(RibContact, RollingOverTheEdgeKeepsAConstantForce) {
  Rib rib(box_mesh(4, 1, 1, {0, 0, 0}, {kL, kW, kT}));
  const double h = kR - kDn, x = 5.8e-3;
  std::vector<Vec3> path;
  for (int i = 0; i <= 200; ++i)
    path.push_back({x, 2.0e-3 * (1 - i / 200.0), kT + h});  // top face to the edge
  for (int i = 1; i <= 200; ++i) {  // around the edge: outward direction from +z to -y
    const double phi = 0.5 * 3.14159265358979323846 * (1 - i / 200.0);
    path.push_back(Vec3{x, 0, kT} + h * Vec3{0, -std::cos(phi), std::sin(phi)});
  }
  for (int i = 1; i <= 200; ++i) path.push_back({x, -h, kT - 1.1e-3 * i / 200.0});  // down the front face
  double worst = 0;
  int not_one = 0, kinds[3] = {0, 0, 0};
  for (const Vec3 &c : path) {
    const StepResult res = touch_at(rib, c);
    if (res.contacts.size() != 1) {
      ++not_one;
      continue;
    }
    ++kinds[feature_dimension(res.contacts[0].feature)];
    worst = std::max(worst, std::abs(norm(res.force) / (kn() * kDn) - 1));
  }
  std::printf("[rib roll] %zu positions: face %d, edge %d, vertex %d; max ||F|/(kn dn) - 1| = %.2e\n",
              path.size(), kinds[2], kinds[1], kinds[0], worst);
  EXPECT_EQ(not_one, 0);
  EXPECT_GT(kinds[1], 150);  // the orbit is an edge contact
  EXPECT_GT(kinds[2], 300);  // the two straight runs are face contacts
  EXPECT_LT(worst, 1e-9);
}

TEST(RibContact, ConcaveCornerPushesFromBothWalls) {
  // An L of three bricks (2 x 1 x 2 minus the upper +x one): the top of the lower +x brick and the
  // +x side of the upper brick meet in a concave right-angle edge at x = z = 5 mm.
  HexMesh m = box_mesh(2, 1, 2, {0, 0, 0}, {10e-3, 3e-3, 10e-3});
  const int removed = 3;  // cell (i, j, k) = (1, 0, 1)
  m.cells.erase(m.cells.begin() + 8 * removed, m.cells.begin() + 8 * (removed + 1));
  m.cell_group.erase(m.cell_group.begin() + removed);
  Rib corner(m);
  const double h = kR - kDn;
  const StepResult res = touch_at(corner, {5e-3 + h, 1.5e-3, 5e-3 + h});
  ASSERT_EQ(res.contacts.size(), 2u);
  const Vec3 want = (kn() * kDn) * Vec3{1, 0, 1};
  std::printf("[concave] 2 face contacts: F = (%.6e, %.1e, %.6e) N, expected kn dn (1, 0, 1) = %.6e\n",
              res.force.x, res.force.y, res.force.z, kn() * kDn);
  EXPECT_LT(norm(res.force - want), 1e-9 * norm(want));
  EXPECT_LT(norm(total(res.nodal) + res.force), 1e-14 * norm(want));
}

TEST(RibContact, GentleConcaveKinkKeepsOneContactOfConstantSize) {
  // A strip bent up by 10 deg at x = 10 mm (a sagging geogrid's kink): the top is concave there.
  // Walking along the points at distance r - dn from the surface, the particle keeps one contact
  // of constant size (the smoothing rule); its direction turns by the kink angle where the two
  // faces are equally near.
  const double phi = 10.0 * 3.14159265358979323846 / 180, xk = 10e-3;
  HexMesh m = box_mesh(8, 1, 1, {0, 0, 0}, {20e-3, kW, kT});
  for (std::size_t n = 0; n < m.coords.size() / 3; ++n)
    if (m.coords[3 * n] > xk) m.coords[3 * n + 2] += (m.coords[3 * n] - xk) * std::tan(phi);
  Rib strip(m);
  const double h = kR - kDn;
  const Vec3 e{xk, 0.5 * kW, kT}, u{std::cos(phi), 0, std::sin(phi)}, n{-std::sin(phi), 0, std::cos(phi)};
  const double s_switch = h * std::tan(0.5 * phi);
  std::vector<Vec3> path;
  for (int i = 0; i <= 300; ++i)
    path.push_back({5e-3 + (xk - s_switch - 5e-3) * i / 300.0, 0.5 * kW, kT + h});
  for (int i = 0; i <= 300; ++i) path.push_back(e + (s_switch + 5e-3 * i / 300.0) * u + h * n);
  double worst = 0;
  int not_one = 0;
  for (const Vec3 &c : path) {
    const StepResult res = touch_at(strip, c);
    if (res.contacts.size() != 1) {
      ++not_one;
      continue;
    }
    worst = std::max(worst, std::abs(norm(res.force) / (kn() * kDn) - 1));
  }
  std::printf("[kink] 10 deg concave kink, %zu positions: max ||F|/(kn dn) - 1| = %.2e, %d not one contact\n",
              path.size(), worst, not_one);
  EXPECT_EQ(not_one, 0);
  EXPECT_LT(worst, 1e-9);
}

// A grain seated in a geogrid aperture rests on the top edges of the four ribs around it: four
// contacts, one per rib, the same overlap on each by symmetry, and their vertical sum carries it.
// (The four ribs' top facets are coplanar and meet at the junction corners: the smooth-patch rule
// must not merge the four edges into one contact.)
TEST(RibContact, GrainInAnApertureRestsOnAllFourRibs) {
  GeogridParams g;
  g.length = 0.019;
  g.width = 0.019;
  g.transverse_ribs = 3;
  g.longitudinal_ribs = 3;
  g.rib_width = 3e-3;
  g.rib_thickness = 4e-3;
  g.center_x = 0.0;
  g.center_y = 0.0;
  for (int seg : {1, 2, 3}) {
    g.segment_elements = seg;
    Rib rib(build_geogrid(g, -2e-3, "geogrid0"), 4.5e-3);  // top face at z = 0
    // Aperture centred at (4 mm, 4 mm), side 8 - 3 = 5 mm: the rib edges are 2.5 mm from the centre.
    const double r = 4e-3, half = 2.5e-3;
    const double z = std::sqrt((r - kDn) * (r - kDn) - half * half);  // overlap kDn on each edge midpoint
    FacetContacts fc(interface_params());
    OneParticle p;
    p.radius = r;
    p.x = {4e-3, 4e-3, z};
    const StepResult res = press(fc, rib.facets, rib.grid, p, 1e-6);
    EXPECT_EQ(res.contacts.size(), 4u) << seg << " bricks per segment";
    const double kn4 = normal_stiffness(38e6, r, 38e6, r);
    EXPECT_NEAR(res.force.z, 4 * kn4 * kDn * z / (r - kDn), 1e-6 * kn4 * kDn) << seg << " bricks per segment";
    EXPECT_NEAR(res.force.x, 0.0, 1e-9 * kn4 * kDn);
    EXPECT_NEAR(res.force.y, 0.0, 1e-9 * kn4 * kDn);
  }
}
