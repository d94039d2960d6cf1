// Planar walls with their own material (model.md section 1, "Walls and rigid bodies").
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

// Sphere-wall contact: the particle is A, the wall B; Eq. 5 with the particle's radius on the wall
// side ([ours], as for facets), no rolling resistance at walls [ours]. False (and history reset)
// when the sphere does not touch the plane.
inline bool sphere_wall(const PairMaterial &m, const Wall &wall, Vec3 x, Vec3 v, Vec3 w, double r, double dt,
                        Vec3 &ft_history, WallForce &out) {
  const double gap = dot(x - wall.point, wall.normal);
  const double dn = r - gap;
  if (dn <= 0.0) {  // few wall candidates: a plain branch
    ft_history = Vec3{};
    return false;
  }
  const Vec3 n = -wall.normal;  // from the particle towards the wall
  const double la = r - 0.5 * dn;
  const Vec3 vrel = wall.velocity - (v + cross(w, la * n));
  const double kn = normal_stiffness(m.young_a, r, m.young_b, r);
  const double kt = m.kt_kn * kn;
  const double twist = 0.5 * dt * dot(n, w);
  const FrictionalForce f = frictional_contact(n, dn, vrel, kn, kt, m.friction, dt, twist, ft_history);
  out.force = -(f.fn * n + f.ft);
  out.torque = cross(la * n, out.force);
  out.fn = f.fn;
  return true;
}

}  // namespace fedem
