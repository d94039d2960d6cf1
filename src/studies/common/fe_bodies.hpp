// The FE side of a coupled study: the mesh the -fe_* options describe (geogrid sheets, the rigid
// formation), its model, its dynamic relaxation and the coupling to the DEM, built together and
// rebuilt together when the study adds a sheet (the packing inserts its grids one at a time, from
// the lowest up).
//
// Boundary conditions of the studies: the formation is rigid (every node fixed); a sheet is free
// (its edges too: it is anchored by the soil), unless -fe_grid_clamp_length clamps its x ends;
// gravity loads the FE bodies' own weight.
#pragma once
#include <memory>
#include <vector>

#include "coupling/coupling.hpp"
#include "fem/fe_options.hpp"

namespace fedem {

class FeBodies {
 public:
  // Collective. Sheets: the first `sheets` of the options' layers counted from the lowest (the
  // packing inserts them bottom up); -1: all. `attach` as for Coupling (false on a restart: the
  // coupled checkpoint attaches it). `top_lift`: the highest of these sheets is built that much
  // above its level (m; the packing lays a sheet there and presses it down with prescribed
  // displacements).
  FeBodies(DemSystem &dem, const FeOptions &fe, const CouplingParams &cp, Vec3 gravity, int sheets = -1,
           bool attach = true, double top_lift = 0);
  ~FeBodies();

  FeMesh &mesh() { return *mesh_; }
  FeModel &model() { return *model_; }
  DynamicRelaxation &relaxation() { return *dr_; }
  Coupling &coupling() { return *coupling_; }
  int sheets() const { return sheets_; }
  // Mid-plane heights of the sheets built (m), lowest first.
  const std::vector<double> &sheet_levels() const { return levels_; }
  // Collective: the grid's cell group indices, lowest sheet first.
  const std::vector<int> &sheet_groups() const { return sheet_groups_; }

 private:
  int sheets_ = 0;
  std::vector<double> levels_;
  std::vector<int> sheet_groups_;
  std::unique_ptr<FeMesh> mesh_;
  std::unique_ptr<FeModel> model_;
  std::unique_ptr<DynamicRelaxation> dr_;
  std::unique_ptr<Coupling> coupling_;
};

}  // namespace fedem
