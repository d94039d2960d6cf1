// A rigid formation block (the paper's void study): a box of hex8 bricks with a
// rectangular cavity whose bricks form their own group, so that the void is created later by
// deactivating that group. The lattice has lines on the cavity's faces, so no brick straddles
// the cavity boundary.
#pragma once
#include <array>

#include "fem/hex_mesh.hpp"

namespace fedem {

struct FormationParams {
  std::array<double, 6> box{0.0, 1.1, 0.0, 0.3, 0.0, 0.3};       // xlo,xhi,ylo,yhi,zlo,zhi (m)
  std::array<double, 6> cavity{0.45, 0.65, 0.0, 0.3, 0.0, 0.3};  // inside box (m); empty: no cavity
  double element_size = 0.05;                                    // target brick edge (m)
};

// Groups "formation" and (if the cavity has cells) "formation_cavity".
HexMesh build_formation(const FormationParams &p);

}  // namespace fedem
