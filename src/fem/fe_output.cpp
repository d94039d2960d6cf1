#include "fem/fe_output.hpp"

#include <cstdio>

#include "io/hdf5_file.hpp"
#include "io/json.hpp"
#include "io/snapshot_series.hpp"
#include "mpi/error.hpp"

namespace fedem {

void FeOutput::resume(MPI_Comm comm, std::int64_t step) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  written_.clear();
  if (rank != 0) return;  // rank 0 alone writes the XDMF file
  for (const SnapshotFile &f : existing_snapshots(dir_, name_, step, "node_position", "connectivity"))
    written_.push_back({f.file, f.time, f.rows[0], f.rows[1]});
}

void FeOutput::write(const FeModel &model, double time, std::int64_t step) {
  const FeMesh &mesh = model.mesh();
  int rank = 0;
  MPI_Comm_rank(model.comm(), &rank);
  std::vector<double> x, pos, disp;
  std::vector<std::int64_t> node_id, conn, cell_id;
  std::vector<int> group, active, owner;
  std::vector<double> sxx, vm;
  model.current_positions(x);
  std::string bad;
  PetscInt first = -1;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v) {
    if (!mesh.owned(v)) continue;
    // Rows must follow PETSc's numbering for the connectivity to index them.
    if (first < 0) first = mesh.node_global_index(v);
    if (mesh.node_global_index(v) != first + static_cast<PetscInt>(node_id.size()) && bad.empty())
      bad = "FE output: owned nodes are not numbered contiguously";
    for (int i = 0; i < 3; ++i) {
      pos.push_back(mesh.reference_position(v)[i]);
      disp.push_back(x[3 * v + i] - mesh.reference_position(v)[i]);
    }
    node_id.push_back(mesh.node_id(v));
  }
  check_collective(model.comm(), bad);
  const std::vector<hex8::Stress> stress = model.element_stress();
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    for (int a = 0; a < 8; ++a) conn.push_back(mesh.node_global_index(mesh.cell_nodes(c)[a]));
    cell_id.push_back(mesh.cell_id(c));
    group.push_back(mesh.cell_group(c));
    active.push_back(model.cell_active(c) ? 1 : 0);
    owner.push_back(rank);
    sxx.push_back(stress[c].sxx);
    vm.push_back(stress[c].von_mises);
  }
  char name[96];
  std::snprintf(name, sizeof name, "%s_%09lld.h5", name_.c_str(), static_cast<long long>(step));
  Hdf5Writer h5(model.comm(), dir_ + "/" + name);
  const std::int64_t nn = h5.write("node_position", pos, 3);
  h5.write("displacement", disp, 3);
  h5.write("node_id", node_id);
  const std::int64_t nc = h5.write("connectivity", conn, 8);
  h5.write("cell_id", cell_id);
  h5.write("group", group);
  h5.write("active", active);
  h5.write("rank", owner);
  h5.write("sxx", sxx);
  h5.write("von_mises", vm);
  h5.attribute("time", time);
  h5.attribute("step", static_cast<double>(step));
  h5.close();
  written_.push_back({name, time, nn, nc});
  if (rank != 0) return;

  std::string s =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"" +
      name_ + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry &e : written_) {
    const std::string n = std::to_string(e.nodes), c = std::to_string(e.cells);
    auto item = [&](const std::string &ds, const std::string &dims, const char *type, int prec) {
      return "   <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
             std::to_string(prec) + "\" Format=\"HDF\">" + e.file + ":/" + ds + "</DataItem>\n";
    };
    auto attr = [&](const std::string &ds, const char *kind, const char *center, const std::string &dims,
                    const char *type, int prec) {
      return "  <Attribute Name=\"" + ds + "\" AttributeType=\"" + kind + "\" Center=\"" + center + "\">\n" +
             item(ds, dims, type, prec) + "  </Attribute>\n";
    };
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", e.time);
    s += " <Grid Name=\"" + e.file + "\" GridType=\"Uniform\">\n  <Time Value=\"" + t + "\"/>\n";
    s += "  <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"" + c + "\">\n" +
         item("connectivity", c + " 8", "Int", 8) + "  </Topology>\n";
    s += "  <Geometry GeometryType=\"XYZ\">\n" + item("node_position", n + " 3", "Float", 8) +
         "  </Geometry>\n";
    s += attr("displacement", "Vector", "Node", n + " 3", "Float", 8);
    s += attr("node_id", "Scalar", "Node", n, "Int", 8);
    s += attr("sxx", "Scalar", "Cell", c, "Float", 8);
    s += attr("von_mises", "Scalar", "Cell", c, "Float", 8);
    s += attr("cell_id", "Scalar", "Cell", c, "Int", 8);
    s += attr("group", "Scalar", "Cell", c, "Int", 4);
    s += attr("active", "Scalar", "Cell", c, "Int", 4);
    s += attr("rank", "Scalar", "Cell", c, "Int", 4);
    s += " </Grid>\n";
  }
  s += "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomic(dir_ + "/" + name_ + ".xdmf", s);
}

}  // namespace fedem
