#include "fem/hex_mesh.hpp"

#include <algorithm>

#include "fem/hex8.hpp"

namespace fedem {

int HexMesh::add_group(const std::string &name) {
  group_names.push_back(name);
  return static_cast<int>(group_names.size()) - 1;
}

void HexMesh::append(const HexMesh &other) {
  const std::int64_t node_offset = num_nodes();
  const int group_offset = static_cast<int>(group_names.size());
  coords.insert(coords.end(), other.coords.begin(), other.coords.end());
  cells.reserve(cells.size() + other.cells.size());
  for (std::int64_t n : other.cells) cells.push_back(n + node_offset);
  for (int g : other.cell_group) cell_group.push_back(g + group_offset);
  group_names.insert(group_names.end(), other.group_names.begin(), other.group_names.end());
}

std::vector<std::int64_t> face_neighbours(const HexMesh &mesh) {
  struct FaceKey {
    std::array<std::int64_t, 4> nodes;  // sorted, so both cells of a face give the same key
    std::int64_t slot;                  // cell * 6 + face
  };
  const std::int64_t nc = mesh.num_cells();
  std::vector<FaceKey> faces(static_cast<std::size_t>(6 * nc));
  for (std::int64_t c = 0; c < nc; ++c)
    for (int f = 0; f < 6; ++f) {
      FaceKey &k = faces[static_cast<std::size_t>(6 * c + f)];
      for (int j = 0; j < 4; ++j)
        k.nodes[j] = mesh.cells[static_cast<std::size_t>(8 * c + kHexFaceNodes[f][j])];
      std::sort(k.nodes.begin(), k.nodes.end());
      k.slot = 6 * c + f;
    }
  std::sort(faces.begin(), faces.end(), [](const FaceKey &a, const FaceKey &b) {
    return a.nodes != b.nodes ? a.nodes < b.nodes : a.slot < b.slot;
  });
  std::vector<std::int64_t> nbr(static_cast<std::size_t>(6 * nc), -1);
  for (std::size_t i = 0; i + 1 < faces.size(); ++i)
    if (faces[i].nodes == faces[i + 1].nodes) {
      nbr[static_cast<std::size_t>(faces[i].slot)] = faces[i + 1].slot / 6;
      nbr[static_cast<std::size_t>(faces[i + 1].slot)] = faces[i].slot / 6;
      ++i;
    }
  return nbr;
}

double mesh_volume(const HexMesh &mesh) {
  double v = 0;
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c) {
    double x[8][3];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        x[a][i] =
            mesh.coords[static_cast<std::size_t>(3 * mesh.cells[static_cast<std::size_t>(8 * c + a)] + i)];
    hex8::Geometry g;
    hex8::compute_geometry(x, g);
    v += g.volume;
  }
  return v;
}

}  // namespace fedem
