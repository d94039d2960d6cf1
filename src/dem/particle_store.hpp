// Spheres as a structure of arrays with 64-bit global ids.
//
// Layout: owned particles first, [0, n_owned), then ghosts, [n_owned, size()) (copies of the
// neighbouring slabs' particles, refreshed every step). Every array has size() entries; the
// per-step force arrays of ghosts are scratch and never read back.
// Memory: 8 (gid) + 4 (mat) + 3*8 (r, 1/m, 1/I) + 7*24 (x, v, w, f, t, x_ref, x_build) = 204 B per
// particle; the neighbour list adds 66 B per pair (ids, stiffness, material pair, history).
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
  std::vector<Vec3> x_build;  // position at the last neighbour rebuild (m)
  std::size_t n_owned = 0;

  std::size_t size() const { return gid.size(); }

  void resize(std::size_t n) {
    gid.resize(n);
    mat.resize(n);
    r.resize(n);
    inv_mass.resize(n);
    inv_inertia.resize(n);
    x.resize(n);
    v.resize(n);
    w.resize(n);
    f.resize(n);
    t.resize(n);
    x_ref.resize(n);
    x_build.resize(n);
  }

  void reserve(std::size_t n) {
    for (auto *a : {&r, &inv_mass, &inv_inertia}) a->reserve(n);
    for (auto *a : {&x, &v, &w, &f, &t, &x_ref, &x_build}) a->reserve(n);
    gid.reserve(n);
    mat.reserve(n);
  }

  // Copies entry `from` into entry `to` (both must exist).
  void copy(std::size_t from, std::size_t to) {
    gid[to] = gid[from];
    mat[to] = mat[from];
    r[to] = r[from];
    inv_mass[to] = inv_mass[from];
    inv_inertia[to] = inv_inertia[from];
    x[to] = x[from];
    v[to] = v[from];
    w[to] = w[from];
    f[to] = f[from];
    t[to] = t[from];
    x_ref[to] = x_ref[from];
    x_build[to] = x_build[from];
  }

  // Reorders entries [0, perm.size()) so that new entry k is old entry perm[k], one array at a
  // time through `buffer` (reused between calls: no allocation once sizes have settled).
  void permute(const std::vector<std::size_t> &perm, std::vector<char> &buffer);
};

}  // namespace fedem
