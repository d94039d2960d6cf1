// The packing's options (-pack_*), read and checked in one place (packing.hpp).
#include "mpi/error.hpp"
#include "mpi/options.hpp"
#include "studies/common/packing.hpp"

namespace fedem {

namespace {

PetscErrorCode read_all(MPI_Comm comm, PackOptions &o, long long &seed, long long &check_every,
                        long long &max_steps) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Multilayer gravitational packing (-pack_)", "");
  PetscCall(opt_real(PetscOptionsObject, "-pack_mean_diameter", "Mean particle diameter (m)",
                     &o.sizes.mean_diameter));
  PetscCall(opt_real(PetscOptionsObject, "-pack_sd_diameter", "Standard deviation of the diameters (m)",
                     &o.sizes.sd_diameter));
  PetscCall(opt_real(PetscOptionsObject, "-pack_truncate_sd",
                     "Diameters are kept within mean +- this many standard deviations (-)",
                     &o.sizes.truncate_sd));
  PetscCall(opt_real(PetscOptionsObject, "-pack_base_z",
                     "Bottom of the sample (m); < 0: the box floor, or the top of the formation", &o.base_z));
  PetscCall(opt_real(PetscOptionsObject, "-pack_top_z", "Final surface of the sample (m)", &o.top_z));
  PetscCall(opt_real(PetscOptionsObject, "-pack_layer_thickness", "Largest layer thickness (m)",
                     &o.layer_thickness));
  PetscCall(opt_real(PetscOptionsObject, "-pack_porosity",
                     "Target porosity: each cloud holds the solid volume its layer needs at it (-)",
                     &o.porosity));
  PetscCall(opt_real(PetscOptionsObject, "-pack_cloud_fraction",
                     "Solid fraction of a cloud's box before it falls (-): lower makes the box taller",
                     &o.cloud_fraction));
  PetscCall(opt_int(PetscOptionsObject, "-pack_seed", "Seed of the clouds (the same seed, the same sample)",
                    &seed));
  PetscCall(opt_real(PetscOptionsObject, "-pack_friction",
                     "Friction of particles, walls and interface facets while packing (-)", &o.friction));
  PetscCall(opt_bool(PetscOptionsObject, "-pack_rolling", "Rolling resistance while packing", &o.rolling));
  PetscCall(opt_real(PetscOptionsObject, "-pack_freeze_depth",
                     "Particles deeper than this below the surface are held still while a layer settles "
                     "(m); 0: none",
                     &o.freeze_depth));
  PetscCall(opt_real(PetscOptionsObject, "-pack_damping",
                     "Cundall local damping while packing (-), in [0, 1)", &o.damping));
  PetscCall(opt_real(PetscOptionsObject, "-pack_viscous_damping",
                     "Background viscous damping while packing (1/s): each step v <- v / (1 + c dt); it "
                     "stops a frictionless layer's slow sloshing; 0: none",
                     &o.viscous));
  PetscCall(opt_real(PetscOptionsObject, "-pack_young",
                     "Young's modulus of the particles and walls while packing (Pa): softer contacts "
                     "take a step longer by sqrt(-dem_young / this), their overlaps deeper by as much "
                     "as -dem_young / this; 0: the run's",
                     &o.young));
  PetscCall(opt_real(PetscOptionsObject, "-pack_shake_amplitude",
                     "Amplitude of the box's lateral shaking while a layer settles (m); 0: none",
                     &o.shake_amplitude));
  PetscCall(opt_real(PetscOptionsObject, "-pack_shake_frequency", "Frequency of the shaking (Hz)",
                     &o.shake_frequency));
  PetscCall(opt_real(PetscOptionsObject, "-pack_shake_time",
                     "Simulated seconds a layer is shaken from its release; then the box is still (s)",
                     &o.shake_time));
  PetscCall(opt_choice(PetscOptionsObject, "-pack_shake_axis", "Direction of the shaking", {"x", "y", "xy"},
                       &o.shake_axis));
  PetscCall(opt_real(PetscOptionsObject, "-pack_tolerance",
                     "The sample has settled (after a trim, at the end) when the unbalanced-force "
                     "ratio is below this (-)",
                     &o.settle.unbalanced));
  PetscCall(opt_real(PetscOptionsObject, "-pack_layer_tolerance",
                     "A layer has settled enough for the next cloud when the unbalanced-force ratio is "
                     "below this (-); default: -pack_tolerance",
                     &o.layer_tolerance));
  PetscCall(
      opt_int(PetscOptionsObject, "-pack_check_every", "DE steps between equilibrium checks", &check_every));
  PetscCall(opt_int(PetscOptionsObject, "-pack_max_steps",
                    "DE steps a layer may take to settle; more is an error (-)", &max_steps));
  PetscCall(
      opt_choice(PetscOptionsObject, "-pack_sheet_placement",
                 "How a geogrid sheet is placed: press (lay it -pack_sheet_press_depth above its level, "
                 "the particles above removed, and press it down), cut (remove the particles above "
                 "its bottom face, lay it at its level) or ribs (remove only the particles "
                 "overlapping its ribs)",
                 {"press", "cut", "ribs"}, &o.sheet_placement));
  PetscCall(opt_real(PetscOptionsObject, "-pack_sheet_press_depth",
                     "press: how far above its level a sheet is laid before it is pressed down (m); < 0: "
                     "two mean diameters",
                     &o.press_depth));
  PetscCall(opt_real(PetscOptionsObject, "-pack_sheet_press_speed", "press: the sheet's speed (m/s)",
                     &o.press_speed));
  PetscCall(opt_reals(PetscOptionsObject, "-pack_region",
                      "Clouds' region xlo,xhi,ylo,yhi (m); default: the box", &o.region));
  PetscCall(
      opt_reals(PetscOptionsObject, "-pack_shear_box",
                "Pack into a two-part shear box lx,ly,lower height,upper height (m), centred on the floor",
                &o.shear_box));
  PetscCall(opt_string(PetscOptionsObject, "-pack_file",
                       "Packing file (HDF5) a study starts from; the pack study writes it", &o.file));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

PackOptions read_pack_options(MPI_Comm comm) {
  PackOptions o;
  long long seed = o.seed, check_every = o.settle.check_every, max_steps = o.settle.max_steps;
  FEDEM_PETSC_ALL(read_all(comm, o, seed, check_every, max_steps));
  OptionErrors e;
  e.require(o.sizes.mean_diameter > 0, "-pack_mean_diameter must be > 0 (m)");
  e.require(o.sizes.sd_diameter >= 0, "-pack_sd_diameter must be >= 0 (m)");
  e.require(o.sizes.truncate_sd >= 0 && o.sizes.min_diameter() > 0,
            "-pack_truncate_sd: mean - truncate_sd x SD must stay > 0");
  e.require(o.layer_thickness > o.sizes.max_diameter(),
            "-pack_layer_thickness must exceed the largest diameter (mean + truncate_sd x SD)");
  e.require(o.porosity > 0 && o.porosity < 1, "-pack_porosity must be in (0, 1)");
  e.require(o.cloud_fraction > 0 && o.cloud_fraction <= 0.4,
            "-pack_cloud_fraction must be in (0, 0.4] (random placement jams above about 0.38)");
  e.require(o.friction >= 0, "-pack_friction must be >= 0");
  e.require(o.damping >= 0 && o.damping < 1, "-pack_damping must be in [0, 1)");
  e.require(o.viscous >= 0, "-pack_viscous_damping must be >= 0 (1/s)");
  e.require(o.young >= 0, "-pack_young must be >= 0 (Pa; 0: the run's -dem_young)");
  e.require(o.freeze_depth >= 0, "-pack_freeze_depth must be >= 0 (m)");
  e.require(o.shake_amplitude >= 0, "-pack_shake_amplitude must be >= 0 (m)");
  e.require(o.shake_frequency > 0, "-pack_shake_frequency must be > 0 (Hz)");
  e.require(o.shake_time >= 0, "-pack_shake_time must be >= 0 (s)");
  e.require(o.settle.unbalanced > 0, "-pack_tolerance must be > 0");
  // -1, the default, stands for -pack_tolerance; any other value below it is an error.
  e.require(o.layer_tolerance == -1 || o.layer_tolerance >= o.settle.unbalanced,
            "-pack_layer_tolerance must be >= -pack_tolerance (the final settling is the strict one)");
  e.require(o.press_speed > 0, "-pack_sheet_press_speed must be > 0 (m/s)");
  e.require(check_every >= 1, "-pack_check_every must be >= 1");
  e.require(max_steps >= 1, "-pack_max_steps must be >= 1");
  e.require(
      o.region.empty() || (o.region.size() == 4 && o.region[1] > o.region[0] && o.region[3] > o.region[2]),
      "-pack_region needs xlo,xhi,ylo,yhi with xhi > xlo and yhi > ylo");
  e.require(o.shear_box.empty() || (o.shear_box.size() == 4 && o.shear_box[0] > 0 && o.shear_box[1] > 0 &&
                                    o.shear_box[2] > 0 && o.shear_box[3] > 0),
            "-pack_shear_box needs lx,ly,lower height,upper height, all > 0 (m)");
  e.throw_if_any();
  o.seed = seed;
  o.settle.check_every = check_every;
  o.settle.max_steps = max_steps;
  return o;
}

}  // namespace fedem
