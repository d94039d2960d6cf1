#include "dem/particle_store.hpp"

#include <cstring>

namespace fedem {

template <class T>
static void permute_array(std::vector<T> &a, std::vector<char> &buffer,
                          const std::vector<std::size_t> &perm) {
  const std::size_t n = perm.size();
  buffer.resize(n * sizeof(T));
  T *tmp = reinterpret_cast<T *>(buffer.data());
  for (std::size_t k = 0; k < n; ++k) tmp[k] = a[perm[k]];
  std::memcpy(static_cast<void *>(a.data()), tmp, n * sizeof(T));
}

void ParticleStore::permute(const std::vector<std::size_t> &perm, std::vector<char> &buffer) {
  for_each_field([&](auto &a) { permute_array(a, buffer, perm); });
}

}  // namespace fedem
