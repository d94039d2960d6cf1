// XDMF 3 text for grids whose arrays live in HDF5 files (what ParaView's XDMF readers open): point
// clouds (particles) and two-node line cells (a contact network), alone or in a temporal series.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace fedem {

// An HDF5 dataset shown as an attribute: `width` values per row (1: scalar, 3: vector), doubles or
// integers of `precision` bytes.
struct XdmfField {
  std::string name, dataset;
  int width = 1;
  bool integer = false;
  int precision = 8;
};

inline std::string xdmf_data_item(const std::string &file, const std::string &dataset, std::int64_t rows,
                                  int width, bool integer, int precision) {
  const std::string dims =
      width == 1 ? std::to_string(rows) : std::to_string(rows) + " " + std::to_string(width);
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + (integer ? "Int" : "Float") +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + file + ":/" + dataset +
         "</DataItem>";
}

namespace xdmf_detail {
inline std::string attributes(const std::string &file, std::int64_t rows,
                              const std::vector<XdmfField> &fields, const char *center) {
  std::string s;
  for (const XdmfField &f : fields)
    s += "  <Attribute Name=\"" + f.name + "\" AttributeType=\"" + (f.width == 3 ? "Vector" : "Scalar") +
         "\" Center=\"" + center + "\">\n   " +
         xdmf_data_item(file, f.dataset, rows, f.width, f.integer, f.precision) + "\n  </Attribute>\n";
  return s;
}
inline std::string time_tag(const double *time) {
  if (time == nullptr) return "";
  char t[64];
  std::snprintf(t, sizeof t, "%.17g", *time);
  return std::string("  <Time Value=\"") + t + "\"/>\n";
}
}  // namespace xdmf_detail

// `n` points at the rows of `position` (n x 3 doubles), with point attributes; a time if given.
inline std::string xdmf_points_grid(const std::string &name, const std::string &file, std::int64_t n,
                                    const std::string &position, const std::vector<XdmfField> &fields,
                                    const double *time = nullptr) {
  return " <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n" + xdmf_detail::time_tag(time) +
         "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) + "\"/>\n" +
         "  <Geometry GeometryType=\"XYZ\">\n   " + xdmf_data_item(file, position, n, 3, false, 8) +
         "\n  </Geometry>\n" + xdmf_detail::attributes(file, n, fields, "Node") + " </Grid>\n";
}

// `n` line cells: `cells` (n x 2 int64) index the rows of `points` (2n x 3 doubles); cell
// attributes; a time if given.
inline std::string xdmf_lines_grid(const std::string &name, const std::string &file, std::int64_t n,
                                   const std::string &points, const std::string &cells,
                                   const std::vector<XdmfField> &fields, const double *time = nullptr) {
  return " <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n" + xdmf_detail::time_tag(time) +
         "  <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" +
         std::to_string(n) + "\">\n   " + xdmf_data_item(file, cells, n, 2, true, 8) + "\n  </Topology>\n" +
         "  <Geometry GeometryType=\"XYZ\">\n   " + xdmf_data_item(file, points, 2 * n, 3, false, 8) +
         "\n  </Geometry>\n" + xdmf_detail::attributes(file, n, fields, "Cell") + " </Grid>\n";
}

// A whole XDMF document around `grids`: a temporal series (`series` set) or a spatial collection
// of several grids, named `name`.
inline std::string xdmf_document(const std::string &name, const std::string &grids, bool series) {
  return std::string("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n<Grid Name=\"") + name +
         "\" GridType=\"Collection\" CollectionType=\"" + (series ? "Temporal" : "Spatial") + "\">\n" +
         grids + "</Grid>\n</Domain>\n</Xdmf>\n";
}

}  // namespace fedem
