#include "dem/particle_store.hpp"

namespace fedem {

template <class T>
static void permute_array(std::vector<T> &a, std::vector<T> &tmp, const std::vector<std::size_t> &perm) {
  tmp.resize(a.size());
  const std::size_t n = perm.size();
  for (std::size_t k = 0; k < n; ++k) tmp[k] = a[perm[k]];
  for (std::size_t k = n; k < a.size(); ++k) tmp[k] = a[k];
  a.swap(tmp);
}

void ParticleStore::permute(const std::vector<std::size_t> &perm, ParticleStore &s) {
  permute_array(gid, s.gid, perm);
  permute_array(mat, s.mat, perm);
  permute_array(r, s.r, perm);
  permute_array(inv_mass, s.inv_mass, perm);
  permute_array(inv_inertia, s.inv_inertia, perm);
  permute_array(x, s.x, perm);
  permute_array(v, s.v, perm);
  permute_array(w, s.w, perm);
  permute_array(f, s.f, perm);
  permute_array(t, s.t, perm);
  permute_array(x_ref, s.x_ref, perm);
  permute_array(x_build, s.x_build, perm);
}

}  // namespace fedem
