// Planar walls with their own material (docs/model.md section 1.3).
#pragma once
#include <string>

#include "dem/contact_law.hpp"

namespace fedem {

struct Wall {
  std::string name;  // e.g. "z0" for the floor of the box
  Vec3 point;        // a point of the plane, m
  Vec3 normal;       // unit normal pointing into the domain
  Vec3 velocity;     // m/s (rigid translation)
  int material = 0;  // index into the wall material list
};

struct WallForce {
  Vec3 force;   // on the particle, N (the wall gets the opposite)
  Vec3 torque;  // on the particle, N m
  double fn;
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
}

// Sphere-wall contact (the particle is A, the wall B). False (and history reset) when the sphere
// does not touch the plane.
inline bool sphere_wall(const PairMaterial &m, const Wall &wall, Vec3 x, Vec3 v, Vec3 w, double r, double dt,
                        Vec3 &ft_history, WallForce &out) {
  const double dn = r - dot(x - wall.point, wall.normal);
  if (dn <= 0.0) {  // few wall candidates: a plain branch
    ft_history = Vec3{};
    return false;
  }
  sphere_surface(m, -wall.normal, dn, v, w, r, wall.velocity, dt, ft_history, out);
  return true;
}

}  // namespace fedem
