// A particle on a plate of bricks (docs/model.md section 3): one contact wherever it sits, the nodal
// forces summing to its weight and split by Eq. 12, a constant force while it slides across many
// facets, and the candidate grid finding every touching facet. Serial (np = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <set>

#include "coupling_test_util.hpp"
#include "mpi/error.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
// n x n bricks over 30 mm x 30 mm, 2 mm thick, top face at z = kTop.
constexpr double kLx = 0.03, kLy = 0.03, kThick = 2e-3, kTop = 0.0;
const hex8::Material kPlate{1.4e9, 0.3, 910};

struct Plate {
  FeMesh mesh;
  FeModel model;
  InterfaceFacets facets;
  explicit Plate(int n = 6, double distort = 0.2)
      : mesh(PETSC_COMM_WORLD, brick_plate(n, n, kLx, kLy, kThick, distort)),
        model(mesh, {kPlate}, hex8::Kinematics::small_strain),
        facets(InterfaceFacets::from_fe_model(model)) {}
};

double particle_weight(double r) {
  return soil_material().density * 4.0 / 3.0 * kPi * r * r * r * 9.81;
}

}  // namespace

TEST(PlateContact, FacetsCoverTheSurfaceAroundCentreNodes) {
  Plate p;
  // Exposed quads of 6 x 6 x 1 bricks: 36 top + 36 bottom + 24 sides; 4 facets each (Eq. 11).
  EXPECT_EQ(p.facets.num_quads(), 96u);
  EXPECT_EQ(p.facets.num_facets(), 384u);
  double area = 0;
  for (std::size_t f = 0; f < p.facets.num_facets(); ++f) {
    const Triangle t = p.facets.triangle(f);
    area += 0.5 * norm(cross(t.b - t.a, t.c - t.a));
  }
  const double exact = 2 * kLx * kLy + 2 * (kLx + kLy) * kThick;
  EXPECT_NEAR(area, exact, 1e-12 * exact);
  for (std::size_t q = 0; q < p.facets.num_quads(); ++q) {
    Vec3 mean;
    for (int k = 0; k < 4; ++k) mean += 0.25 * p.facets.node_position(p.facets.corner(q, k));
    EXPECT_LT(norm(mean - p.facets.centre(q)), 1e-15);
  }
  // Ids: a facet id encodes its quad (6 cell + face) and its corner k.
  std::set<std::int64_t> ids;
  for (std::size_t f = 0; f < p.facets.num_facets(); ++f) ids.insert(p.facets.facet_id(f));
  EXPECT_EQ(ids.size(), p.facets.num_facets());

  // The facets follow the FE nodes, and the centre nodes are recomputed from the moved corners
  // (a warping field, so the four facets of a quad are no longer coplanar).
  auto u = [](const double *x) {
    return std::array<double, 3>{1e-4 * x[1], -2e-4 * x[0], 0.05 * x[0] * x[1]};
  };
  set_nodal(p.model, p.model.displacement(), [&](const double *x) { return u(x); });
  p.model.refresh_local();
  p.facets.update_positions(p.model);
  double worst_node = 0, worst_centre = 0;
  for (std::uint32_t s = 0; s < p.facets.num_nodes(); ++s) {
    const double *x0 = p.mesh.reference_position(p.facets.node_fe_local(s));
    const std::array<double, 3> d = u(x0);
    worst_node = std::max(worst_node,
                          norm(p.facets.node_position(s) - Vec3{x0[0] + d[0], x0[1] + d[1], x0[2] + d[2]}));
  }
  for (std::size_t q = 0; q < p.facets.num_quads(); ++q) {
    Vec3 mean;
    for (int k = 0; k < 4; ++k) mean += 0.25 * p.facets.node_position(p.facets.corner(q, k));
    worst_centre = std::max(worst_centre, norm(mean - p.facets.centre(q)));
    EXPECT_LT(norm(p.facets.triangle(4 * q + 3).c - mean), 1e-15);
  }
  EXPECT_LT(worst_node, 1e-15);
  EXPECT_LT(worst_centre, 1e-15);
}

TEST(PlateContact, RestingParticleLoadsTheNodesWithItsWeightWhereverItSits) {
  Plate p;
  FacetGrid grid;
  const double r = 2e-3;
  grid.build(p.facets, r + 1e-4, 5e-3);
  const double weight = particle_weight(r);
  const double kn = normal_stiffness(38e6, r, 38e6, r);
  const double dn = weight / kn;  // the overlap at which the contact carries the weight
  const std::size_t q = top_quad_near(p.facets, 0.5 * kLx, 0.5 * kLy, kTop);
  const auto &f = p.facets;
  const Vec3 c0 = f.node_position(f.corner(q, 0)), c1 = f.node_position(f.corner(q, 1)),
             c2 = f.node_position(f.corner(q, 2)), c3 = f.node_position(f.corner(q, 3)), o = f.centre(q);
  struct Spot {
    const char *name;
    Vec3 point;
    int k;        // facet of quad q holding the point
    double w[3];  // its barycentric coordinates there
  };
  const Spot spots[] = {
      {"face interior", 0.2 * c0 + 0.3 * c1 + 0.5 * o, 0, {0.2, 0.3, 0.5}},
      {"triangle edge (corner-centre)", 0.5 * c1 + 0.5 * o, 1, {0.5, 0, 0.5}},
      {"quad edge", 0.5 * c2 + 0.5 * c3, 2, {0.5, 0.5, 0}},
      {"centre node", o, 0, {0, 0, 1}},
      {"quad corner", c0, 0, {1, 0, 0}},
  };
  double first_total = 0;
  for (const Spot &s : spots) {
    SCOPED_TRACE(s.name);
    FacetContacts fc(interface_params());
    OneParticle part;
    part.radius = r;
    part.x = s.point + Vec3{0, 0, r - dn};
    const StepResult res = press(fc, f, grid, part, 1e-6);
    ASSERT_EQ(res.contacts.size(), 1u) << fc.touching_pairs() << " facets touched";
    const double fn = res.contacts[0].fn;
    const Vec3 sum = total(res.nodal);
    // The facets get exactly the opposite of the particle's contact force.
    EXPECT_LT(norm(sum + res.force), 1e-14 * weight);
    EXPECT_TRUE(near_rel(-sum.z, weight, 1e-10)) << -sum.z << " vs " << weight;
    EXPECT_LT(std::hypot(sum.x, sum.y), 1e-14 * weight);
    // Through the FE model: the external force Vec carries the same total.
    FEDEM_PETSC(VecZeroEntries(p.model.external_force()));
    add_nodal_forces(p.model, f, res.nodal);
    const std::vector<double> fext = gather_by_id(p.model, p.model.external_force());
    double fz = 0;
    for (std::size_t i = 2; i < fext.size(); i += 3) fz += fext[i];
    EXPECT_TRUE(near_rel(-fz, weight, 1e-10)) << -fz << " vs " << weight;
    // Eq. 12: barycentric shares, the centre's share split equally among the 4 corners.
    const std::map<std::int64_t, double> want = expected_shares(f, q, s.k, s.w);
    const std::vector<NodalForce> got = sum_by_node(res.nodal);
    double worst = 0;
    for (const NodalForce &n : got) {
      const auto it = want.find(n.node);
      const double share = it == want.end() ? 0.0 : it->second;
      worst = std::max(worst, std::abs(-n.force.z / fn - share));
      EXPECT_NEAR(fext[3 * n.node + 2], n.force.z, 1e-15 * weight);
    }
    for (const auto &[node, share] : want) {
      if (share > 0) {
        EXPECT_TRUE(std::any_of(got.begin(), got.end(), [&](const NodalForce &n) { return n.node == node; }));
      }
    }
    EXPECT_LT(worst, 1e-12);
    if (first_total == 0) first_total = -sum.z;
    EXPECT_TRUE(near_rel(-sum.z, first_total, 1e-10));
    std::printf(
        "[rest] %-30s touched %lld facets, kept 1 (%s): weight %.6e N, nodal sum %.6e N (rel %.1e), "
        "worst share error %.1e\n",
        s.name, (long long)fc.touching_pairs(), feature_kind(res.contacts[0].feature), weight, -sum.z,
        std::abs(-sum.z / weight - 1), worst);
  }
}

namespace {

struct SlideStats {
  std::size_t visited = 0;
  long steps = 0, switches = 0, not_one = 0, wrong_direction = 0, saturated = 0;
  long features[3] = {0, 0, 0};  // steps with the kept contact on a vertex, an edge, the face
  double worst_fn = 0, worst_ft = 0, worst_sum = 0;
};

// A particle pressed dn into the top of the plate, moved at constant velocity along a straight
// path (the DEM would hold it there with a servo); candidates rebuilt every 50 steps (50 um of
// travel, less than the 100 um skin).
constexpr double kSlideRadius = 2e-3, kSlideOverlap = 1e-5;  // m

SlideStats slide(const Plate &p, Vec3 start, Vec3 direction, double length) {
  const double r = kSlideRadius, dn = kSlideOverlap, speed = 0.5, dt = 2e-6, skin = 1e-4;
  const int rebuild_every = 50;
  FacetGrid grid;
  grid.build(p.facets, r + skin, 5e-3);
  FacetContacts fc(interface_params());
  OneParticle part;
  part.radius = r;
  part.v = (speed / norm(direction)) * direction;
  start.z = kTop + r - dn;
  const double kn = normal_stiffness(38e6, r, 38e6, r);
  const double fn0 = kn * dn, mu = interface_params().material[0].friction;
  SlideStats st;
  st.steps = static_cast<long>(length / (speed * dt));
  // The spring reaches the Coulomb limit mu FN after mu FN / (KT v dt) steps; twice that to be safe.
  st.saturated = static_cast<long>(2 * mu * fn0 / (0.25 * kn * speed * dt)) + 1;
  std::int64_t last = -1;
  std::set<std::int64_t> visited;
  for (long s = 0; s < st.steps; ++s) {
    part.x = start + (static_cast<double>(s) * dt) * part.v;
    const StepResult res = press(fc, p.facets, grid, part, dt, s % rebuild_every == 0);
    if (res.contacts.size() != 1) {
      ++st.not_one;
      continue;
    }
    const FacetContactRecord &c = res.contacts[0];
    visited.insert(c.facet);
    ++st.features[feature_dimension(c.feature)];
    if (last >= 0 && c.facet != last) ++st.switches;
    last = c.facet;
    st.worst_fn = std::max(st.worst_fn, std::abs(c.fn / fn0 - 1));
    st.worst_sum = std::max(st.worst_sum, norm(total(res.nodal) + res.force) / fn0);
    const Vec3 ft{res.force.x, res.force.y, 0};  // on the particle
    if (s >= st.saturated) {
      st.worst_ft = std::max(st.worst_ft, std::abs(norm(ft) / (mu * c.fn) - 1));
      if (dot(ft, part.v) >= 0) ++st.wrong_direction;
    }
  }
  st.visited = visited.size();
  return st;
}

void expect_steady(const char *name, const SlideStats &st) {
  std::printf(
      "[slide] %-34s %ld steps: %zu facets visited, %ld switches; kept contact on face %ld, edge %ld, "
      "vertex %ld steps; max |FN/FN0 - 1| = %.1e, max ||FT|/(mu FN) - 1| = %.1e (after step %ld), "
      "max |sum nodal + F|/FN = %.1e\n",
      name, st.steps, st.visited, st.switches, st.features[2], st.features[1], st.features[0], st.worst_fn,
      st.worst_ft, st.saturated, st.worst_sum);
  EXPECT_EQ(st.not_one, 0) << name;  // never two contacts, never none
  // FN = KN (r - distance to the facet): the distance, about r, carries a few ulps of r of
  // round-off whichever facet, edge or vertex it is measured to, so FN's relative error is a few
  // eps r / dn; 16 of them is 7.1e-13 (measured 2.7e-15). A jump at an edge would be of order 1.
  EXPECT_LT(st.worst_fn, 16 * DBL_EPSILON * kSlideRadius / kSlideOverlap) << name;
  // At the Coulomb limit all along, also right after each switch to a new facet (the spring is
  // handed over, not rebuilt from zero), and opposing the motion: the capped force is FT scaled
  // to mu FN and turned into the new tangent plane, a handful of roundings of eps each; 1e-13 is
  // 450 eps (measured 5.9e-15). A spring rebuilt from zero would be off by order 1.
  EXPECT_LT(st.worst_ft, 1e-13) << name;
  EXPECT_EQ(st.wrong_direction, 0) << name;
  EXPECT_LT(st.worst_sum, 1e-14) << name;
}

}  // namespace

TEST(PlateContact, SlidingAcrossManyFacetsKeepsOneSteadyContact) {
  {
    // General quads: the path crosses quad edges and triangle edges at arbitrary angles.
    Plate p(12, 0.2);
    const SlideStats st = slide(p, {1.5e-3, 2e-3, 0}, {std::cos(0.6), std::sin(0.6), 0}, 32e-3);
    expect_steady("oblique, distorted quads", st);
    EXPECT_GE(st.visited, 40u);
  }
  {
    // Square quads, sliding exactly along a row of quad edges through the corner nodes: every
    // step is a tie between the facets on both sides.
    Plate p(12, 0.0);
    const SlideStats st = slide(p, {1e-3, (kLy / 12) * 5, 0}, {1, 0, 0}, 27e-3);  // box_mesh's node y
    expect_steady("along a row of quad edges", st);
    EXPECT_GT(st.features[0] + st.features[1], st.steps / 2);
  }
  {
    // Square quads, along the diagonal: triangle edges through centre nodes and quad corners.
    Plate p(12, 0.0);
    const SlideStats st = slide(p, {1e-3, 1e-3, 0}, {1, 1, 0}, 38e-3);
    expect_steady("diagonal through centres, corners", st);
    EXPECT_GE(st.visited, 24u);  // two facets along the diagonal of each of 12 quads at least
    EXPECT_GT(st.features[1], st.steps / 10);
  }
}

TEST(PlateContact, GridFindsEveryTouchingFacetWithFewCandidates) {
  Plate p;
  const double r = 2e-3, margin = r + 1e-4;
  FacetGrid grid;
  grid.build(p.facets, margin, 5e-3);
  long queries = 0, missed = 0;
  double candidates = 0;
  for (int i = 0; i < 4000; ++i) {
    const double u = std::fmod(0.618034 * i, 1.0), v = std::fmod(0.754878 * i, 1.0),
                 w = std::fmod(0.569840 * i, 1.0);
    const Vec3 x{-3e-3 + 36e-3 * u, -3e-3 + 36e-3 * v, kTop - kThick - 3e-3 + (kThick + 6e-3) * w};
    std::set<std::uint32_t> brute, found;
    FacetTouch t;
    for (std::uint32_t f = 0; f < p.facets.num_facets(); ++f)
      if (sphere_touches_triangle(x, r, p.facets.triangle(f), f, t)) brute.insert(f);
    const FacetGrid::Range range = grid.candidates(x);
    candidates += static_cast<double>(range.size());
    for (std::uint32_t f : range)
      if (sphere_touches_triangle(x, r, p.facets.triangle(f), f, t)) found.insert(f);
    for (std::uint32_t f : brute) missed += found.count(f) == 0;
    ++queries;
  }
  const double mean = candidates / static_cast<double>(queries);
  std::printf(
      "[grid] %zu facets, %zu cells of %.1f mm, %zu entries; %.1f candidates per query, %ld touching facets "
      "missed\n",
      p.facets.num_facets(), grid.num_cells(), grid.cell() * 1e3, grid.num_entries(), mean, missed);
  EXPECT_EQ(missed, 0);
  EXPECT_LT(mean, 0.15 * static_cast<double>(p.facets.num_facets()));
  EXPECT_LT(grid.num_entries(), 16 * p.facets.num_facets());
}

TEST(PlateContact, DroppedParticleComesToRestCarriedByTheNodes) {
  // Dropped from 0.2 mm onto a quad corner (8 facets meet there) and onto a general point, under
  // gravity with Cundall local damping (0.7, as in the DEM): at rest the nodes carry its weight.
  Plate p;
  const double r = 2e-3, dt = 1e-6, damping = 0.7, g = -9.81;
  const double mass = soil_material().density * 4.0 / 3.0 * kPi * r * r * r, weight = -mass * g;
  FacetGrid grid;
  grid.build(p.facets, r + 1e-3, 5e-3);
  const std::size_t q = top_quad_near(p.facets, 0.4 * kLx, 0.6 * kLy, kTop);
  const Vec3 spots[] = {p.facets.node_position(p.facets.corner(q, 0)),
                        0.1 * p.facets.node_position(p.facets.corner(q, 2)) + 0.9 * p.facets.centre(q)};
  for (const Vec3 &spot : spots) {
    FacetContacts fc(interface_params());
    OneParticle part;
    part.radius = r;
    part.x = spot + Vec3{0, 0, r + 2e-4};
    StepResult res;
    // 0.1 s, about 480 periods of the contact spring: the damped bounce has died out to the
    // resolution of the centre height (a 4e-19 m step of the overlap is 4e-11 of the weight).
    const long kSteps = 100000;
    for (long s = 0; s < kSteps; ++s) {
      res = press(fc, p.facets, grid, part, dt, s % 100 == 0);
      const Vec3 a = (1 / mass) * res.force + Vec3{0, 0, g};
      auto damp = [damping](double f, double v) { return f * (1 - damping * ((f * v > 0) - (f * v < 0))); };
      part.v += dt * Vec3{damp(a.x, part.v.x), damp(a.y, part.v.y), damp(a.z, part.v.z)};
      part.x += dt * part.v;
    }
    const double fz = -total(res.nodal).z;
    std::printf(
        "[drop] after %ld steps on %zu contact(s): nodal sum %.9e N, weight %.9e N (rel %.1e), "
        "lateral drift %.1e m\n",
        kSteps, res.contacts.size(), fz, weight, std::abs(fz / weight - 1),
        std::hypot(part.x.x - spot.x, part.x.y - spot.y));
    ASSERT_EQ(res.contacts.size(), 1u);
    EXPECT_TRUE(near_rel(fz, weight, 1e-10));
    EXPECT_LT(std::hypot(part.x.x - spot.x, part.x.y - spot.y), 1e-12);
  }
}

TEST(PlateContact, GridCostGrowsWithTheFacetsNotTheirProduct) {
  // Plates of 6 x 6 and 48 x 48 bricks over the same area, cell = brick size: entries per facet
  // and candidates per particle stay bounded (O(N + M) search), whatever the number of facets.
  for (int n : {6, 48}) {
    Plate p(n, 0.2);
    const double h = kLx / n, r = 0.5 * h;
    FacetGrid grid;
    grid.build(p.facets, r + 0.1 * h, h);
    double candidates = 0;
    const int queries = 2000;
    for (int i = 0; i < queries; ++i) {
      const Vec3 x{kLx * std::fmod(0.618034 * i, 1.0), kLy * std::fmod(0.754878 * i, 1.0), kTop + 0.9 * r};
      candidates += static_cast<double>(grid.candidates(x).size());
    }
    const double per_facet =
        static_cast<double>(grid.num_entries()) / static_cast<double>(p.facets.num_facets());
    std::printf("[grid scaling] %5zu facets: %.2f entries per facet, %.1f candidates per particle\n",
                p.facets.num_facets(), per_facet, candidates / queries);
    EXPECT_LT(per_facet, 27.0);  // a grown facet box spans at most 3 x 3 x 3 cells here
    EXPECT_LT(candidates / queries, 100.0);
  }
}
