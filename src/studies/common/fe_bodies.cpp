#include "studies/common/fe_bodies.hpp"

#include <algorithm>

#include "fem/fe_boundary.hpp"
#include "mpi/error.hpp"

namespace fedem {

FeBodies::FeBodies(DemSystem &dem, const FeOptions &fe, const CouplingParams &cp, Vec3 gravity, int sheets,
                   bool attach, double top_lift) {
  // layer_heights() lists the sheets from the top down: the lowest `sheets` are its last ones.
  const std::vector<double> all = fe.layer_heights();
  sheets_ = sheets < 0 ? fe.grid_layers : std::min(sheets, fe.grid_layers);
  FeOptions o = fe;
  o.grid_layers = sheets_;
  if (sheets_ > 0) o.grid_top_z = all[static_cast<std::size_t>(fe.grid_layers - sheets_)];
  levels_.assign(all.end() - sheets_, all.end());
  std::reverse(levels_.begin(), levels_.end());
  if (sheets_ == 0 && !o.formation)
    throw Error("the study needs an FE body here: -fe_grid_layers >= 1 or -fe_formation", true);
  HexMesh serial = build_fe_mesh(o);
  if (top_lift != 0 && sheets_ > 0) {
    std::vector<double> z = o.layer_heights();
    z.front() += top_lift;
    serial = build_geogrid_layers(o.grid, z);
    if (o.formation) serial.append(build_formation(o.formation_params));
  }
  mesh_ = std::make_unique<FeMesh>(dem.comm(), serial);
  model_ = std::make_unique<FeModel>(*mesh_, group_materials(o, serial), o.kinematics, o.element);
  // Sheets are "geogrid<k>" from the top down; sheet_groups_ lists them from the lowest up.
  for (int k = sheets_ - 1; k >= 0; --k)
    sheet_groups_.push_back(mesh_->group_index("geogrid" + std::to_string(k)));
  for (std::size_t g = 0; g < serial.group_names.size(); ++g)
    if (serial.group_names[g].compare(0, 9, "formation") == 0) make_rigid(*model_, static_cast<int>(g));
  model_->add_body_force({gravity.x, gravity.y, gravity.z});
  dr_ = std::make_unique<DynamicRelaxation>(*model_, o.dr);
  coupling_ = std::make_unique<Coupling>(dem, *model_, *dr_, cp, attach);
}

FeBodies::~FeBodies() = default;

}  // namespace fedem
