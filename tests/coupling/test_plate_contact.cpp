// A particle on a plate of bricks (model.md section 3): one contact wherever it sits, the nodal
// forces summing to its weight and split by Eq. 12, a constant force while it slides across many
// facets, and the candidate grid finding every touching facet. Serial (np = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "coupling_test_util.hpp"
#include "mpi/error.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLx = 0.03, kLy = 0.03, kThick = 2e-3;  // 6 x 6 bricks of about 5 mm, 2 mm thick
const hex8::Material kPlate{1.4e9, 0.3, 910};

struct Plate {
  FeMesh mesh;
  FeModel model;
  InterfaceFacets facets;
  Plate()
      : mesh(PETSC_COMM_WORLD, brick_plate(6, 6, kLx, kLy, kThick, 0.2)),
        model(mesh, {kPlate}, hex8::Kinematics::small_strain),
        facets(InterfaceFacets::from_fe_model(model)) {}
  // The top quad nearest to (x, y): an interior quad of the plate's upper surface.
  std::size_t top_quad_near(double x, double y) const {
    std::size_t best = 0;
    double best_d = 1e30;
    for (std::size_t q = 0; q < facets.num_quads(); ++q) {
      const Vec3 c = facets.centre(q);
      const Triangle t = facets.triangle(4 * q);
      if (std::abs(c.z - kThick) > 1e-12 || cross(t.b - t.a, t.c - t.a).z <= 0) continue;
      const double d = std::hypot(c.x - x, c.y - y);
      if (d < best_d) best_d = d, best = q;
    }
    return best;
  }
};

double particle_weight(double r) { return soil_material().density * 4.0 / 3.0 * kPi * r * r * r * 9.81; }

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
}

TEST(PlateContact, RestingParticleLoadsTheNodesWithItsWeightWhereverItSits) {
  Plate p;
  FacetGrid grid;
  const double r = 2e-3;
  grid.build(p.facets, r + 1e-4, 5e-3);
  const double weight = particle_weight(r);
  const double kn = normal_stiffness(38e6, r, 38e6, r);
  const double dn = weight / kn;  // the overlap at which the contact carries the weight
  const std::size_t q = p.top_quad_near(0.5 * kLx, 0.5 * kLy);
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
    std::printf("[rest] %-30s touched %lld facets, kept 1 (%s): weight %.6e N, nodal sum %.6e N (rel %.1e), "
                "worst share error %.1e\n",
                s.name, (long long)fc.touching_pairs(),
                feature_dimension(res.contacts[0].feature) == 2 ? "face" : feature_dimension(res.contacts[0].feature) == 1 ? "edge" : "vertex",
                weight, -sum.z, std::abs(-sum.z / weight - 1), worst);
  }
}

TEST(PlateContact, SlidingAcrossManyFacetsKeepsOneSteadyContact) {
  Plate p;
  const double r = 2e-3, dn = 1e-5, speed = 0.5, dt = 2e-6, skin = 1e-4;
  const int rebuild_every = 50;  // 50 um of travel < skin
  FacetGrid grid;
  grid.build(p.facets, r + skin, 5e-3);
  FacetContacts fc(interface_params());
  OneParticle part;
  part.radius = r;
  const double angle = 0.35;  // rad: the path crosses quad edges, triangle edges and passes near centres
  part.v = speed * Vec3{std::cos(angle), std::sin(angle), 0};
  const Vec3 start{2e-3, 3e-3, kThick + r - dn};
  const double length = 26e-3;
  const long steps = static_cast<long>(length / (speed * dt));
  const double kn = normal_stiffness(38e6, r, 38e6, r);
  const double fn0 = kn * dn, mu = interface_params().material[0].friction;
  const long saturated = static_cast<long>(2 * mu * fn0 / (0.25 * kn * speed * dt)) + 1;
  double worst_fn = 0, worst_ft = 0, worst_sum = 0;
  long switches = 0, not_one = 0, wrong_direction = 0;
  std::int64_t last = -1;
  std::set<std::int64_t> visited;
  int features_seen[3] = {0, 0, 0};
  for (long s = 0; s < steps; ++s) {
    part.x = start + (static_cast<double>(s) * dt) * part.v;
    const StepResult res = press(fc, p.facets, grid, part, dt, s % rebuild_every == 0);
    if (res.contacts.size() != 1) {
      ++not_one;
      continue;
    }
    const FacetContactRecord &c = res.contacts[0];
    visited.insert(c.facet);
    ++features_seen[feature_dimension(c.feature)];
    if (last >= 0 && c.facet != last) ++switches;
    last = c.facet;
    worst_fn = std::max(worst_fn, std::abs(c.fn / fn0 - 1));
    worst_sum = std::max(worst_sum, norm(total(res.nodal) + res.force) / fn0);
    const Vec3 ft{res.force.x, res.force.y, 0};  // on the particle
    if (s >= saturated) {
      worst_ft = std::max(worst_ft, std::abs(norm(ft) / (mu * c.fn) - 1));
      if (dot(ft, part.v) >= 0) ++wrong_direction;
    }
  }
  std::printf("[slide] %ld steps over %.0f mm: %zu facets visited, %ld switches (face %d, edge %d, vertex %d steps); "
              "max |FN/FN0 - 1| = %.2e, max ||FT|/(mu FN) - 1| = %.2e after %ld steps, max |sum nodal + F| / FN = %.1e\n",
              steps, length * 1e3, visited.size(), switches, features_seen[2], features_seen[1], features_seen[0],
              worst_fn, worst_ft, saturated, worst_sum);
  EXPECT_EQ(not_one, 0);
  EXPECT_GE(visited.size(), 20u);
  EXPECT_LT(worst_fn, 0.01);
  // Friction at the Coulomb limit all along, also right after each switch to a new facet (the
  // spring is handed over, not rebuilt from zero).
  EXPECT_LT(worst_ft, 1e-6);
  EXPECT_EQ(wrong_direction, 0);
  EXPECT_LT(worst_sum, 1e-14);
}

TEST(PlateContact, GridFindsEveryTouchingFacetWithFewCandidates) {
  Plate p;
  const double r = 2e-3, margin = r + 1e-4;
  FacetGrid grid;
  grid.build(p.facets, margin, 5e-3);
  long queries = 0, missed = 0;
  double candidates = 0;
  for (int i = 0; i < 4000; ++i) {
    const double u = std::fmod(0.618034 * i, 1.0), v = std::fmod(0.754878 * i, 1.0), w = std::fmod(0.569840 * i, 1.0);
    const Vec3 x{-3e-3 + 36e-3 * u, -3e-3 + 36e-3 * v, -3e-3 + (kThick + 6e-3) * w};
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
  std::printf("[grid] %zu facets, %zu cells of %.1f mm, %zu entries; %.1f candidates per query, %ld touching facets "
              "missed\n",
              p.facets.num_facets(), grid.num_cells(), grid.cell() * 1e3, grid.num_entries(), mean, missed);
  EXPECT_EQ(missed, 0);
  EXPECT_LT(mean, 0.15 * static_cast<double>(p.facets.num_facets()));
  EXPECT_LT(grid.num_entries(), 16 * p.facets.num_facets());
}
