// The FE module's options (-fe_*), read in one place with help text and units: geogrid sheets,
// the formation block, materials, kinematics, and the dynamic-relaxation solver. Range errors are
// collective (every rank reads the same database).
#pragma once
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "fem/dynamic_relaxation.hpp"
#include "fem/formation_mesh.hpp"
#include "fem/geogrid_mesh.hpp"
#include "fem/hex8.hpp"

namespace fedem {

struct FeOptions {
  GeogridParams grid;
  int grid_layers = 1;
  double grid_top_z = 0.875;    // mid-plane of the top sheet (m)
  double grid_spacing = 0.025;  // between sheets, downwards (m)
  hex8::Material grid_material{1.4e9, 0.3, 910};
  bool formation = false;
  FormationParams formation_params;
  hex8::Material formation_material{30e9, 0.2, 2400};
  hex8::Kinematics kinematics = hex8::Kinematics::small_strain;
  hex8::ElementType element = hex8::ElementType::hex8;
  DrParams dr;
  int substeps = 1;    // -fe_interval: DE steps between FE steps (multiple time stepping)
  int subcycles = 1;   // FE steps per interval (dt_FE = substeps x dt_DE / subcycles)
  bool output = true;  // write the FE mesh and fields (HDF5 + XDMF)

  std::vector<double> layer_heights() const;
};

// Reads every -fe_ option (printing its help under -help).
FeOptions read_fe_options(MPI_Comm comm);

// A one-line collective Error (every rank reads the same options) naming the options if the sheets
// (outer faces, all layers) do not lie inside the box [lo, hi] (m) that `box_option` sets (the DEM
// domain, "-dem_box").
void check_sheets_inside(const FeOptions &o, const std::array<double, 3> &lo, const std::array<double, 3> &hi,
                         const std::string &box_option);

// The FE mesh the options describe (sheets "geogrid<k>", then the formation's groups) and one
// material per group, in the mesh's group order.
HexMesh build_fe_mesh(const FeOptions &o);
std::vector<hex8::Material> group_materials(const FeOptions &o, const HexMesh &mesh);

}  // namespace fedem
