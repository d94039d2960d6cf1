// Biaxial geogrid sheets of hex8 bricks (the paper's Tensar SS-0 by default). Longitudinal ribs
// run along x, transverse ribs along y. The sheet's length and width are its outer size: the outer
// faces of the first and last transverse ribs lie at x = center_x -+ length/2, those of the outer
// longitudinal ribs at y = center_y -+ width/2 (exactly: those are the first and last lattice
// lines), and the rib centre lines are equally spaced in between, so the pitch is
// (length - rib width)/(transverse ribs - 1) along x and (width - rib width)/(longitudinal ribs - 1)
// along y (29.7 mm across the 300 mm SS-0 sheet). A junction is one block shared by both ribs (no
// thickening, as in the paper). Elements per rib segment (between junctions), across a rib and
// through its thickness are options.
#pragma once
#include <cstdint>
#include <vector>

#include "fem/hex_mesh.hpp"

namespace fedem {

struct GeogridParams {
  double length = 0.76;           // sheet size along x, outer rib face to outer rib face (m)
  double width = 0.30;            // sheet size along y, outer rib face to outer rib face (m)
  int longitudinal_ribs = 11;     // ribs along x
  int transverse_ribs = 21;       // ribs along y
  double rib_width = 3.0e-3;      // m
  double rib_thickness = 1.3e-3;  // m
  double center_x = 0.55;         // sheet centre (m)
  double center_y = 0.15;         // m
  int segment_elements = 4;       // bricks along a rib segment between two junctions
  int width_elements = 1;         // bricks across a rib (and a junction side)
  int thickness_elements = 1;     // bricks through the thickness
  double pitch_x() const { return (length - rib_width) / (transverse_ribs - 1); }
  double pitch_y() const { return (width - rib_width) / (longitudinal_ribs - 1); }
  // The sheet's outer faces (m).
  double x_min() const { return center_x - 0.5 * length; }
  double x_max() const { return center_x + 0.5 * length; }
  double y_min() const { return center_y - 0.5 * width; }
  double y_max() const { return center_y + 0.5 * width; }
  // Cells of one sheet (closed form, for option checks and reports).
  std::int64_t cell_count() const;
};

// One sheet whose mid-plane is at height z_mid (m); its cells are in one group named `group`.
HexMesh build_geogrid(const GeogridParams &p, double z_mid, const std::string &group);

// Several sheets (layer k at z_mid[k]), groups "geogrid0", "geogrid1", ...
HexMesh build_geogrid_layers(const GeogridParams &p, const std::vector<double> &z_mid);

}  // namespace fedem
