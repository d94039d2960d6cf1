#include "dem/particle_snapshot.hpp"

#include <cstdio>

#include "dem/contact_network.hpp"
#include "io/hdf5_file.hpp"
#include "io/json.hpp"
#include "io/snapshot_series.hpp"

namespace fedem {

void ParticleSnapshots::resume(MPI_Comm comm, std::int64_t step) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  written_.clear();
  if (rank != 0) return;  // rank 0 alone writes the XDMF file
  for (const SnapshotFile &f : existing_snapshots(dir_, "particles", step, "position", "contact_ids"))
    written_.push_back(
        {f.file, f.time, static_cast<long long>(f.rows[0]), static_cast<long long>(f.rows[1])});
}

void ParticleSnapshots::write(DemSystem &dem) {
  const ParticleStore &ps = dem.particles();
  const std::size_t n = ps.n_owned;
  int rank = 0;
  MPI_Comm_rank(dem.comm(), &rank);
  std::vector<double> pos(3 * n), vel(3 * n), spin(3 * n), disp(3 * n), rot(3 * n), rad(n);
  std::vector<std::int64_t> id(n);
  std::vector<int> mat(n), owner(n, rank);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = ps.x[i] - ps.x_ref[i];
    const Vec3 *src[5] = {&ps.x[i], &ps.v[i], &ps.w[i], &d, &ps.rot[i]};
    std::vector<double> *dst[5] = {&pos, &vel, &spin, &disp, &rot};
    for (int k = 0; k < 5; ++k) {
      (*dst[k])[3 * i] = src[k]->x;
      (*dst[k])[3 * i + 1] = src[k]->y;
      (*dst[k])[3 * i + 2] = src[k]->z;
    }
    rad[i] = ps.r[i];
    id[i] = ps.gid[i];
    mat[i] = ps.mat[i];
  }
  char name[64];
  std::snprintf(name, sizeof name, "particles_%09lld.h5", static_cast<long long>(dem.step_count()));
  Hdf5Writer h5(dem.comm(), dir_ + "/" + name);
  const long long np = h5.write("position", pos, 3);
  h5.write("radius", rad);
  h5.write("velocity", vel, 3);
  h5.write("angular_velocity", spin, 3);
  h5.write("displacement", disp, 3);
  h5.write("rotation", rot, 3);
  h5.write("id", id);
  h5.write("material", mat);
  h5.write("rank", owner);
  const long long nc = write_contact_datasets(h5, dem.comm(), measured_contacts(dem).pairs);
  h5.attribute("time", dem.time());
  h5.attribute("step", static_cast<double>(dem.step_count()));
  h5.close();
  written_.push_back({name, dem.time(), np, nc});
  if (rank != 0) return;
  const std::vector<XdmfField> fields{{"radius", "radius", 1},
                                      {"velocity", "velocity", 3},
                                      {"angular_velocity", "angular_velocity", 3},
                                      {"displacement", "displacement", 3},
                                      {"rotation", "rotation", 3},
                                      {"id", "id", 1, true, 8},
                                      {"material", "material", 1, true, 4},
                                      {"rank", "rank", 1, true, 4}};
  std::string x, lines;
  for (const auto &e : written_) {
    x += xdmf_points_grid(e.file, e.file, e.particles, "position", fields, &e.time);
    // The network beside the particles (a snapshot without contacts has no lines to show).
    if (e.contacts > 0) lines += contact_network_grid(e.file, e.file, e.contacts, &e.time);
  }
  write_file_atomic(dir_ + "/particles.xdmf", xdmf_document("particles", x, true));
  write_file_atomic(dir_ + "/contacts.xdmf", xdmf_document("contacts", lines, true));
}

}  // namespace fedem
