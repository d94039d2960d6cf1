// Contact laws of docs/model.md section 1 (Eq. 4-10) as pure kernels: inputs in, result out.
//
// Conventions: body A and body B; n is the unit normal from A to B; the stored history is in the
// frame of the pair (the tangential force acting on B, the accumulated rolling angle of B
// relative to A), so both ranks that compute an owned-ghost pair, and a pair whose storage order
// flips, keep identical histories. Particle pairs are always evaluated with A = the lower global
// id, so the same pair gives the same bits wherever it is computed.
#pragma once
#include <algorithm>
#include <cmath>

#include "dem/material.hpp"
#include "dem/vec3.hpp"

namespace fedem {

struct ContactHistory {
  Vec3 ft;    // tangential force on B, N (Eq. 4b, incremental)
  Vec3 roll;  // accumulated rolling angle theta_r of B relative to A, rad (Eq. 8)
};

// Normal stiffness of Eq. 5: KN = 2 EA rA EB rB / (EA rA + EB rB).
inline double normal_stiffness(double ea, double ra, double eb, double rb) {
  return 2.0 * ea * ra * eb * rb / (ea * ra + eb * rb);
}

// The kernels below are branch-free (selects instead of ifs, safe denominators), so that a loop
// over pairs vectorises; with FMA contraction off (CMakeLists) a pair gives the same bits in a
// vector lane of the force loop as in a direct (scalar) call.
inline double select(bool c, double a, double b) {
  return c ? a : b;
}
inline Vec3 select(bool c, Vec3 a, Vec3 b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}
constexpr double kTiny = 1e-300;

// The force loops vectorise only if the kernels are inlined into them; GCC's heuristics decline
// when a kernel has several callers.
#if defined(__GNUC__)
#define FEDEM_INLINE inline __attribute__((always_inline))
#else
#define FEDEM_INLINE inline
#endif

// Rotates the stored tangential vector into the tangent plane of the new normal n: its normal
// component is removed and its length restored (tilt of the pair), then the rigid twist of the
// pair about n by `twist` radians is applied (YADE ScGeom::rotate).
FEDEM_INLINE Vec3 rotate_into_plane(Vec3 t, Vec3 n, double twist) {
  const double len2 = norm2(t);
  Vec3 p = t - dot(t, n) * n;
  const double p2 = norm2(p);
  p = select(p2 > 0.0, std::sqrt(len2 / std::max(p2, kTiny)), 0.0) * p;
  return p - cross(p, twist * n);
}

struct FrictionalForce {
  double fn;  // normal force magnitude on B along +n, N (compressive only)
  Vec3 ft;    // tangential force on B, N
};

// Eq. 4-7 for any pair of bodies: normal spring FN = kn*dn, incremental tangential spring with
// the relative tangential velocity of B with respect to A at the contact point (vrel), Coulomb
// limit |FT| <= mu*FN. Returns the updated history in `ft_history`.
FEDEM_INLINE FrictionalForce frictional_contact(Vec3 n, double dn, Vec3 vrel, double kn, double kt, double mu,
                                                double dt, double twist, Vec3 &ft_history) {
  const double fn = kn * dn;
  Vec3 ft = rotate_into_plane(ft_history, n, twist);
  const Vec3 vt = vrel - dot(vrel, n) * n;
  ft -= (kt * dt) * vt;
  const double fmax = mu * fn;
  const double ft2 = norm2(ft);
  // Sliding (Eq. 7): scale back to the Coulomb limit.
  ft = select(ft2 > fmax * fmax, fmax / std::sqrt(std::max(ft2, kTiny)), 1.0) * ft;
  ft_history = ft;
  return {fn, ft};
}

// Rolling resistance (Eq. 8-10). theta_r accumulates the relative rotation increment
// (wB - wA)*dt with its twist part (along n) removed, and is kept in the tangent plane of the
// current normal; Kr = beta_r ((rA+rB)/2)^2 KT; the moment on B, -Kr*theta_r, opposes the relative
// rolling (the sign that makes it a resistance) and is capped at eta_r*FN*(rA+rB)/2, in which case
// theta_r is rescaled so that unloading is elastic. Returns the moment on B (-it acts on A).
// beta_r = 0 switches it off.
FEDEM_INLINE Vec3 rolling_moment(Vec3 n, Vec3 wa, Vec3 wb, double ra, double rb, double fn, double kt,
                                 double beta, double eta, double dt, Vec3 &roll_history) {
  Vec3 theta = roll_history + dt * (wb - wa);
  theta -= dot(theta, n) * n;
  const double rmean = 0.5 * (ra + rb);
  const double kr = beta * rmean * rmean * kt;
  const double mlim = eta * fn * rmean;
  const double m2 = kr * kr * norm2(theta);
  theta = select(m2 > mlim * mlim, mlim / std::sqrt(std::max(m2, kTiny)), 1.0) * theta;  // plastic
  roll_history = theta;
  return -kr * theta;
}

struct PairForce {
  Vec3 force_on_b;   // -force_on_b acts on A
  Vec3 torque_on_a;  // about A's centre, including the rolling moment
  Vec3 torque_on_b;
  double fn;  // normal force magnitude (0 when not touching)
};

// Particle-particle contact with d = xB - xA, the separation of the centres; kn =
// normal_stiffness(EA, rA, EB, rB) (a constant of the pair, so the neighbour list keeps it).
// Returns whether the spheres overlap; when they do not, the forces are zero and the history is
// reset.
FEDEM_INLINE bool sphere_sphere(const PairMaterial &m, double kn, Vec3 d, Vec3 va, Vec3 vb, Vec3 wa, Vec3 wb,
                                double ra, double rb, double dt, ContactHistory &h, PairForce &out) {
  const double dist2 = norm2(d);
  const double rsum = ra + rb;
  const bool touch = dist2 < rsum * rsum;
  const double inv_dist = 1.0 / std::sqrt(std::max(dist2, kTiny));
  const Vec3 n = inv_dist * d;
  const double dn = select(touch, rsum - dist2 * inv_dist, 0.0);
  // Contact point on the line of centres, rA - dn/2 from A (and rB - dn/2 from B).
  const double la = ra - 0.5 * dn, lb = rb - 0.5 * dn;
  const Vec3 vrel = (vb - lb * cross(wb, n)) - (va + la * cross(wa, n));
  const double kt = m.kt_kn * kn;
  const double twist = 0.5 * dt * dot(n, wa + wb);
  Vec3 ft_hist = h.ft, roll_hist = h.roll;
  const FrictionalForce f = frictional_contact(n, dn, vrel, kn, kt, m.friction, dt, twist, ft_hist);
  const Vec3 mr = rolling_moment(n, wa, wb, ra, rb, f.fn, kt, m.rolling_beta, m.rolling_eta, dt, roll_hist);
  const Vec3 zero{};
  h.ft = select(touch, ft_hist, zero);
  h.roll = select(touch, roll_hist, zero);
  const Vec3 nxft = cross(n, f.ft);
  out.force_on_b = select(touch, f.fn * n + f.ft, zero);
  out.torque_on_a = select(touch, -la * nxft - mr, zero);
  out.torque_on_b = select(touch, -lb * nxft + mr, zero);
  out.fn = f.fn;
  return touch;
}

// The same with the centres xA and xB.
inline bool sphere_sphere(const PairMaterial &m, double kn, Vec3 xa, Vec3 xb, Vec3 va, Vec3 vb, Vec3 wa,
                          Vec3 wb, double ra, double rb, double dt, ContactHistory &h, PairForce &out) {
  return sphere_sphere(m, kn, xb - xa, va, vb, wa, wb, ra, rb, dt, h, out);
}

}  // namespace fedem
