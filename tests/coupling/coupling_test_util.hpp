// Helpers of the coupling tests: brick plates as interface facets, one particle pressed onto them,
// and the expected Eq. 12 split written out independently of force_transfer.hpp.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "../fem/fe_test_util.hpp"
#include "coupling/facet_contacts.hpp"
#include "coupling/facet_grid.hpp"
#include "coupling/force_transfer.hpp"
#include "coupling/interface_facets.hpp"
#include "dem/material.hpp"
#include "fem/fe_mesh.hpp"
#include "fem/fe_model.hpp"

namespace fedem::test {

// The soil grains of the paper: quartz density, E = 38 MPa (Table 1).
inline Material soil_material() {
  return Material{};
}

inline FacetContactParams interface_params() {
  FacetContactParams p;
  p.material = {mix(soil_material(), interface_material())};
  return p;
}

// nx x ny x 1 bricks over [0, lx] x [0, ly] x [-t, 0]; the interior node columns are shifted in x
// and y by up to `distort` of the spacing (deterministic), so the quads of the top surface are
// general quadrilaterals while the top stays the plane z = 0. The top at z = 0 resolves a resting
// particle's overlap best: its centre height r - dn (about 2 mm) is stored to 4e-19 m, which is
// 4e-11 of a 1e-8 m overlap.
inline HexMesh brick_plate(int nx, int ny, double lx, double ly, double t, double distort) {
  HexMesh m = box_mesh(nx, ny, 1, {0, 0, -t}, {lx, ly, 0});
  const double hx = lx / nx, hy = ly / ny;
  for (int k = 0; k <= 1; ++k)
    for (int j = 1; j < ny; ++j)
      for (int i = 1; i < nx; ++i) {
        const std::size_t n = static_cast<std::size_t>((k * (ny + 1) + j) * (nx + 1) + i);
        m.coords[3 * n] += distort * hx * std::sin(1.7 * i + 2.3 * j);
        m.coords[3 * n + 1] += distort * hy * std::cos(2.9 * i - 1.1 * j);
      }
  return m;
}

// The quad of the upward-facing surface z = z_top whose centre is nearest to (x, y).
inline std::size_t top_quad_near(const InterfaceFacets &f, double x, double y, double z_top = 0.0) {
  std::size_t best = 0;
  double best_d = 1e30;
  for (std::size_t q = 0; q < f.num_quads(); ++q) {
    const Vec3 c = f.centre(q);
    const Triangle t = f.triangle(4 * q);
    if (std::abs(c.z - z_top) > 1e-12 || cross(t.b - t.a, t.c - t.a).z <= 0) continue;
    const double d = std::hypot(c.x - x, c.y - y);
    if (d < best_d) best_d = d, best = q;
  }
  return best;
}

// One particle, held by the test (its position and velocity are prescribed each step).
struct OneParticle {
  std::int64_t id = 7;
  Vec3 x, v, w;
  double radius = 2e-3;  // m
  int material = 0;
  ParticleSpan span() const {
    ParticleSpan s;
    s.n = 1;
    s.id = &id;
    s.x = &x;
    s.v = &v;
    s.w = &w;
    s.radius = &radius;
    s.material = &material;
    return s;
  }
};

struct StepResult {
  Vec3 force, torque;             // on the particle
  std::vector<NodalForce> nodal;  // raw contributions
  std::vector<FacetContactRecord> contacts;
};

// Candidates (rebuild) and one force evaluation.
inline StepResult press(FacetContacts &fc, const InterfaceFacets &facets, const FacetGrid &grid,
                        const OneParticle &p, double dt, bool rebuild = true) {
  StepResult r;
  if (rebuild) fc.rebuild(grid, facets, p.span(), std::numeric_limits<double>::infinity());
  fc.compute(facets, p.span(), dt, &r.force, &r.torque, r.nodal);
  r.contacts = fc.contacts();
  return r;
}

inline Vec3 total(const std::vector<NodalForce> &c) {
  Vec3 s;
  for (const NodalForce &n : c) s += n.force;
  return s;
}

// Eq. 12 written out: shares of the 4 corners of quad q for a point with barycentric w on its
// facet k (corners k, k+1 and the centre).
inline std::map<std::int64_t, double> expected_shares(const InterfaceFacets &f, std::size_t q, int k,
                                                      const double w[3]) {
  std::map<std::int64_t, double> s;
  for (int j = 0; j < 4; ++j) s[f.node_id(f.corner(q, j))] += w[2] / 4;
  s[f.node_id(f.corner(q, k))] += w[0];
  s[f.node_id(f.corner(q, (k + 1) % 4))] += w[1];
  return s;
}

inline bool near_rel(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

}  // namespace fedem::test
