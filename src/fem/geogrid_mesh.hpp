// Biaxial geogrid sheets of hex8 bricks (experiments.md: Tensar SS-0 by default). Longitudinal ribs
// run along x, transverse ribs along y; rib centre lines are equally spaced over the sheet's length
// and width (pitch = length/(transverse ribs - 1) along x, width/(longitudinal ribs - 1) along y),
// so the outer rib edges lie half a rib width outside the nominal sheet. A junction is one block
// shared by both ribs (no thickening, as in the paper). Elements per rib segment (between
// junctions), across a rib and through its thickness are options.
#pragma once
#include <cstdint>
#include <vector>

#include "fem/hex_mesh.hpp"

namespace fedem {

struct GeogridParams {
  double length = 0.76;           // sheet length along x between outer rib centre lines (m)
  double width = 0.30;            // sheet width along y between outer rib centre lines (m)
  int longitudinal_ribs = 11;     // ribs along x
  int transverse_ribs = 21;       // ribs along y
  double rib_width = 3.0e-3;      // m
  double rib_thickness = 1.3e-3;  // m
  double center_x = 0.55;         // sheet centre (m)
  double center_y = 0.15;         // m
  int segment_elements = 4;       // bricks along a rib segment between two junctions
  int width_elements = 1;         // bricks across a rib (and a junction side)
  int thickness_elements = 1;     // bricks through the thickness
  double pitch_x() const { return length / (transverse_ribs - 1); }
  double pitch_y() const { return width / (longitudinal_ribs - 1); }
  // Cells of one sheet (closed form, for option checks and reports).
  std::int64_t cell_count() const;
};

// One sheet whose mid-plane is at height z_mid (m); its cells are in one group named `group`.
HexMesh build_geogrid(const GeogridParams &p, double z_mid, const std::string &group);

// Several sheets (layer k at z_mid[k]), groups "geogrid0", "geogrid1", ...
HexMesh build_geogrid_layers(const GeogridParams &p, const std::vector<double> &z_mid);

}  // namespace fedem
