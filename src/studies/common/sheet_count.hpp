// "{N}" in a path (-out_dir, -pack_file) stands for the number of geogrid sheets
// (-fe_grid_layers): one output directory or packing per reinforcement from one deck.
#pragma once
#include <string>

namespace fedem {

// `path` with every "{N}" replaced by `n`.
inline std::string with_sheet_count(std::string path, int n) {
  for (std::size_t at = path.find("{N}"); at != std::string::npos; at = path.find("{N}", at))
    path.replace(at, 3, std::to_string(n));
  return path;
}

}  // namespace fedem
