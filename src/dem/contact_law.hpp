// Contact laws of model.md section 1 (Eq. 4-10) as pure kernels: inputs in, result out.
//
// Conventions: body A and body B; n is the unit normal from A to B; the stored history is in the
// frame of the pair (the tangential force acting on B, the accumulated rolling angle of B
// relative to A), so both ranks that compute an owned-ghost pair, and a pair whose storage order
// flips, keep identical histories. Particle pairs are always evaluated with A = the lower global
// id, so the same pair gives the same bits wherever it is computed.
#pragma once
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

// Rotates the stored tangential vector into the tangent plane of the new normal n: its normal
// component is removed and its length restored (tilt of the pair), then the rigid twist of the
// pair about n by `twist` radians is applied (YADE ScGeom::rotate).
inline Vec3 rotate_into_plane(Vec3 t, Vec3 n, double twist) {
  const double len2 = norm2(t);
  if (len2 == 0.0) return t;
  Vec3 p = t - dot(t, n) * n;
  const double p2 = norm2(p);
  if (p2 > 0.0) p = std::sqrt(len2 / p2) * p;
  return p - cross(p, twist * n);
}

struct FrictionalForce {
  double fn;  // normal force magnitude on B along +n, N (compressive only)
  Vec3 ft;    // tangential force on B, N
};

// Eq. 4-7 for any pair of bodies: normal spring FN = kn*dn, incremental tangential spring with
// the relative tangential velocity of B with respect to A at the contact point (vrel), Coulomb
// limit |FT| <= mu*FN. `ft_history` is updated in place.
inline FrictionalForce frictional_contact(Vec3 n, double dn, Vec3 vrel, double kn, double kt,
                                          double mu, double dt, double twist, Vec3 &ft_history) {
  const double fn = kn * dn;
  Vec3 ft = rotate_into_plane(ft_history, n, twist);
  const Vec3 vt = vrel - dot(vrel, n) * n;
  ft -= (kt * dt) * vt;
  const double fmax = mu * fn;
  const double ft2 = norm2(ft);
  if (ft2 > fmax * fmax) ft = (fmax / std::sqrt(ft2)) * ft;  // sliding (Eq. 7)
  ft_history = ft;
  return {fn, ft};
}

// Rolling resistance (Eq. 8-10). Accumulates the relative rotation increment (wB - wA)*dt with its
// twist part removed; Kr = beta_r ((rA+rB)/2)^2 KT; the moment on B, -Kr*theta_r, opposes the
// relative rolling (the sign that makes it a resistance) and is capped at eta_r*FN*(rA+rB)/2, in
// which case theta_r is rescaled so that unloading is elastic. Returns the moment on B (-it on A).
inline Vec3 rolling_moment(Vec3 n, Vec3 wa, Vec3 wb, double ra, double rb, double fn, double kt,
                           double beta, double eta, double dt, double twist, Vec3 &roll_history) {
  Vec3 dtheta = dt * (wb - wa);
  dtheta -= dot(dtheta, n) * n;
  Vec3 theta = rotate_into_plane(roll_history, n, twist) + dtheta;
  const double rmean = 0.5 * (ra + rb);
  const double kr = beta * rmean * rmean * kt;
  const double mlim = eta * fn * rmean;
  const double m2 = kr * kr * norm2(theta);
  if (m2 > mlim * mlim) theta = (mlim / std::sqrt(m2)) * theta;  // plastic rolling
  roll_history = theta;
  return -kr * theta;
}

struct PairForce {
  Vec3 force_on_b;   // -force_on_b acts on A
  Vec3 torque_on_a;  // about A's centre, including the rolling moment
  Vec3 torque_on_b;
  double fn;  // normal force magnitude
};

// Particle-particle contact. Returns false (and resets the history) when the spheres do not
// overlap.
inline bool sphere_sphere(const PairMaterial &m, Vec3 xa, Vec3 xb, Vec3 va, Vec3 vb, Vec3 wa,
                          Vec3 wb, double ra, double rb, double dt, bool rolling,
                          ContactHistory &h, PairForce &out) {
  const Vec3 d = xb - xa;
  const double dist2 = norm2(d);
  const double rsum = ra + rb;
  if (dist2 >= rsum * rsum) {
    h = ContactHistory{};
    return false;
  }
  const double dist = std::sqrt(dist2);
  const Vec3 n = (1.0 / dist) * d;
  const double dn = rsum - dist;
  // Contact point on the line of centres, rA - dn/2 from A (and rB - dn/2 from B).
  const double la = ra - 0.5 * dn, lb = rb - 0.5 * dn;
  const Vec3 vrel = (vb - cross(wb, lb * n)) - (va + cross(wa, la * n));
  const double kn = normal_stiffness(m.young_a, ra, m.young_b, rb);
  const double kt = m.kt_kn * kn;
  const double twist = 0.5 * dt * dot(n, wa + wb);
  const FrictionalForce f = frictional_contact(n, dn, vrel, kn, kt, m.friction, dt, twist, h.ft);
  const Vec3 nxft = cross(n, f.ft);
  out.force_on_b = f.fn * n + f.ft;
  out.torque_on_a = -la * nxft;
  out.torque_on_b = -lb * nxft;
  out.fn = f.fn;
  if (rolling) {
    const Vec3 mr = rolling_moment(n, wa, wb, ra, rb, f.fn, kt, m.rolling_beta, m.rolling_eta, dt,
                                   twist, h.roll);
    out.torque_on_b += mr;
    out.torque_on_a -= mr;
  }
  return true;
}

}  // namespace fedem
