#include "fem/formation_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fedem {

namespace {

// Lattice lines along one axis through the box ends and the cavity faces, each piece split into
// the fewest equal intervals not longer than h.
std::vector<double> axis_lines(double lo, double hi, double clo, double chi, double h) {
  std::vector<double> breaks{lo, hi};
  if (chi > clo) {
    breaks.push_back(std::clamp(clo, lo, hi));
    breaks.push_back(std::clamp(chi, lo, hi));
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  std::vector<double> lines{breaks.front()};
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / h - 1e-9)));
    for (int i = 1; i <= n; ++i) lines.push_back(i == n ? b : a + (b - a) * i / n);
  }
  return lines;
}

}  // namespace

HexMesh build_formation(const FormationParams &p) {
  const auto &b = p.box;
  const auto &c = p.cavity;
  std::vector<double> ax[3];
  for (int d = 0; d < 3; ++d)
    ax[d] = axis_lines(b[2 * d], b[2 * d + 1], c[2 * d], c[2 * d + 1], p.element_size);
  const std::int64_t n0 = static_cast<std::int64_t>(ax[0].size()),
                     n1 = static_cast<std::int64_t>(ax[1].size()),
                     n2 = static_cast<std::int64_t>(ax[2].size());
  HexMesh m;
  const int solid = m.add_group("formation");
  int cavity = -1;
  m.coords.reserve(static_cast<std::size_t>(3 * n0 * n1 * n2));
  for (std::int64_t k = 0; k < n2; ++k)
    for (std::int64_t j = 0; j < n1; ++j)
      for (std::int64_t i = 0; i < n0; ++i) {
        m.coords.push_back(ax[0][i]);
        m.coords.push_back(ax[1][j]);
        m.coords.push_back(ax[2][k]);
      }
  auto node = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return (k * n1 + j) * n0 + i; };
  for (std::int64_t k = 0; k + 1 < n2; ++k)
    for (std::int64_t j = 0; j + 1 < n1; ++j)
      for (std::int64_t i = 0; i + 1 < n0; ++i) {
        const double mid[3] = {0.5 * (ax[0][i] + ax[0][i + 1]), 0.5 * (ax[1][j] + ax[1][j + 1]),
                               0.5 * (ax[2][k] + ax[2][k + 1])};
        bool inside = true;
        for (int d = 0; d < 3; ++d) inside = inside && mid[d] > c[2 * d] && mid[d] < c[2 * d + 1];
        if (inside && cavity < 0) cavity = m.add_group("formation_cavity");
        m.add_lattice_cell(node, i, j, k, inside ? cavity : solid);
      }
  return m;
}

}  // namespace fedem
