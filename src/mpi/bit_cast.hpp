// A 64-bit integer (an id) travels in a buffer of doubles as its raw bits: unchanged whatever its
// size, where a conversion to double would round ids above 2^53.
#pragma once
#include <cstdint>
#include <cstring>

namespace fedem {

inline double bits_as_double(std::int64_t v) {
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}
inline std::int64_t bits_as_int64(double d) {
  std::int64_t v;
  std::memcpy(&v, &d, sizeof v);
  return v;
}

}  // namespace fedem
