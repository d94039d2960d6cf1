// Rigid bodies the particles touch (docs/design.md): a body is a set
// of faces (wall.hpp: planes, rectangles, cuboids) moved as one by a motion law, with its own
// contact material (used as given, not mixed with the particles'), and reports the resultant
// force and moment the particles exert on it every step. The container walls, the packing's
// shaking box, the strip footing, the shear box halves and its platen are bodies.
//
// Motion laws (the body translates; it does not rotate):
//   fixed       stays where it is;
//   prescribed  x(t) = x0 + velocity (t - t0) + amplitude sin(2 pi frequency (t - t0)), from the
//               position x0 it had when the law was set at time t0 (shaking, a constant rate);
//   servo       stress control along a unit `axis` (the direction in which the body pushes into
//               the particles): with sigma = -(force of the particles on the body) . axis / area
//               and K the sum of the normal stiffnesses of its contacts, each step the body moves
//               by dz = gain (target - sigma) area / K along the axis, |dz| <= max_step
//               (docs/model.md: the footing's servo; with no contact it advances by max_step);
//               `velocity`, if not zero, is a drift added to that motion (the direct-shear
//               platen follows the upper box half across while it holds the normal stress).
// The motion is the same on every rank (bodies are replicated; the resultants are exact sums), so
// a servo follows the same path at any rank count.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

enum class MotionKind : int { fixed = 0, prescribed = 1, servo = 2 };

struct BodyMotion {
  MotionKind kind = MotionKind::fixed;
  // prescribed; servo: a drift added to the servo's motion
  Vec3 velocity;         // m/s
  Vec3 amplitude;        // m
  double frequency = 0;  // Hz
  // servo
  Vec3 axis{0, 0, -1};
  double target = 0;    // Pa
  double area = 0;      // m^2
  double gain = 0.5;    // -
  double max_step = 0;  // m per DE step
};

// What the particles did to a body in the last step (sums over all ranks).
struct BodyLoad {
  Vec3 force;            // on the body, N
  Vec3 moment;           // about the body's reference point, N m
  double stiffness = 0;  // sum of the normal stiffnesses of its contacts, N/m
  std::int64_t contacts = 0;
};

struct Body {
  std::string name;
  std::vector<int> faces;        // indices into the DEM's walls
  std::vector<int> servo_faces;  // the faces whose load a servo sees (a subset of faces)
  Vec3 reference;                // the point moments are taken about, where the body was defined (m)
  Vec3 displacement;             // of the body since it was defined (m)
  Vec3 velocity;                 // m/s, the faces' contact velocity
  BodyMotion motion;
  double motion_t0 = 0;        // s: when the motion law was set
  Vec3 motion_x0;              // displacement then (m)
  Vec3 displacement_at_build;  // at the last neighbour rebuild (the rebuild trigger)
  bool active = true;
  double servo_sigma = 0;  // servo: the pressure it saw in the last step (Pa; no reduction to read)
  // The pressure the servo sees (Pa), from the last step's load (0 for other laws).
  double servo_pressure(const BodyLoad &l) const {
    return motion.area > 0 ? -dot(l.force, motion.axis) / motion.area : 0.0;
  }
};

}  // namespace fedem
