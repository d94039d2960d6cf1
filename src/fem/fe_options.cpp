#include "fem/fe_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

struct Raw {
  long long layers, long_ribs, trans_ribs, seg_el, width_el, thick_el, substeps, subcycles, max_steps,
      check_every, lanczos, residual_window;
  std::vector<double> center, fbox, fcavity;
  std::string kinematics = "small_strain", element = "hex8", mass_scaling = "none", damping = "adaptive";
};

PetscErrorCode read_material(PetscOptionItems *PetscOptionsObject, const char *prefix, const char *what,
                             hex8::Material &m) {
  PetscFunctionBeginUser;
  const std::string p = std::string("-fe_") + prefix + "_";
  PetscCall(opt_real(PetscOptionsObject, (p + "young").c_str(),
                     (std::string(what) + " Young's modulus E (Pa)").c_str(), &m.young));
  PetscCall(opt_real(PetscOptionsObject, (p + "poisson").c_str(),
                     (std::string(what) + " Poisson's ratio (-)").c_str(), &m.poisson));
  PetscCall(opt_real(PetscOptionsObject, (p + "density").c_str(),
                     (std::string(what) + " density (kg/m^3)").c_str(), &m.density));
  PetscFunctionReturn(0);
}

PetscErrorCode read_all(MPI_Comm comm, FeOptions &o, Raw &r) {
  PetscFunctionBeginUser;
  GeogridParams &g = o.grid;
  DrParams &d = o.dr;
  PetscOptionsBegin(
      comm, "", "fedem FE options: geogrid, formation, hex8, dynamic relaxation (docs/model.md section 2)",
      "");
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_layers", "Number of geogrid sheets (0: none)", &r.layers));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_top_z", "Height of the top sheet's mid-plane (m)",
                     &o.grid_top_z));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_spacing",
                     "Vertical distance between sheets, downwards (m)", &o.grid_spacing));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_length",
                     "Sheet size along x, outer face to outer face of the end ribs (m)", &g.length));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_width",
                     "Sheet size along y, outer face to outer face of the edge ribs (m)", &g.width));
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_long_ribs", "Longitudinal ribs (along x) per sheet",
                    &r.long_ribs));
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_trans_ribs", "Transverse ribs (along y) per sheet",
                    &r.trans_ribs));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_rib_width", "Rib width (m)", &g.rib_width));
  PetscCall(opt_real(PetscOptionsObject, "-fe_grid_rib_thickness", "Rib thickness (m)", &g.rib_thickness));
  PetscCall(opt_reals(PetscOptionsObject, "-fe_grid_center", "Sheet centre x,y (m)", &r.center));
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_segment_elements",
                    "Bricks along a rib segment between junctions", &r.seg_el));
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_width_elements", "Bricks across a rib", &r.width_el));
  PetscCall(opt_int(PetscOptionsObject, "-fe_grid_thickness_elements", "Bricks through a rib's thickness",
                    &r.thick_el));
  PetscCall(read_material(PetscOptionsObject, "grid", "Geogrid", o.grid_material));
  PetscCall(opt_bool(PetscOptionsObject, "-fe_formation", "Add the rigid formation block with its cavity",
                     &o.formation));
  PetscCall(opt_reals(PetscOptionsObject, "-fe_formation_box", "Formation block xlo,xhi,ylo,yhi,zlo,zhi (m)",
                      &r.fbox));
  PetscCall(opt_reals(PetscOptionsObject, "-fe_formation_cavity",
                      "Cavity xlo,xhi,ylo,yhi,zlo,zhi inside the block (m)", &r.fcavity));
  PetscCall(opt_real(PetscOptionsObject, "-fe_formation_h", "Formation brick size (m)",
                     &o.formation_params.element_size));
  PetscCall(read_material(PetscOptionsObject, "formation", "Formation", o.formation_material));
  PetscCall(opt_choice(PetscOptionsObject, "-fe_kinematics",
                       "Element kinematics: small_strain (the paper's) or total_lagrangian (St. "
                       "Venant-Kirchhoff, large rotations)",
                       {"small_strain", "total_lagrangian"}, &r.kinematics));
  PetscCall(
      opt_choice(PetscOptionsObject, "-fe_element",
                 "Brick: hex8 (fully integrated trilinear, the paper's; locks in bending when slender) or "
                 "hex8_im (Wilson-Taylor incompatible modes, bends right; small strain only)",
                 {"hex8", "hex8_im"}, &r.element));
  PetscCall(
      opt_real(PetscOptionsObject, "-fe_dt", "FE time step (s); 0: dt_safety x 2/sqrt(lambda_max)", &d.dt));
  PetscCall(opt_real(PetscOptionsObject, "-fe_dt_safety",
                     "Safety factor on the stable FE step 2/sqrt(lambda_max) (-)", &d.dt_safety));
  PetscCall(opt_choice(PetscOptionsObject, "-fe_mass_scaling",
                       "Fictitious FE masses: none, factor (x -fe_mass_factor), auto (smallest factor making "
                       "the requested step stable)",
                       {"none", "factor", "auto"}, &r.mass_scaling));
  PetscCall(opt_real(PetscOptionsObject, "-fe_mass_factor", "Mass factor for -fe_mass_scaling factor (-)",
                     &d.mass_factor));
  PetscCall(opt_int(PetscOptionsObject, "-fe_substeps",
                    "DE steps per FE interval n (multiple time stepping, dt_FE = n dt_DE / k)", &r.substeps));
  PetscCall(opt_int(PetscOptionsObject, "-fe_subcycles",
                    "FE steps k per interval of n DE steps (sub-cycling: a k^2 smaller FE mass scale; k > n "
                    "lets a grid whose stable step is below the DE step run unscaled)",
                    &r.subcycles));
  PetscCall(opt_choice(PetscOptionsObject, "-fe_damping",
                       "Dynamic-relaxation damping: adaptive (critical for the current motion) or fixed "
                       "(-fe_damping_coefficient)",
                       {"adaptive", "fixed"}, &r.damping));
  PetscCall(opt_real(PetscOptionsObject, "-fe_damping_coefficient",
                     "Mass-proportional damping c for -fe_damping fixed (1/s)", &d.damping));
  PetscCall(opt_real(PetscOptionsObject, "-fe_tolerance",
                     "Equilibrium: residual force norm / applied load norm (-)", &d.tolerance));
  PetscCall(
      opt_int(PetscOptionsObject, "-fe_max_steps", "Most FE steps of one equilibrium solve", &r.max_steps));
  PetscCall(opt_int(PetscOptionsObject, "-fe_check_every",
                    "FE steps between residual checks and damping updates", &r.check_every));
  PetscCall(opt_int(PetscOptionsObject, "-fe_residual_window",
                    "FE steps the residual's loads and internal forces are averaged over (0: the residual "
                    "of each step; a coupled sheet under rattling grains needs an average)",
                    &r.residual_window));
  PetscCall(opt_int(PetscOptionsObject, "-fe_lanczos_its",
                    "Most Lanczos iterations of the lambda_max estimate (the Gershgorin bound is used if it "
                    "has not converged by then)",
                    &r.lanczos));
  PetscCall(
      opt_real(PetscOptionsObject, "-fe_lanczos_tol",
               "Lanczos estimate accepted when its Ritz residual bound is below this fraction of it (-)",
               &d.lanczos_tolerance));
  PetscCall(opt_bool(PetscOptionsObject, "-fe_output",
                     "Write the FE mesh, displacement and element stresses (HDF5 + XDMF)", &o.output));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

std::vector<double> FeOptions::layer_heights() const {
  std::vector<double> z;
  for (int k = 0; k < grid_layers; ++k) z.push_back(grid_top_z - k * grid_spacing);
  return z;
}

FeOptions read_fe_options(MPI_Comm comm) {
  FeOptions o;
  Raw r;
  r.layers = o.grid_layers;
  r.long_ribs = o.grid.longitudinal_ribs;
  r.trans_ribs = o.grid.transverse_ribs;
  r.seg_el = o.grid.segment_elements;
  r.width_el = o.grid.width_elements;
  r.thick_el = o.grid.thickness_elements;
  r.substeps = o.substeps;
  r.subcycles = o.subcycles;
  r.max_steps = o.dr.max_steps;
  r.check_every = o.dr.check_every;
  r.residual_window = o.dr.residual_window;
  r.lanczos = o.dr.lanczos_iterations;
  r.center = {o.grid.center_x, o.grid.center_y};
  r.fbox.assign(o.formation_params.box.begin(), o.formation_params.box.end());
  r.fcavity.assign(o.formation_params.cavity.begin(), o.formation_params.cavity.end());
  FEDEM_PETSC_ALL(read_all(comm, o, r));

  OptionErrors e;
  const GeogridParams &g = o.grid;
  e.require(r.layers >= 0 && r.layers <= 100, "-fe_grid_layers must be in [0, 100]");
  e.require(o.grid_spacing > 0, "-fe_grid_spacing must be > 0 (m)");
  e.require(g.length > 0 && g.width > 0, "-fe_grid_length and -fe_grid_width must be > 0 (m)");
  e.require(r.long_ribs >= 2 && r.trans_ribs >= 2, "-fe_grid_long_ribs and -fe_grid_trans_ribs must be >= 2");
  e.require(g.rib_width > 0 && g.rib_thickness > 0,
            "-fe_grid_rib_width and -fe_grid_rib_thickness must be > 0 (m)");
  // The pitch is (size - rib width)/(ribs - 1); an aperture needs pitch > rib width.
  if (r.long_ribs >= 2 && r.trans_ribs >= 2)
    e.require(g.rib_width * r.trans_ribs < g.length && g.rib_width * r.long_ribs < g.width,
              "-fe_grid_rib_width must be smaller than the rib pitch ((size - rib width)/(ribs - 1)): no "
              "apertures left; widen -fe_grid_length/-fe_grid_width or thin the ribs");
  e.require(r.center.size() == 2, "-fe_grid_center needs 2 values x,y (m)");
  e.require(r.seg_el >= 1 && r.width_el >= 1 && r.thick_el >= 1,
            "-fe_grid_segment_elements, -fe_grid_width_elements, -fe_grid_thickness_elements must be >= 1");
  for (const auto *m : {&o.grid_material, &o.formation_material}) {
    const char *which = m == &o.grid_material ? "grid" : "formation";
    e.require(m->young > 0, std::string("-fe_") + which + "_young must be > 0 (Pa)");
    e.require(m->poisson > -1 && m->poisson < 0.5,
              std::string("-fe_") + which + "_poisson must be in (-1, 0.5)");
    e.require(m->density > 0, std::string("-fe_") + which + "_density must be > 0 (kg/m^3)");
  }
  e.require(r.fbox.size() == 6 && r.fcavity.size() == 6,
            "-fe_formation_box and -fe_formation_cavity need 6 values xlo,xhi,ylo,yhi,zlo,zhi (m)");
  if (r.fbox.size() == 6)
    e.require(r.fbox[1] > r.fbox[0] && r.fbox[3] > r.fbox[2] && r.fbox[5] > r.fbox[4],
              "-fe_formation_box: each upper bound must exceed its lower bound");
  e.require(o.formation_params.element_size > 0, "-fe_formation_h must be > 0 (m)");
  e.require(o.dr.dt >= 0 && std::isfinite(o.dr.dt), "-fe_dt must be >= 0 (s)");
  e.require(o.dr.dt_safety > 0 && o.dr.dt_safety <= 1, "-fe_dt_safety must be in (0, 1]");
  e.require(o.dr.mass_factor > 0, "-fe_mass_factor must be > 0");
  e.require(r.substeps >= 1, "-fe_substeps must be >= 1");
  e.require(r.subcycles >= 1 && r.subcycles <= 1000, "-fe_subcycles must be in [1, 1000]");
  e.require(o.dr.damping >= 0, "-fe_damping_coefficient must be >= 0 (1/s)");
  e.require(o.dr.tolerance > 0, "-fe_tolerance must be > 0");
  e.require(r.max_steps >= 1, "-fe_max_steps must be >= 1");
  e.require(r.check_every >= 1, "-fe_check_every must be >= 1");
  e.require(r.residual_window >= 0 && r.residual_window <= 1000000,
            "-fe_residual_window must be in [0, 1000000]");
  e.require(r.lanczos >= 2 && r.lanczos <= 10000, "-fe_lanczos_its must be in [2, 10000]");
  e.require(o.dr.lanczos_tolerance > 0 && o.dr.lanczos_tolerance < 1, "-fe_lanczos_tol must be in (0, 1)");
  e.require(
      !(r.element == "hex8_im" && r.kinematics == "total_lagrangian"),
      "-fe_element hex8_im is small-strain only: use -fe_kinematics small_strain, or -fe_element hex8 for "
      "total_lagrangian");
  e.throw_if_any();

  o.grid_layers = static_cast<int>(r.layers);
  o.grid.longitudinal_ribs = static_cast<int>(r.long_ribs);
  o.grid.transverse_ribs = static_cast<int>(r.trans_ribs);
  o.grid.segment_elements = static_cast<int>(r.seg_el);
  o.grid.width_elements = static_cast<int>(r.width_el);
  o.grid.thickness_elements = static_cast<int>(r.thick_el);
  o.grid.center_x = r.center[0];
  o.grid.center_y = r.center[1];
  for (int k = 0; k < 6; ++k) {
    o.formation_params.box[k] = r.fbox[k];
    o.formation_params.cavity[k] = r.fcavity[k];
  }
  o.kinematics = r.kinematics == "total_lagrangian" ? hex8::Kinematics::total_lagrangian
                                                    : hex8::Kinematics::small_strain;
  o.element = r.element == "hex8_im" ? hex8::ElementType::hex8_im : hex8::ElementType::hex8;
  o.dr.mass_scaling = parse_mass_scaling(r.mass_scaling);
  o.dr.damping_mode = parse_damping_mode(r.damping);
  o.dr.max_steps = r.max_steps;
  o.dr.check_every = static_cast<int>(r.check_every);
  o.dr.residual_window = static_cast<int>(r.residual_window);
  o.dr.lanczos_iterations = static_cast<int>(r.lanczos);
  o.substeps = static_cast<int>(r.substeps);
  o.subcycles = static_cast<int>(r.subcycles);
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
