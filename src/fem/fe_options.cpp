#include "fem/fe_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mpi/error.hpp"
#include "mpi/option_table.hpp"

namespace fedem {

namespace {

// -fe_substeps (DE steps per FE step) read like -fe_subcycles (FE steps per interval), and
// -fe_damping (a mode) like -dem_damping (a coefficient).
const RenamedOptions renamed{{"-fe_substeps", "-fe_interval"}, {"-fe_damping", "-fe_damping_mode"}};

std::vector<OptionRow> material_rows(const std::string &prefix, const std::string &what, hex8::Material &m) {
  const std::string p = "-fe_" + prefix + "_";
  return {{p + "young", what + " Young's modulus E", "Pa", &m.young, Range::greater_than(0)},
          {p + "poisson", what + " Poisson's ratio", "-", &m.poisson, Range::open(-1, 0.5)},
          {p + "density", what + " density", "kg/m^3", &m.density, Range::greater_than(0)}};
}

}  // namespace

std::vector<double> FeOptions::layer_heights() const {
  std::vector<double> z;
  for (int k = 0; k < grid_layers; ++k) z.push_back(grid_top_z - k * grid_spacing);
  return z;
}

FeOptions read_fe_options(MPI_Comm comm) {
  FeOptions o;
  GeogridParams &g = o.grid;
  DrParams &d = o.dr;
  std::vector<double> center{g.center_x, g.center_y};
  std::vector<double> fbox(o.formation_params.box.begin(), o.formation_params.box.end());
  std::vector<double> fcavity(o.formation_params.cavity.begin(), o.formation_params.cavity.end());
  std::string kinematics = "small_strain", element = "hex8", mass_scaling = "none", damping = "adaptive";
  std::vector<OptionRow> rows = {
      {"-fe_grid_layers", "Number of geogrid sheets (0: none)", "", &o.grid_layers, Range::closed(0, 100)},
      {"-fe_grid_top_z", "Height of the top sheet's mid-plane", "m", &o.grid_top_z},
      {"-fe_grid_spacing", "Vertical distance between sheets, downwards", "m", &o.grid_spacing,
       Range::greater_than(0)},
      {"-fe_grid_length", "Sheet size along x, outer face to outer face of the end ribs", "m", &g.length,
       Range::greater_than(0)},
      {"-fe_grid_width", "Sheet size along y, outer face to outer face of the edge ribs", "m", &g.width,
       Range::greater_than(0)},
      {"-fe_grid_long_ribs", "Longitudinal ribs (along x) per sheet", "", &g.longitudinal_ribs,
       Range::at_least(2)},
      {"-fe_grid_trans_ribs", "Transverse ribs (along y) per sheet", "", &g.transverse_ribs,
       Range::at_least(2)},
      {"-fe_grid_rib_width", "Rib width", "m", &g.rib_width, Range::greater_than(0)},
      {"-fe_grid_rib_thickness", "Rib thickness", "m", &g.rib_thickness, Range::greater_than(0)},
      {"-fe_grid_center", "Sheet centre x,y", "m", &center, 2},
      {"-fe_grid_segment_elements", "Bricks along a rib segment between junctions", "", &g.segment_elements,
       Range::at_least(1)},
      {"-fe_grid_width_elements", "Bricks across a rib", "", &g.width_elements, Range::at_least(1)},
      {"-fe_grid_thickness_elements", "Bricks through a rib's thickness", "", &g.thickness_elements,
       Range::at_least(1)},
  };
  for (const OptionRow &row : material_rows("grid", "Geogrid", o.grid_material)) rows.push_back(row);
  rows.insert(
      rows.end(),
      {
          {"-fe_formation", "Add the rigid formation block with its cavity", &o.formation},
          {"-fe_formation_box", "Formation block xlo,xhi,ylo,yhi,zlo,zhi", "m", &fbox, 6},
          {"-fe_formation_cavity", "Cavity xlo,xhi,ylo,yhi,zlo,zhi inside the block", "m", &fcavity, 6},
          {"-fe_formation_h", "Formation brick size", "m", &o.formation_params.element_size,
           Range::greater_than(0)},
      });
  for (const OptionRow &row : material_rows("formation", "Formation", o.formation_material))
    rows.push_back(row);
  rows.insert(
      rows.end(),
      {
          {"-fe_kinematics",
           "Element kinematics: small_strain (the paper's) or total_lagrangian (St. Venant-Kirchhoff, large "
           "rotations)",
           &kinematics,
           {"small_strain", "total_lagrangian"}},
          {"-fe_element",
           "Brick: hex8 (fully integrated trilinear, the paper's; locks in bending when slender) or hex8_im "
           "(Wilson-Taylor incompatible modes, bends right; small strain only)",
           &element,
           {"hex8", "hex8_im"}},
          {"-fe_dt", "FE time step, 0 for dt_safety x 2/sqrt(lambda_max)", "s", &d.dt, Range::at_least(0)},
          {"-fe_dt_safety", "Safety factor on the stable FE step 2/sqrt(lambda_max)", "-", &d.dt_safety,
           Range::open_closed(0, 1)},
          {"-fe_mass_scaling",
           "Fictitious FE masses: none, factor (x -fe_mass_factor), auto (smallest factor making the "
           "requested step stable)",
           &mass_scaling,
           {"none", "factor", "auto"}},
          {"-fe_mass_factor", "Mass factor for -fe_mass_scaling factor", "-", &d.mass_factor,
           Range::greater_than(0)},
          {"-fe_interval",
           "DE steps n between FE steps (multiple time stepping; each interval of n DE steps is "
           "-fe_subcycles k FE steps of n dt_DE / k)",
           "", &o.substeps, Range::at_least(1)},
          {"-fe_subcycles",
           "FE steps k per interval of n DE steps (sub-cycling: a k^2 smaller FE mass scale; k > n lets a "
           "grid whose stable step is below the DE step run unscaled)",
           "", &o.subcycles, Range::closed(1, 1000)},
          {"-fe_damping_mode",
           "Dynamic-relaxation damping: adaptive (critical for the current motion) or fixed "
           "(-fe_damping_coefficient)",
           &damping,
           {"adaptive", "fixed"}},
          {"-fe_damping_coefficient", "Mass-proportional damping c for -fe_damping_mode fixed", "1/s",
           &d.damping, Range::at_least(0)},
          {"-fe_tolerance", "Equilibrium: residual force norm / applied load norm", "-", &d.tolerance,
           Range::greater_than(0)},
          {"-fe_max_steps", "Most FE steps of one equilibrium solve", "", &d.max_steps, Range::at_least(1)},
          {"-fe_check_every", "FE steps between residual checks and damping updates", "", &d.check_every,
           Range::at_least(1)},
          {"-fe_residual_window",
           "FE steps the residual's loads and internal forces are averaged over (0: the residual of each "
           "step; a coupled sheet under rattling grains needs an average)",
           "", &d.residual_window, Range::closed(0, 1000000)},
          {"-fe_lanczos_its",
           "Most Lanczos iterations of the lambda_max estimate (the Gershgorin bound is used if it has not "
           "converged by then)",
           "", &d.lanczos_iterations, Range::closed(2, 10000)},
          {"-fe_lanczos_tol",
           "Lanczos estimate accepted when its Ritz residual bound is below this fraction of it", "-",
           &d.lanczos_tolerance, Range::open(0, 1)},
          {"-fe_output", "Write the FE mesh, displacement and element stresses (HDF5 + XDMF)", &o.output},
      });
  read_options(
      comm, "fedem FE options: geogrid, formation, hex8, dynamic relaxation (docs/model.md section 2)", rows);

  OptionErrors e;
  // The pitch is (size - rib width)/(ribs - 1); an aperture needs pitch > rib width.
  e.require(g.rib_width * g.transverse_ribs < g.length && g.rib_width * g.longitudinal_ribs < g.width,
            "-fe_grid_rib_width must be smaller than the rib pitch ((size - rib width)/(ribs - 1)): no "
            "apertures left; widen -fe_grid_length/-fe_grid_width or thin the ribs");
  e.require(fbox[1] > fbox[0] && fbox[3] > fbox[2] && fbox[5] > fbox[4],
            "-fe_formation_box: each upper bound must exceed its lower bound");
  e.require(
      !(element == "hex8_im" && kinematics == "total_lagrangian"),
      "-fe_element hex8_im is small-strain only: use -fe_kinematics small_strain, or -fe_element hex8 for "
      "total_lagrangian");
  e.throw_if_any();

  g.center_x = center[0];
  g.center_y = center[1];
  for (int k = 0; k < 6; ++k) {
    o.formation_params.box[k] = fbox[k];
    o.formation_params.cavity[k] = fcavity[k];
  }
  o.kinematics =
      kinematics == "total_lagrangian" ? hex8::Kinematics::total_lagrangian : hex8::Kinematics::small_strain;
  o.element = element == "hex8_im" ? hex8::ElementType::hex8_im : hex8::ElementType::hex8;
  d.mass_scaling = parse_mass_scaling(mass_scaling);
  d.damping_mode = parse_damping_mode(damping);
  return o;
}

void check_sheets_inside(const FeOptions &o, const std::array<double, 3> &lo, const std::array<double, 3> &hi,
                         const std::string &box_option) {
  if (o.grid_layers < 1) return;
  const GeogridParams &g = o.grid;
  const std::vector<double> z = o.layer_heights();
  const double z_lo = z.back() - 0.5 * g.rib_thickness, z_hi = z.front() + 0.5 * g.rib_thickness;
  const double sheet_lo[3] = {g.x_min(), g.y_min(), z_lo}, sheet_hi[3] = {g.x_max(), g.y_max(), z_hi};
  // A sheet may touch the box (the deck's sheets span the container): allow a round-off's worth.
  const double tol = 1e-9 * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  OptionErrors e;
  const char *axis = "xyz";
  const char *options[3] = {"-fe_grid_length and -fe_grid_center", "-fe_grid_width and -fe_grid_center",
                            "-fe_grid_top_z, -fe_grid_layers and -fe_grid_spacing"};
  for (int i = 0; i < 3; ++i) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "the geogrid sheet spans %c = [%.6g, %.6g] m, outside %s [%.6g, %.6g] m: change %s or %s",
                  axis[i], sheet_lo[i], sheet_hi[i], box_option.c_str(), lo[i], hi[i], options[i],
                  box_option.c_str());
    e.require(sheet_lo[i] >= lo[i] - tol && sheet_hi[i] <= hi[i] + tol, msg);
  }
  e.throw_if_any();  // collective: every rank reads the same options
}

HexMesh build_fe_mesh(const FeOptions &o) {
  HexMesh m = build_geogrid_layers(o.grid, o.layer_heights());
  if (o.formation) m.append(build_formation(o.formation_params));
  return m;
}

std::vector<hex8::Material> group_materials(const FeOptions &o, const HexMesh &mesh) {
  std::vector<hex8::Material> mats;
  for (const auto &name : mesh.group_names)
    mats.push_back(name.rfind("geogrid", 0) == 0 ? o.grid_material : o.formation_material);
  return mats;
}

}  // namespace fedem
