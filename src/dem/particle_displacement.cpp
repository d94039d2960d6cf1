#include "dem/particle_displacement.hpp"

#include <algorithm>
#include <numeric>

#include "mpi/all_to_all.hpp"
#include "mpi/bit_cast.hpp"
#include "mpi/sort_owners.hpp"

namespace fedem {

ParticleRows particle_rows_by_id(const DemSystem &dem) {
  const ParticleStore &ps = dem.particles();
  const std::size_t n = ps.n_owned;
  constexpr int kRow = 11;  // id bits, radius, x, x_ref, rot
  std::vector<double> rows;
  rows.reserve(kRow * n);
  for (std::size_t i = 0; i < n; ++i)
    for (double v : {bits_as_double(ps.gid[i]), ps.r[i], ps.x[i].x, ps.x[i].y, ps.x[i].z, ps.x_ref[i].x,
                     ps.x_ref[i].y, ps.x_ref[i].z, ps.rot[i].x, ps.rot[i].y, ps.rot[i].z})
      rows.push_back(v);
  int size = 1;
  MPI_Comm_size(dem.comm(), &size);
  if (size > 1) {
    const std::vector<std::int64_t> ids(ps.gid.begin(), ps.gid.begin() + n);
    const std::vector<int> dest = key_owners(dem.comm(), ids);
    std::vector<int> counts(size, 0), at(size, 0);
    for (std::size_t k = 0; k < n; ++k) counts[dest[k]] += kRow;
    for (int r = 1; r < size; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<double> send(rows.size());
    for (std::size_t k = 0; k < n; ++k) {
      std::copy(&rows[kRow * k], &rows[kRow * k] + kRow, &send[at[dest[k]]]);
      at[dest[k]] += kRow;
    }
    rows = exchange_all(dem.comm(), send, counts);
  }
  const std::size_t m = rows.size() / kRow;
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bits_as_int64(rows[kRow * a]) < bits_as_int64(rows[kRow * b]);
  });
  ParticleRows out;
  out.id.resize(m);
  out.radius.resize(m);
  out.x.resize(m);
  out.x_ref.resize(m);
  out.rot.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double *p = &rows[kRow * order[k]];
    out.id[k] = bits_as_int64(p[0]);
    out.radius[k] = p[1];
    out.x[k] = {p[2], p[3], p[4]};
    out.x_ref[k] = {p[5], p[6], p[7]};
    out.rot[k] = {p[8], p[9], p[10]};
  }
  return out;
}

}  // namespace fedem
