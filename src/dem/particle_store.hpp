// Spheres as a structure of arrays with 64-bit global ids.
//
// Layout: owned particles first, [0, n_owned), then ghosts, [n_owned, size()) (copies of the
// neighbouring slabs' particles, refreshed every step). Every array has size() entries; the
// per-step force arrays of ghosts are scratch and never read back.
// Memory: 8 (gid) + 4 (mat) + 3*8 (r, 1/m, 1/I) + 8*24 (x, v, w, f, t, x_ref, rot, x_build) = 228 B
// per particle; the neighbour list adds 67 B per pair (pair_list.hpp: ids, stiffness, material pair,
// history, live flag) and the contact records 56 B per record (contact_records.hpp).
#pragma once
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

struct ParticleStore {
  std::vector<std::int64_t> gid;
  std::vector<int> mat;
  std::vector<double> r, inv_mass, inv_inertia;
  std::vector<Vec3> x, v, w;  // position (m), velocity at the half step (m/s), spin (rad/s)
  std::vector<Vec3> f, t;     // net force (N) and torque (N m) of the current step
  std::vector<Vec3> x_ref;    // reference position for displacement output (m)
  // Rotation since the same reference (rad): the spin integrated over time, sum of w dt. Its
  // component about an axis is the angle turned about that axis (the y one in a shear along x);
  // for rotations about changing axes it is the path's sum, not a finite rotation.
  std::vector<Vec3> rot;
  std::vector<Vec3> x_build;  // position at the last neighbour rebuild (m)
  std::size_t n_owned = 0;

  std::size_t size() const { return gid.size(); }

  // Every per-particle array above, in one list: resize, reserve, copy, permute and the engine's
  // memory count visit them through it, so a new per-particle field is one line here (and its
  // declaration). `f` is called with each array in turn.
  template <class F>
  void for_each_field(F &&f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F &&f) const {
    fields(*this, f);
  }

  void resize(std::size_t n) {
    for_each_field([n](auto &a) { a.resize(n); });
  }
  void reserve(std::size_t n) {
    for_each_field([n](auto &a) { a.reserve(n); });
  }
  // Copies entry `from` into entry `to` (both must exist).
  void copy(std::size_t from, std::size_t to) {
    for_each_field([from, to](auto &a) { a[to] = a[from]; });
  }

  // Bytes held by the arrays (their capacities).
  std::size_t bytes() const {
    std::size_t b = 0;
    for_each_field([&b](const auto &a) { b += a.capacity() * sizeof(a[0]); });
    return b;
  }

  // Reorders entries [0, perm.size()) so that new entry k is old entry perm[k], one array at a
  // time through `buffer` (reused between calls: no allocation once sizes have settled).
  void permute(const std::vector<std::size_t> &perm, std::vector<char> &buffer);

 private:
  template <class Store, class F>
  static void fields(Store &s, F &f) {
    f(s.gid), f(s.mat), f(s.r), f(s.inv_mass), f(s.inv_inertia), f(s.x), f(s.v), f(s.w), f(s.f), f(s.t),
        f(s.x_ref), f(s.rot), f(s.x_build);
  }
};

}  // namespace fedem
