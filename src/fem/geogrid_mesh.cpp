#include "fem/geogrid_mesh.hpp"

#include <string>

namespace fedem {

namespace {

// Lattice lines along one axis: the ribs crossing this axis are "bands" (nb intervals each),
// the apertures between them have ns intervals each.
struct Lattice {
  std::vector<double> line;        // coordinates of the lattice lines (m)
  std::vector<char> band;          // per interval: inside a rib crossing this axis
  std::vector<char> node_in_band;  // per line: touches a band interval
  std::vector<std::int64_t> rank;  // per line: index among the lines with node_in_band
  std::int64_t band_lines = 0;
};

// The lattice lines from the outer face `lo` to the outer face `hi`: rib r spans
// [lo + r pitch, lo + r pitch + rib_width], the last one ending exactly at hi.
Lattice make_lattice(double lo_face, double hi_face, int ribs, double rib_width, int nb, int ns) {
  Lattice l;
  const double pitch = (hi_face - lo_face - rib_width) / (ribs - 1);
  auto rib_lo = [&](int r) { return r + 1 == ribs ? hi_face - rib_width : lo_face + r * pitch; };
  auto rib_hi = [&](int r) { return r + 1 == ribs ? hi_face : lo_face + r * pitch + rib_width; };
  for (int r = 0; r < ribs; ++r) {
    const double lo = rib_lo(r), hi = rib_hi(r);
    if (r == 0) l.line.push_back(lo);
    for (int k = 1; k <= nb; ++k) {
      l.line.push_back(k == nb ? hi : lo + (hi - lo) * k / nb);
      l.band.push_back(1);
    }
    if (r + 1 < ribs) {
      const double next_lo = rib_lo(r + 1);
      for (int k = 1; k <= ns; ++k) {
        l.line.push_back(k == ns ? next_lo : hi + (next_lo - hi) * k / ns);
        l.band.push_back(0);
      }
    }
  }
  const std::size_t n = l.line.size();
  l.node_in_band.assign(n, 0);
  l.rank.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    l.node_in_band[i] = (i > 0 && l.band[i - 1]) || (i < l.band.size() && l.band[i]);
    if (l.node_in_band[i]) l.rank[i] = l.band_lines++;
  }
  return l;
}

}  // namespace

std::int64_t GeogridParams::cell_count() const {
  const std::int64_t nx = static_cast<std::int64_t>(transverse_ribs) * width_elements +
                          static_cast<std::int64_t>(transverse_ribs - 1) * segment_elements;
  const std::int64_t ny = static_cast<std::int64_t>(longitudinal_ribs) * width_elements +
                          static_cast<std::int64_t>(longitudinal_ribs - 1) * segment_elements;
  const std::int64_t bx = static_cast<std::int64_t>(transverse_ribs) * width_elements;
  const std::int64_t by = static_cast<std::int64_t>(longitudinal_ribs) * width_elements;
  return (bx * ny + by * nx - bx * by) * thickness_elements;
}

HexMesh build_geogrid(const GeogridParams &p, double z_mid, const std::string &group) {
  const Lattice lx = make_lattice(p.x_min(), p.x_max(), p.transverse_ribs, p.rib_width, p.width_elements,
                                  p.segment_elements);
  const Lattice ly = make_lattice(p.y_min(), p.y_max(), p.longitudinal_ribs, p.rib_width, p.width_elements,
                                  p.segment_elements);
  const std::int64_t nxl = static_cast<std::int64_t>(lx.line.size()),
                     nyl = static_cast<std::int64_t>(ly.line.size());
  const int nz = p.thickness_elements;

  // Node numbering without a dense lattice: a row j (fixed y line) holds every x line if it lies
  // in a longitudinal rib, otherwise only the x lines inside transverse ribs.
  std::vector<std::int64_t> row_offset(static_cast<std::size_t>(nyl) + 1, 0);
  for (std::int64_t j = 0; j < nyl; ++j)
    row_offset[j + 1] = row_offset[j] + (ly.node_in_band[j] ? nxl : lx.band_lines);
  const std::int64_t per_level = row_offset[nyl];
  auto node = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return k * per_level + row_offset[j] + (ly.node_in_band[j] ? i : lx.rank[i]);
  };

  HexMesh m;
  const int g = m.add_group(group);
  m.coords.reserve(static_cast<std::size_t>(3 * per_level * (nz + 1)));
  const double z0 = z_mid - 0.5 * p.rib_thickness;
  for (int k = 0; k <= nz; ++k) {
    const double z = z0 + p.rib_thickness * k / nz;
    for (std::int64_t j = 0; j < nyl; ++j)
      for (std::int64_t i = 0; i < nxl; ++i)
        if (ly.node_in_band[j] || lx.node_in_band[i]) {
          m.coords.push_back(lx.line[i]);
          m.coords.push_back(ly.line[j]);
          m.coords.push_back(z);
        }
  }
  m.cells.reserve(static_cast<std::size_t>(8 * p.cell_count()));
  for (int k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j + 1 < nyl; ++j)
      for (std::int64_t i = 0; i + 1 < nxl; ++i) {
        if (!lx.band[i] && !ly.band[j]) continue;  // an aperture
        m.add_lattice_cell(node, i, j, k, g);
      }
  return m;
}

HexMesh build_geogrid_layers(const GeogridParams &p, const std::vector<double> &z_mid) {
  HexMesh all;
  for (std::size_t k = 0; k < z_mid.size(); ++k)
    all.append(build_geogrid(p, z_mid[k], "geogrid" + std::to_string(k)));
  return all;
}

}  // namespace fedem
