// Energy balance of a free particle against the interface facets of a held brick plate, with no
// damping: the facet contact law (docs/model.md section 3) must not create energy. Serial (np = 1).
//   - Frictionless normal impacts on a face, a quad edge and a corner where 8 facets meet
//     rebound at the impact speed.
//   - Frictionless hops across the plate under gravity keep their energy from flight to flight.
//   - Frictionless grains hopping off a rib's edge and over its end corner (the contact normal
//     turns round a sharp feature) leave with the energy they came with.
//   - With friction and spin, no impact ends with more energy than it started with.
// The particle is integrated as the DEM does (leapfrog, rotations); energies are taken in flight,
// where the leapfrog is exact for constant gravity, with the velocity at the full step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "coupling_test_util.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kL = 0.03, kThick = 2e-3;
const hex8::Material kPlate{1.4e9, 0.3, 910};

struct Plate {
  FeMesh mesh;
  FeModel model;
  InterfaceFacets facets;
  FacetGrid grid;
  explicit Plate(HexMesh m = brick_plate(6, 6, kL, kL, kThick, 0.2))
      : mesh(PETSC_COMM_WORLD, m),
        model(mesh, {kPlate}, hex8::Kinematics::small_strain),
        facets(InterfaceFacets::from_fe_model(model)) {
    grid.build(facets, 2e-3 + 1e-3, 5e-3);
  }
};

FacetContactParams params(double friction) {
  FacetContactParams p = interface_params();
  p.material[0].friction = friction;
  return p;
}

struct Flight {
  double energy;                  // J, translational + rotational + gravitational (z = 0 at the plate's top)
  std::set<std::int64_t> facets;  // touched in the contact before this flight
};

// Integrates the particle for `steps` and returns the energy of each flight phase (taken at its
// first step), starting with the initial one.
std::vector<Flight> fly(const Plate &p, FacetContactParams cp, OneParticle part, double g, long steps,
                        double dt) {
  const double r = part.radius;
  const double m = soil_material().density * 4.0 / 3.0 * kPi * r * r * r, inertia = 0.4 * m * r * r;
  FacetContacts fc(cp);
  std::vector<Flight> flights;
  std::set<std::int64_t> touched;
  bool in_contact = true;  // so that the first flight step is recorded
  for (long s = 0; s < steps; ++s) {
    const StepResult res = press(fc, p.facets, p.grid, part, dt, s % 50 == 0);
    const Vec3 a = (1 / m) * res.force + Vec3{0, 0, g};
    if (res.contacts.empty() && in_contact) {
      // The velocity at this full step: the half-step one plus half a step of gravity.
      const Vec3 v = part.v + (0.5 * dt) * a;
      flights.push_back({0.5 * m * norm2(v) + 0.5 * inertia * norm2(part.w) - m * g * part.x.z, touched});
      touched.clear();
    }
    for (const FacetContactRecord &c : res.contacts) touched.insert(c.facet);
    in_contact = !res.contacts.empty();
    part.v += dt * a;
    part.w += (dt / inertia) * res.torque;
    part.x += dt * part.v;
  }
  return flights;
}

}  // namespace

TEST(FacetEnergy, FrictionlessNormalImpactReboundsAtTheImpactSpeed) {
  Plate p;
  const std::size_t q = top_quad_near(p.facets, 0.5 * kL, 0.4 * kL);
  const Vec3 c = p.facets.centre(q), k0 = p.facets.node_position(p.facets.corner(q, 0)),
             k1 = p.facets.node_position(p.facets.corner(q, 1));
  struct Spot {
    const char *name;
    Vec3 x;
  };
  const Spot spots[] = {
      {"face", 0.6 * c + 0.25 * k0 + 0.15 * k1}, {"quad edge", 0.5 * (k0 + k1)}, {"corner of 8 facets", k0}};
  for (const Spot &s : spots) {
    OneParticle part;
    part.x = s.x + Vec3{0, 0, part.radius + 1e-5};
    part.v = {0, 0, -0.2};
    const double dt = 1e-7;
    const std::vector<Flight> f = fly(p, params(0.0), part, 0.0, 40000, dt);
    ASSERT_GE(f.size(), 2u) << s.name << ": it did not come back";
    const double ratio = std::sqrt(f[1].energy / f[0].energy);
    std::printf("[impact] %-20s rebound / impact speed = %.9f, facets touched %zu\n", s.name, ratio,
                f[1].facets.size());
    EXPECT_NEAR(ratio, 1.0, 1e-5) << s.name;
  }
}

TEST(FacetEnergy, FrictionlessHopsAcrossThePlateKeepTheirEnergy) {
  Plate p;
  OneParticle part;
  part.x = {0.3 * kL, 0.35 * kL, part.radius + 3e-4};
  part.v = {0.05, 0.035, 0};
  const std::vector<Flight> f = fly(p, params(0.0), part, -9.81, 120000, 1e-6);
  ASSERT_GE(f.size(), 6u);
  double worst = 0;
  std::set<std::int64_t> all;
  for (const Flight &x : f) {
    worst = std::max(worst, std::abs(x.energy / f[0].energy - 1));
    all.insert(x.facets.begin(), x.facets.end());
  }
  std::printf("[hops] %zu flights on %zu facets: max |E/E0 - 1| = %.2e\n", f.size() - 1, all.size(), worst);
  EXPECT_GE(all.size(), 4u);  // the hops land on different facets
  EXPECT_LT(worst, 2e-4);
}

TEST(FacetEnergy, FrictionalSpinningImpactsNeverGainEnergy) {
  Plate p;
  struct Case {
    const char *name;
    Vec3 v, w;
  };
  // Oblique, with back spin, and with spin about the normal (twist).
  const Case cases[] = {{"oblique", {0.15, 0.05, -0.1}, {0, 0, 0}},
                        {"back spin", {0.05, 0, -0.1}, {0, -200, 0}},
                        {"twist and top spin", {0.02, 0.03, -0.1}, {80, 40, 300}}};
  for (const Case &c : cases) {
    OneParticle part;
    part.x = {0.3 * kL, 0.4 * kL, part.radius + 2e-4};
    part.v = c.v;
    part.w = c.w;
    const std::vector<Flight> f =
        fly(p, params(interface_params().material[0].friction), part, -9.81, 60000, 1e-6);
    ASSERT_GE(f.size(), 2u) << c.name;
    double worst_gain = -1;
    for (std::size_t k = 1; k < f.size(); ++k)
      worst_gain = std::max(worst_gain, f[k].energy / f[k - 1].energy - 1);
    std::printf("[friction] %-20s %zu impacts: E_last/E0 = %.4f, largest gain in an impact %.2e\n", c.name,
                f.size() - 1, f.back().energy / f[0].energy, worst_gain);
    EXPECT_LT(worst_gain, 1e-5) << c.name;
    EXPECT_LT(f.back().energy, f[0].energy) << c.name << ": friction dissipates";
  }
}

TEST(FacetEnergy, FrictionlessGrainsLeaveARibsEdgeAndCornerWithTheirEnergy) {
  // A rib segment of 4 bricks, 10 mm x 3 mm x 1.3 mm (the SS-0 rib), top face at z = 1.3 mm.
  const double lx = 10e-3, ly = 3e-3, lz = 1.3e-3;
  Plate rib(box_mesh(4, 1, 1, {0, 0, 0}, {lx, ly, lz}));
  struct Case {
    const char *name;
    Vec3 x, v;
  };
  const Case cases[] = {
      {"off the long edge", {0.45 * lx, ly - 2e-4, lz + 2.05e-3}, {0, 0.08, 0}},
      {"along the top, off the end corner", {0.2 * lx, ly - 1e-4, lz + 2.05e-3}, {0.12, 0.01, 0}}};
  for (const Case &c : cases) {
    OneParticle part;
    part.x = c.x;
    part.v = c.v;
    const std::vector<Flight> f = fly(rib, params(0.0), part, -9.81, 80000, 1e-6);
    ASSERT_GE(f.size(), 2u) << c.name;
    double worst = 0;
    std::set<std::int64_t> all;
    for (const Flight &x : f) {
      worst = std::max(worst, std::abs(x.energy / f[0].energy - 1));
      all.insert(x.facets.begin(), x.facets.end());
    }
    std::printf("[rib] %-34s %zu flights, %zu facets touched: max |E/E0 - 1| = %.2e\n", c.name, f.size() - 1,
                all.size(), worst);
    EXPECT_LT(worst, 2e-4) << c.name;
  }
}
