// A hexahedral mesh held whole by one process: what the mesh generators produce and what FeMesh
// distributes. Cells use the VTK/XDMF node order (reference coordinates xi, eta, zeta in [-1, 1]):
//   0 (-,-,-)  1 (+,-,-)  2 (+,+,-)  3 (-,+,-)  4 (-,-,+)  5 (+,-,+)  6 (+,+,+)  7 (-,+,+)
// so that a cell whose nodes follow the x, y, z axes this way has a positive Jacobian.
// Every cell belongs to a named group (one geogrid layer, the formation, its cavity), the unit
// of material assignment, rigidity and deactivation.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fedem {

// Local node numbers of the six faces of a hex8, each ordered counter-clockwise seen from
// outside (outward normal by the right-hand rule): -zeta, +zeta, -eta, +xi, +eta, -xi.
inline constexpr int kHexFaceNodes[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                            {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

struct HexMesh {
  std::vector<double> coords;       // 3 per node (m)
  std::vector<std::int64_t> cells;  // 8 node indices per cell, VTK order
  std::vector<int> cell_group;      // index into group_names, one per cell
  std::vector<std::string> group_names;

  std::int64_t num_nodes() const { return static_cast<std::int64_t>(coords.size() / 3); }
  std::int64_t num_cells() const { return static_cast<std::int64_t>(cell_group.size()); }
  // Adds a group and returns its index.
  int add_group(const std::string &name);
  // Appends another mesh: its nodes and cells get new indices, its groups are added after ours
  // (the two meshes share no node).
  void append(const HexMesh &other);
  // Appends cell (i, j, k) of a structured lattice whose node (i, j, k) has index node(i, j, k),
  // in the order above (positive Jacobian when the lattice follows the x, y, z axes).
  template <class NodeIndex>
  void add_lattice_cell(NodeIndex node, std::int64_t i, std::int64_t j, std::int64_t k, int group) {
    const std::int64_t c[8] = {
        node(i, j, k),     node(i + 1, j, k),     node(i + 1, j + 1, k),     node(i, j + 1, k),
        node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
    cells.insert(cells.end(), c, c + 8);
    cell_group.push_back(group);
  }
};

// For each cell and face (6 per cell, kHexFaceNodes order) the index of the cell sharing that face,
// or -1 if the face is on the boundary. O(N log N) (sorts the faces by their node quadruple).
std::vector<std::int64_t> face_neighbours(const HexMesh &mesh);

// Volume of every cell by the 2x2x2 Gauss rule (m^3); used by the generators' self-checks and tests.
double mesh_volume(const HexMesh &mesh);

}  // namespace fedem
