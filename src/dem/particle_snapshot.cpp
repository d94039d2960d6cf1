#include "dem/particle_snapshot.hpp"

#include <cstdio>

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
  std::vector<double> pos(3 * n), vel(3 * n), spin(3 * n), disp(3 * n), rad(n);
  std::vector<std::int64_t> id(n);
  std::vector<int> mat(n), owner(n, rank);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = ps.x[i] - ps.x_ref[i];
    const Vec3 *src[4] = {&ps.x[i], &ps.v[i], &ps.w[i], &d};
    std::vector<double> *dst[4] = {&pos, &vel, &spin, &disp};
    for (int k = 0; k < 4; ++k) {
      (*dst[k])[3 * i] = src[k]->x;
      (*dst[k])[3 * i + 1] = src[k]->y;
      (*dst[k])[3 * i + 2] = src[k]->z;
    }
    rad[i] = ps.r[i];
    id[i] = ps.gid[i];
    mat[i] = ps.mat[i];
  }
  const auto contacts = dem.contacts();
  std::vector<std::int64_t> cid(2 * contacts.size());
  std::vector<double> branch(3 * contacts.size()), fn(contacts.size()), ft(3 * contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    cid[2 * c] = contacts[c].id_a;
    cid[2 * c + 1] = contacts[c].id_b;
    branch[3 * c] = contacts[c].branch.x;
    branch[3 * c + 1] = contacts[c].branch.y;
    branch[3 * c + 2] = contacts[c].branch.z;
    fn[c] = contacts[c].fn;
    ft[3 * c] = contacts[c].ft.x;
    ft[3 * c + 1] = contacts[c].ft.y;
    ft[3 * c + 2] = contacts[c].ft.z;
  }
  char name[64];
  std::snprintf(name, sizeof name, "particles_%09lld.h5", static_cast<long long>(dem.step_count()));
  Hdf5Writer h5(dem.comm(), dir_ + "/" + name);
  const long long np = h5.write("position", pos, 3);
  h5.write("radius", rad);
  h5.write("velocity", vel, 3);
  h5.write("angular_velocity", spin, 3);
  h5.write("displacement", disp, 3);
  h5.write("id", id);
  h5.write("material", mat);
  h5.write("rank", owner);
  const long long nc = h5.write("contact_ids", cid, 2);
  h5.write("contact_branch", branch, 3);
  h5.write("contact_fn", fn);
  h5.write("contact_ft", ft, 3);
  h5.attribute("time", dem.time());
  h5.attribute("step", static_cast<double>(dem.step_count()));
  h5.close();
  written_.push_back({name, dem.time(), np, nc});
  if (rank != 0) return;
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto &e : written_) {
    const std::string n_s = std::to_string(e.particles);
    auto attr = [&](const char *aname, const char *type, int width, const char *num, int prec) {
      std::string dims = width == 1 ? n_s : n_s + " " + std::to_string(width);
      return std::string("  <Attribute Name=\"") + aname + "\" AttributeType=\"" + type +
             "\" Center=\"Node\">\n" + "   <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + num +
             "\" Precision=\"" + std::to_string(prec) + "\" Format=\"HDF\">" + e.file + ":/" + aname +
             "</DataItem>\n  </Attribute>\n";
    };
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", e.time);
    x += " <Grid Name=\"" + e.file + "\" GridType=\"Uniform\">\n  <Time Value=\"" + t + "\"/>\n";
    x += "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n_s + "\"/>\n";
    x += "  <Geometry GeometryType=\"XYZ\">\n   <DataItem Dimensions=\"" + n_s +
         " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + e.file +
         ":/position</DataItem>\n  </Geometry>\n";
    x += attr("radius", "Scalar", 1, "Float", 8);
    x += attr("velocity", "Vector", 3, "Float", 8);
    x += attr("angular_velocity", "Vector", 3, "Float", 8);
    x += attr("displacement", "Vector", 3, "Float", 8);
    x += attr("id", "Scalar", 1, "Int", 8);
    x += attr("material", "Scalar", 1, "Int", 4);
    x += attr("rank", "Scalar", 1, "Int", 4);
    x += " </Grid>\n";
  }
  x += "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomic(dir_ + "/particles.xdmf", x);
}

}  // namespace fedem
