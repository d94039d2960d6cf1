// The multilayer gravitational packing (the paper's method, docs/model.md), as stages any study can
// run before its own: the sand is built in layers. For each layer a cloud of non-overlapping
// spheres (particle_cloud.hpp) with the solid volume that the target porosity needs for the
// layer's thickness is placed above the current surface; it falls under gravity with zero
// friction (particles, walls, facets) while the box shakes laterally, and settles. At a geogrid
// level a sheet and its interface facets are inserted (held rigid): by default it is laid on the
// sand two mean diameters above its level (the particles above removed) and pressed down to it,
// so that the grains under its ribs touch them; the paper's way, the particles above the level
// removed and the sheet laid at it, leaves a loose seam under the ribs (-pack_sheet_placement).
// The next layers settle through its apertures and on its ribs. The top is trimmed flat at the
// sample's height and the sample settles once more.
//
// The plan is fixed by the options, so the stage list is known up front (a resumed run rebuilds
// it): layers fill each interval between grid levels (and the top) in equal layers no thicker than
// -pack_layer_thickness, over-filling by one largest diameter so that the trim leaves a full
// surface at the level.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/equilibrium.hpp"
#include "app/stage.hpp"
#include "dem/particle_cloud.hpp"
#include "studies/common/fe_bodies.hpp"

namespace fedem {

struct DemOptions;

struct PackOptions {
  SizeDistribution sizes;
  double base_z = -1;             // bottom of the sample (m); < 0: the box floor, or the formation's top
  double top_z = 0.70;            // the sample's final surface (m)
  double layer_thickness = 0.05;  // m
  double porosity = 0.36;         // target porosity: each cloud's solid volume (-)
  double cloud_fraction = 0.25;   // solid fraction of a cloud's box (-): sets its height
  std::int64_t seed = 1;
  double friction = 0;   // friction of particles, walls and facets while packing (-)
  bool rolling = false;  // rolling resistance while packing
  double damping = 0.2;  // Cundall local damping while packing (-)
  double viscous = 0;    // background viscous damping while packing (1/s)
  // Young's modulus of the particles and walls while packing (Pa); 0: the run's. Softer contacts
  // allow a step longer by sqrt(E / young) (packing.cpp: set_packing_materials).
  double young = 0;
  // Particles deeper than this below the surface are frozen while a layer settles (m); 0: none.
  double freeze_depth = 0.1;
  double shake_amplitude = 0.25e-3;  // m
  double shake_frequency = 20;       // Hz
  double shake_time = 0.3;           // s of shaking from a cloud's release (then still, to settle)
  std::string shake_axis = "x";      // x, y or xy
  EquilibriumRule settle{5e-2, 0, 500, 0, 400000};  // trims and the final settling; the cap is an error
  // The unbalanced-force ratio at which a layer has settled enough for the next cloud (-); < 0: the
  // settle tolerance. The next layers compact it again; the layer a trim cuts, the trims and the
  // final settling use settle.unbalanced.
  double layer_tolerance = -1;
  EquilibriumRule layer_rule() const {
    EquilibriumRule r = settle;
    if (layer_tolerance > 0) r.unbalanced = layer_tolerance;
    return r;
  }
  // How a sheet is placed on the sand under it: "press" removes the particles reaching above
  // press_depth over the sheet's bottom face, lays the sheet there and presses it down to its
  // level at press_speed, so that the sand under its ribs is in contact with them; "cut" removes
  // every particle reaching above the sheet's bottom face and lays it at its level (the paper's
  // method: it leaves a loose seam under the ribs); "ribs" removes only the particles that
  // overlap the sheet's ribs.
  std::string sheet_placement = "press";
  double press_depth = -1;     // m; < 0: two mean diameters
  double press_speed = 0.05;   // m/s
  std::vector<double> region;  // xlo,xhi,ylo,yhi of the clouds (m); empty: the box inside
  // A two-part shear box (the direct-shear study) to pack into: lx,ly,lower height,upper height (m),
  // centred on the box's floor; empty: none. Its halves are bodies 1 and 2.
  std::vector<double> shear_box;
  std::string file;      // -pack_file: the packing to write (pack study) or read
  std::string out_file;  // where the pack study writes it (default <out_dir>/packing.h5)
};

// Reads the -pack_* options (printing help under -help). Range errors are collective.
PackOptions read_pack_options(MPI_Comm comm);

// Where a packing is written or read: -pack_file (default <out_dir>/packing.h5) with "{N}"
// standing for the number of sheets, one packing per reinforcement (the pack study writes the
// file that the footing study with the same -fe_grid_layers reads).
std::string pack_file_path(const PackOptions &o, const std::string &out_dir, int sheets);

// One step of the plan.
struct PackStep {
  enum Kind { layer, trim, settle } kind;
  double bottom = 0, top = 0;  // layer: the planned interval (m); trim: the level (top)
  int sheet = -1;              // trim at a grid level: the sheet inserted (0 = lowest); -1: the top
};

// What a trim did (the record behind the "removes exactly the particles above it" check): counts
// over all ranks before and after, and the highest id kept (every later particle has a larger
// one, so the particles of later layers can be told apart at the end).
struct TrimRecord {
  double level = 0;  // m: the grid's mid-plane or the sample's top
  double cut = 0;    // m: particles with z + r above it were removed (the sheet's bottom face)
  int sheet = -1;    // the sheet inserted (0 = lowest); -1: the top
  std::int64_t before = 0, above_cut = 0, removed = 0, after = 0, last_id = 0;
  static constexpr int kFields = 8;
  std::vector<double> flat() const;  // for a checkpoint's series, and back
  static TrimRecord from(const double *v);
};

// The packing's stages and the FE sheets it inserts. The DEM must have its container body (body
// 0, the box walls); the packing runs frictionless and restores the run's materials when done.
class Packing {
 public:
  // The sheets are those of `fe` (-fe_grid_layers at -fe_grid_top_z, -fe_grid_spacing apart).
  Packing(const PackOptions &o, const DemOptions &dem_options, const FeOptions &fe, const CouplingParams &cp,
          DemSystem &dem);
  ~Packing();

  int stage_count() const { return static_cast<int>(plan_.size()); }
  const std::vector<PackStep> &plan() const { return plan_; }
  std::unique_ptr<Stage> stage(int index);

  // The FE bodies in the sample so far: the sheets inserted and the formation (the study attaches
  // them to its StudyRun), or nullptr.
  FeBodies *fe() { return fe_.get(); }
  int sheets_inserted() const { return fe_ ? fe_->sheets() : 0; }
  // Collective: builds the FE bodies with the lowest `count` sheets (and the formation, if the
  // options have one), held rigid; attach = false for a resumed run (the coupled checkpoint
  // attaches them). count = 0 without a formation: none.
  // top_lift: the highest sheet built that much above its level (m; see sheet_lift()).
  void rebuild_sheets(int count, bool attach, double top_lift = 0);
  // The lift the FE bodies were built with (m): a pressed sheet keeps its lifted mesh, displaced
  // down to its level; a checkpoint saves it so that a resumed run rebuilds the same mesh.
  double sheet_lift() const { return top_lift_; }
  bool has_formation() const { return fe_o_.formation; }
  // Collective: packing friction on (true) or the run's materials back (false); with -pack_young,
  // the softer contacts and their longer step too.
  void set_packing_materials(bool packing);
  // The packing's step (-pack_young: longer than the run's) set again after a checkpoint's state
  // was read (it brings -dem_dt's when that is given), and the run's step back before the packing
  // is saved (a packing file carries the run's step). No effect without -pack_young.
  void use_packing_step() const;
  void use_run_step() const;
  // Collective: the DEM, which has no particles yet, set up for the clouds of these sizes
  // (DemSystem::start_empty), with the packing's materials.
  void start_in_empty_system();

  const PackOptions &options() const { return o_; }
  // press: how far above its level a sheet is laid before it is pressed down (m).
  double press_depth() const { return o_.press_depth >= 0 ? o_.press_depth : 2 * o_.sizes.mean_diameter; }
  double base() const { return base_; }
  // The trims done so far, in order (a resumed run gets the earlier ones back with set_trims).
  const std::vector<TrimRecord> &trims() const { return trims_; }
  void set_trims(std::vector<TrimRecord> t) { trims_ = std::move(t); }
  // Collective: the deepest overlap of a particle into the ribs of the sheets inserted so far, as a
  // fraction of its radius (0: none touches a rib).
  double deepest_rib_overlap() const;
  // The x-y region the clouds fill (m): the box, -pack_region, or the shear box's inside.
  void cloud_region(double &x0, double &x1, double &y0, double &y1) const;

 private:
  friend class PackLayerStage;
  friend class PackTrimStage;
  void add_shear_box();
  PackOptions o_;
  const DemOptions &dem_o_;
  FeOptions fe_o_;
  CouplingParams cp_;
  std::vector<double> levels_;  // sheet mid-planes, lowest first
  DemSystem &dem_;
  double base_ = 0;
  std::vector<PackStep> plan_;
  std::unique_ptr<FeBodies> fe_;
  double top_lift_ = 0;
  std::vector<TrimRecord> trims_;
  double run_dt_ = 0, soft_dt_ = 0;  // s: the run's step and the packing's with -pack_young
};

// Collective: the highest particle top (z + r) over all ranks (m), or `empty` with no particles.
double surface_height(const DemSystem &dem, double empty);

}  // namespace fedem
