// Exact volume of the intersection of a sphere with an axis-aligned box, in closed form (no
// sampling): the porosity boxes of docs/model.md section 4.
//
// Method. In the sphere's frame scaled to radius 1, let O(a, b, c) be the volume of the ball inside
// the "octant box" [0, a] x [0, b] x [0, c], a, b, c >= 0. The ball's mirror symmetries make the
// signed version S(a, b, c) = sgn(a) sgn(b) sgn(c) O(|a|, |b|, |c|) additive in each coordinate,
// so the box [x0, x1] x [y0, y1] x [z0, z1] holds
//   V = sum over the 8 corners of (-1)^(number of lower bounds) S(corner).
// O itself is an integral over z in [0, c] of the area A of the disc of radius rho = sqrt(1 - z^2)
// inside the rectangle [0, a] x [0, b]:
//   A = a b                                   if a^2 + b^2 <= rho^2,
//   A = T(a, rho) + T(b, rho) - pi rho^2 / 4  otherwise,
// with T(a, rho) = integral_0^min(a, rho) sqrt(rho^2 - x^2) dx (a quarter disc once a >= rho).
// Its integral over z has the antiderivative (h^2 = 1 - a^2, q = sqrt(h^2 - z^2), 0 <= z <= h)
//   U(a, z) = a z q / 3 + a (h^2 / 6 + 1 / 3) asin(z / h) + (z - z^3 / 3) / 2 asin(a / sqrt(1 - z^2))
//             - atan(a z / q) / 3
// (where asin(z / h) = atan2(z, q) and asin(a / sqrt(1 - z^2)) = atan2(a, q))
// (integration by parts of the asin term), and pi/4 (z - z^3 / 3) beyond z = h. The formula is
// checked against adaptive quadrature, the spherical cap and the halves, quarters and eighths of a
// sphere in tests/dem/test_measure_kernels.cpp (agreement to 1e-13 of the sphere's volume).
#pragma once
#include <algorithm>
#include <cmath>

#include "dem/dem_system.hpp"

namespace fedem {

namespace sphere_box_detail {

constexpr double kPi = 3.14159265358979323846;

inline double cubic(double z) {  // integral_0^z (1 - t^2) dt
  return z - z * z * z / 3.0;
}

// integral_0^z T(a, sqrt(1 - t^2)) dt for 0 <= z <= h = sqrt(1 - a^2), 0 < a < 1. The three
// angles are written as atan2 of q = sqrt(h^2 - z^2), which is exactly 0 at z = h: as asin(z / h)
// and asin(a / sqrt(1 - z^2)) they would lose half their digits there (asin(1 - e) = pi/2 -
// sqrt(2 e)).
inline double u_term(double a, double h, double z) {
  if (z <= 0.0) return 0.0;
  const double q = std::sqrt(std::max((h - z) * (h + z), 0.0));
  return a * z * q / 3.0 + a * (h * h / 6.0 + 1.0 / 3.0) * std::atan2(z, q) +
         0.5 * cubic(z) * std::atan2(a, q) - std::atan2(a * z, q) / 3.0;
}

// integral_0^z T(a, sqrt(1 - t^2)) dt for 0 <= a, z <= 1.
inline double t_integral(double a, double z) {
  if (a <= 0.0 || z <= 0.0) return 0.0;
  const double h = std::sqrt(std::max(1.0 - a * a, 0.0));
  if (h <= 0.0) return 0.25 * kPi * cubic(z);
  if (z <= h) return u_term(a, h, z);
  return u_term(a, h, h) + 0.25 * kPi * (cubic(z) - cubic(h));
}

// O(a, b, c): the unit ball inside [0, a] x [0, b] x [0, c], a, b, c >= 0.
inline double octant_box(double a, double b, double c) {
  a = std::min(a, 1.0), b = std::min(b, 1.0), c = std::min(c, 1.0);
  if (a <= 0.0 || b <= 0.0 || c <= 0.0) return 0.0;
  const double g2 = 1.0 - a * a - b * b;
  const double z0 = std::min(c, g2 > 0.0 ? std::sqrt(g2) : 0.0);  // below z0 the disc covers the rectangle
  return a * b * z0 + (t_integral(a, c) - t_integral(a, z0)) + (t_integral(b, c) - t_integral(b, z0)) -
         0.25 * kPi * (cubic(c) - cubic(z0));
}

inline double signed_octant_box(double a, double b, double c) {
  const double s = (a < 0 ? -1.0 : 1.0) * (b < 0 ? -1.0 : 1.0) * (c < 0 ? -1.0 : 1.0);
  return s * octant_box(std::fabs(a), std::fabs(b), std::fabs(c));
}

}  // namespace sphere_box_detail

inline double sphere_volume(double r) {
  return (4.0 / 3.0) * sphere_box_detail::kPi * r * r * r;
}

// Volume of the sphere (centre c, radius r) inside the box, m^3: exact to round-off.
inline double sphere_box_volume(Vec3 c, double r, const Box &box) {
  // Entirely outside or entirely inside: no formula needed.
  const double lo[3] = {box.lo.x - c.x, box.lo.y - c.y, box.lo.z - c.z};
  const double hi[3] = {box.hi.x - c.x, box.hi.y - c.y, box.hi.z - c.z};
  bool inside = true;
  for (int k = 0; k < 3; ++k) {
    if (lo[k] >= r || hi[k] <= -r || !(hi[k] > lo[k])) return 0.0;
    inside = inside && lo[k] <= -r && hi[k] >= r;
  }
  if (inside) return sphere_volume(r);
  double d2 = 0;  // squared distance from the centre to the box
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k], -hi[k], 0.0});
    d2 += e * e;
  }
  if (d2 >= r * r) return 0.0;
  double u[2][3];  // the faces in the unit sphere's frame, clamped to [-1, 1]
  for (int k = 0; k < 3; ++k) {
    u[0][k] = std::clamp(lo[k] / r, -1.0, 1.0);
    u[1][k] = std::clamp(hi[k] / r, -1.0, 1.0);
  }
  double v = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int ix = corner & 1, iy = (corner >> 1) & 1, iz = (corner >> 2) & 1;
    const double sign = (ix + iy + iz) % 2 == 1 ? 1.0 : -1.0;  // (-1)^(3 - upper bounds)
    v += sign * sphere_box_detail::signed_octant_box(u[ix][0], u[iy][1], u[iz][2]);
  }
  return std::max(v, 0.0) * r * r * r;
}

}  // namespace fedem
