// Helpers that the source files of DemSystem share (dem_system.cpp, migration.cpp): not part of
// the engine's interface. Vec3s into and out of the buffers of doubles particles travel in, and a
// Vec3 as text for error messages.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace fedem {

inline void put(std::vector<double> &out, Vec3 a) {
  out.push_back(a.x);
  out.push_back(a.y);
  out.push_back(a.z);
}
inline Vec3 get3(const double *&in) {
  Vec3 a{in[0], in[1], in[2]};
  in += 3;
  return a;
}
inline std::string vec_str(Vec3 a) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << a.x << ", " << a.y << ", " << a.z << ")";
  return s.str();
}

}  // namespace fedem
