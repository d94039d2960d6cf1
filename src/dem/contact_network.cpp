#include "dem/contact_network.hpp"

namespace fedem {

std::int64_t write_contact_datasets(Hdf5Writer &h5, MPI_Comm comm, const std::vector<PairContact> &contacts) {
  const std::size_t n = contacts.size();
  std::int64_t first = 0, mine = static_cast<std::int64_t>(n);
  MPI_Exscan(&mine, &first, 1, MPI_INT64_T, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) first = 0;  // MPI_Exscan leaves rank 0's result undefined
  std::vector<std::int64_t> ids(2 * n), cells(2 * n);
  std::vector<double> fn(n), ft(3 * n), points(6 * n);
  auto put = [](std::vector<double> &v, std::size_t at, Vec3 a) {
    v[at] = a.x;
    v[at + 1] = a.y;
    v[at + 2] = a.z;
  };
  for (std::size_t c = 0; c < n; ++c) {
    const PairContact &p = contacts[c];
    ids[2 * c] = p.id_a;
    ids[2 * c + 1] = p.id_b;
    fn[c] = p.fn;
    put(ft, 3 * c, p.ft);
    put(points, 6 * c, p.xa);
    put(points, 6 * c + 3, p.xb);
    cells[2 * c] = 2 * (first + static_cast<std::int64_t>(c));
    cells[2 * c + 1] = cells[2 * c] + 1;
  }
  const std::int64_t total = h5.write("contact_ids", ids, 2);
  h5.write("contact_fn", fn);
  h5.write("contact_ft", ft, 3);
  h5.write("contact_points", points, 3);
  h5.write("contact_cells", cells, 2);
  return total;
}

std::string contact_network_grid(const std::string &name, const std::string &file, std::int64_t contacts,
                                 const double *time) {
  return xdmf_lines_grid(name, file, contacts, "contact_points", "contact_cells",
                         {{"normal_force", "contact_fn", 1}, {"tangential_force", "contact_ft", 3}}, time);
}

}  // namespace fedem
