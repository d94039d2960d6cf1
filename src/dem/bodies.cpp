// DemSystem's rigid bodies (body.hpp): their faces and materials, their motion laws (prescribed
// before the forces, servos after the integration) and the loads the particles put on them.
#include <cmath>

#include "dem/dem_system.hpp"
#include "mpi/error.hpp"
#include "mpi/reduce.hpp"

namespace fedem {

namespace {

bool same_material(const Material &a, const Material &b) {
  return a.density == b.density && a.young == b.young && a.kt_kn == b.kt_kn && a.friction == b.friction &&
         a.rolling_beta == b.rolling_beta && a.rolling_eta == b.rolling_eta;
}

}  // namespace

void DemSystem::set_wall_pairs() {
  const int nm = mats_.count();
  wall_pair_.resize(walls_.size() * nm);
  // The particle is A, the wall B; the wall's material is used as given.
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (int m = 0; m < nm; ++m) wall_pair_[w * nm + m] = as_given(wall_mats_[walls_[w].material]);
  wall_sums_.assign(walls_.size() * kWallSums, ExactSum{});
  wall_terms_.clear();  // the last step's terms go with its sums
  wall_contacts_count_.assign(walls_.size(), 0);
}

int DemSystem::add_body(const std::string &name, const std::vector<Wall> &faces, const Material &material,
                        Vec3 reference) {
  return add_body(name, faces, std::vector<Material>(faces.size(), material), reference, {});
}

int DemSystem::add_body(const std::string &name, const std::vector<Wall> &faces,
                        const std::vector<Material> &materials, Vec3 reference,
                        const std::vector<int> &servo_faces) {
  if (materials.size() != faces.size())
    throw Error("add_body '" + name + "': " + std::to_string(materials.size()) + " materials for " +
                    std::to_string(faces.size()) + " faces (internal error)",
                true);
  Body b;
  b.name = name;
  b.reference = reference;
  const int index = static_cast<int>(bodies_.size());
  // Faces of one material share its entry (a single-material body adds one).
  int mat = -1;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    Wall w = faces[k];
    if (k == 0 || !same_material(materials[k], materials[k - 1])) {
      mat = static_cast<int>(wall_mats_.size());
      wall_mats_.push_back(materials[k]);
    }
    w.material = mat;
    w.body = index;
    w.velocity = Vec3{};
    b.faces.push_back(static_cast<int>(walls_.size()));
    walls_.push_back(w);
    wall_origin_.push_back(w.point);
  }
  for (int k : servo_faces) {
    if (k < 0 || k >= static_cast<int>(faces.size()))
      throw Error("add_body '" + name + "': servo face " + std::to_string(k) + " of " +
                      std::to_string(faces.size()) + " (internal error)",
                  true);
    b.servo_faces.push_back(b.faces[k]);
  }
  if (b.servo_faces.empty()) b.servo_faces = b.faces;
  bodies_.push_back(b);
  set_wall_pairs();
  need_rebuild_ = true;
  return index;
}

void DemSystem::set_body_motion(int body, const BodyMotion &motion) {
  Body &b = bodies_.at(static_cast<std::size_t>(body));
  b.motion = motion;
  b.motion_t0 = time_;
  b.motion_x0 = b.displacement;
  if (motion.kind == MotionKind::fixed) {
    b.velocity = Vec3{};
    place_faces(body, b.displacement);
  }
}

void DemSystem::shift_body(int body, Vec3 d) {
  Body &b = bodies_.at(static_cast<std::size_t>(body));
  b.displacement += d;
  b.motion_x0 += d;
  place_faces(body, b.displacement);
  need_rebuild_ = true;
}

void DemSystem::set_body_material(int body, const Material &material) {
  const int mat = static_cast<int>(wall_mats_.size());
  wall_mats_.push_back(material);
  for (int w : bodies_.at(static_cast<std::size_t>(body)).faces) walls_[w].material = mat;
  set_wall_pairs();
}

void DemSystem::place_faces(int body, Vec3 displacement) {
  const Body &b = bodies_[body];
  for (int w : b.faces) {
    walls_[w].point = wall_origin_[w] + displacement;
    walls_[w].velocity = b.velocity;
  }
}

void DemSystem::move_prescribed_bodies() {
  // The law's position now, and the velocity that reaches the next step's position: the faces'
  // contact velocity over this step.
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    Body &b = bodies_[k];
    if (b.motion.kind != MotionKind::prescribed) continue;
    const BodyMotion &m = b.motion;
    auto at = [&](double t) {
      const double tau = t - b.motion_t0, s = std::sin(2.0 * 3.14159265358979323846 * m.frequency * tau);
      return b.motion_x0 + tau * m.velocity + s * m.amplitude;
    };
    b.displacement = at(time_);
    b.velocity = (1.0 / dt_) * (at(time_ + dt_) - b.displacement);
    place_faces(static_cast<int>(k), b.displacement);
  }
}

void DemSystem::move_servo_bodies() {
  // One reduction for every servo body: force (3), moment (3), stiffness of its faces' contacts.
  std::vector<int> &servo = servo_bodies_;
  servo.clear();
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k].motion.kind == MotionKind::servo) servo.push_back(static_cast<int>(k));
  if (servo.empty()) return;
  std::vector<ExactSum> &sums = servo_sums_;
  sums.assign(servo.size() * kWallSums, ExactSum{});
  for (std::size_t s = 0; s < servo.size(); ++s)
    for (int w : bodies_[servo[s]].servo_faces)
      for (int c = 0; c < kWallSums; ++c) sums[s * kWallSums + c].add(wall_sums_[w * kWallSums + c]);
  sum_over_ranks(comm_, sums.data(), static_cast<int>(sums.size()));
  for (std::size_t s = 0; s < servo.size(); ++s) {
    Body &b = bodies_[servo[s]];
    const BodyMotion &m = b.motion;
    BodyLoad l;
    l.force = {sums[s * kWallSums].value(), sums[s * kWallSums + 1].value(), sums[s * kWallSums + 2].value()};
    l.stiffness = sums[s * kWallSums + 6].value();
    // dz = gain (target - sigma) A / K along the axis, at most max_step; with no contact, max_step.
    const double sigma = b.servo_pressure(l);
    b.servo_sigma = sigma;
    double dz = l.stiffness > 0 ? m.gain * (m.target - sigma) * m.area / l.stiffness : m.max_step;
    dz = std::max(-m.max_step, std::min(m.max_step, dz));
    b.velocity = (dz / dt_) * m.axis;
    b.displacement += dz * m.axis;
    if (m.velocity.x != 0 || m.velocity.y != 0 || m.velocity.z != 0) {
      b.velocity += m.velocity;
      b.displacement += dt_ * m.velocity;
    }
    place_faces(servo[s], b.displacement);
  }
}

BodyLoad DemSystem::body_load(int k, bool servo_faces) const {
  finish_wall_sums();
  const Body &b = bodies_.at(static_cast<std::size_t>(k));
  ExactSum s[kWallSums];
  std::int64_t n = 0;
  for (int w : servo_faces ? b.servo_faces : b.faces) {
    for (int c = 0; c < kWallSums; ++c) s[c].add(wall_sums_[w * kWallSums + c]);
    n += wall_contacts_count_[w];
  }
  sum_over_ranks(comm_, s, kWallSums);
  BodyLoad l;
  l.force = {s[0].value(), s[1].value(), s[2].value()};
  l.moment = {s[3].value(), s[4].value(), s[5].value()};
  l.stiffness = s[6].value();
  l.contacts = global_sum(comm_, n);
  return l;
}

}  // namespace fedem
