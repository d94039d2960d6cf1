// The faces particles touch on rigid bodies (docs/model.md section 1.3): an
// infinite plane (a box wall), a one-sided rectangle (a plate: a shear-box wall, a packing mould
// wall) or a solid axis-aligned cuboid (the strip footing). Each face belongs to a body (body.hpp)
// that moves it; the contact uses the body's material as given.
#pragma once
#include <cmath>
#include <limits>
#include <string>

#include "dem/contact_law.hpp"

namespace fedem {

enum class FaceShape : int { plane = 0, rectangle = 1, cuboid = 2 };
// Which part of a cuboid a face is (the footing as a plate: its base rough, the rest smooth, each
// its own face with its own material and its own force sums): `whole`, or split by the centre's
// height against the bottom plane: `base` (centres below it: the bottom face with its edges and
// corners) and `above_base` (the sides and the top). The two parts of one cuboid never both touch a
// particle.
enum class CuboidPart : int { whole = 0, base = 1, above_base = 2 };

struct Wall {
  std::string name;  // e.g. "z0" for the floor of the box, "footing"
  // plane: a point of the plane; rectangle and cuboid: the centre. Current position (m).
  Vec3 point;
  // plane and rectangle: unit normal pointing to the particles' side (into the domain).
  Vec3 normal;
  Vec3 velocity;     // m/s (rigid translation of the body)
  int material = 0;  // index into the wall material list
  FaceShape shape = FaceShape::plane;
  // rectangle: unit axis in its plane; the other in-plane axis is normal x axis_u.
  Vec3 axis_u;
  // rectangle: half sizes along axis_u and along normal x axis_u (x, y); cuboid: half sizes along
  // the coordinate axes (m).
  Vec3 half;
  int body = -1;  // the body it belongs to
  bool active = true;
  CuboidPart part = CuboidPart::whole;  // cuboid: the part this face is
};

// The face's surface as a particle centre sees it: `distance` from the centre to the closest
// point of the surface (negative inside a cuboid) and `n`, the unit normal from the centre towards
// that point. A centre behind a one-sided rectangle is at infinite distance, and so is a centre
// in the other part of a split cuboid (face_reach ignores the split: the neighbour list's
// candidates, which must hold a particle that crosses from one part to the other).
struct FaceGap {
  double distance;
  Vec3 n;
};

inline FaceGap face_reach(const Wall &w, Vec3 x);

inline FaceGap face_gap(const Wall &w, Vec3 x) {
  if (w.shape == FaceShape::cuboid && w.part != CuboidPart::whole) {
    const bool below = x.z - w.point.z < -w.half.z;
    if (below != (w.part == CuboidPart::base))
      return {std::numeric_limits<double>::infinity(), Vec3{0, 0, 1}};
  }
  return face_reach(w, x);
}

inline FaceGap face_reach(const Wall &w, Vec3 x) {
  const Vec3 d = x - w.point;
  if (w.shape == FaceShape::plane) return {dot(d, w.normal), -w.normal};
  if (w.shape == FaceShape::rectangle) {
    const double h = dot(d, w.normal);
    if (h < 0) return {std::numeric_limits<double>::infinity(), -w.normal};
    const Vec3 axis_v = cross(w.normal, w.axis_u);
    const double a = dot(d, w.axis_u), b = dot(d, axis_v);
    const double ea = std::fabs(a) - w.half.x, eb = std::fabs(b) - w.half.y;
    if (ea <= 0 && eb <= 0) return {h, -w.normal};  // over the face: the plane's exact terms
    const Vec3 q = w.point + std::max(-w.half.x, std::min(w.half.x, a)) * w.axis_u +
                   std::max(-w.half.y, std::min(w.half.y, b)) * axis_v;
    const Vec3 e = x - q;
    const double len = norm(e);
    return {len, len > 0 ? (-1.0 / len) * e : -w.normal};
  }
  // Cuboid: beyond one face, the plane's terms; beyond an edge or a corner, the closest point;
  // inside (a centre that crossed the surface), the face of least penetration.
  const double ex = std::fabs(d.x) - w.half.x, ey = std::fabs(d.y) - w.half.y, ez = std::fabs(d.z) - w.half.z;
  auto axis = [](int k, double s) {
    Vec3 v;
    (k == 0 ? v.x : k == 1 ? v.y : v.z) = s < 0 ? 1.0 : -1.0;  // from the centre towards the box
    return v;
  };
  const int outside = (ex > 0) + (ey > 0) + (ez > 0);
  if (outside == 0) {
    const int k = ex >= ey && ex >= ez ? 0 : (ey >= ez ? 1 : 2);
    return {k == 0 ? ex : k == 1 ? ey : ez, axis(k, k == 0 ? d.x : k == 1 ? d.y : d.z)};
  }
  if (outside == 1) {
    const int k = ex > 0 ? 0 : (ey > 0 ? 1 : 2);
    return {k == 0 ? ex : k == 1 ? ey : ez, axis(k, k == 0 ? d.x : k == 1 ? d.y : d.z)};
  }
  const Vec3 e{ex > 0 ? (d.x > 0 ? ex : -ex) : 0.0, ey > 0 ? (d.y > 0 ? ey : -ey) : 0.0,
               ez > 0 ? (d.z > 0 ? ez : -ez) : 0.0};
  const double len = norm(e);
  return {len, (-1.0 / len) * e};
}

struct WallForce {
  Vec3 force;   // on the particle, N (the wall gets the opposite)
  Vec3 torque;  // on the particle, N m
  double fn;
  double kn;     // normal stiffness of the contact, N/m
  Vec3 contact;  // contact point (the middle of the overlap), m
};

// A sphere against a rigid surface (a wall, an interface facet): n is the unit normal from the
// particle's centre towards the contact, dn the overlap, surface_velocity the surface's velocity at
// the contact (m/s). Eq. 4-7 with Eq. 5 using the particle's radius on the surface side ([ours]),
// no rolling resistance ([ours]); the lever arm reaches the middle of the overlap, as for pairs.
// Returns the force and torque on the particle; the surface gets -out.force.
inline void sphere_surface(const PairMaterial &m, Vec3 n, double dn, Vec3 v, Vec3 w, double r,
                           Vec3 surface_velocity, double dt, Vec3 &ft_history, WallForce &out) {
  const double la = r - 0.5 * dn;
  const Vec3 vrel = surface_velocity - (v + cross(w, la * n));
  const double kn = normal_stiffness(m.young_a, r, m.young_b, r);
  const double kt = m.kt_kn * kn;
  const double twist = 0.5 * dt * dot(n, w);
  const FrictionalForce f = frictional_contact(n, dn, vrel, kn, kt, m.friction, dt, twist, ft_history);
  out.force = -(f.fn * n + f.ft);
  out.torque = cross(la * n, out.force);
  out.fn = f.fn;
  out.kn = kn;
}

// Sphere-face contact (the particle is A, the face B). False (and history reset) when the sphere
// does not touch the face.
inline bool sphere_wall(const PairMaterial &m, const Wall &wall, Vec3 x, Vec3 v, Vec3 w, double r, double dt,
                        Vec3 &ft_history, WallForce &out) {
  const FaceGap g = face_gap(wall, x);
  const double dn = r - g.distance;
  if (!(dn > 0.0)) {  // few wall candidates: a plain branch
    ft_history = Vec3{};
    return false;
  }
  sphere_surface(m, g.n, dn, v, w, r, wall.velocity, dt, ft_history, out);
  out.contact = x + (r - 0.5 * dn) * g.n;
  return true;
}

}  // namespace fedem
