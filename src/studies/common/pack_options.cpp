// The packing's options (-pack_*), declared and checked in one place (packing.hpp).
#include "mpi/error.hpp"
#include "mpi/option_table.hpp"
#include "studies/common/packing.hpp"

namespace fedem {

PackOptions read_pack_options(MPI_Comm comm) {
  PackOptions o;
  SizeDistribution &d = o.sizes;
  read_options(
      comm, "Multilayer gravitational packing (-pack_)",
      {
          {"-pack_mean_diameter", "Mean particle diameter", "m", &d.mean_diameter, Range::greater_than(0)},
          {"-pack_sd_diameter", "Standard deviation of the diameters", "m", &d.sd_diameter,
           Range::at_least(0)},
          {"-pack_truncate_sd", "Diameters are kept within mean +- this many standard deviations", "-",
           &d.truncate_sd, Range::at_least(0)},
          {"-pack_base_z", "Bottom of the sample, < 0 for the box floor or the top of the formation", "m",
           &o.base_z},
          {"-pack_top_z", "Final surface of the sample", "m", &o.top_z},
          {"-pack_layer_thickness", "Largest layer thickness, above the largest diameter", "m",
           &o.layer_thickness, Range::greater_than(0)},
          {"-pack_porosity", "Target porosity: each cloud holds the solid volume its layer needs at it", "-",
           &o.porosity, Range::open(0, 1)},
          {"-pack_cloud_fraction",
           "Solid fraction of a cloud's box before it falls: lower makes the box taller (random placement "
           "jams above about 0.38)",
           "-", &o.cloud_fraction, Range::open_closed(0, 0.4)},
          {"-pack_seed", "Seed of the clouds (the same seed, the same sample)", "", &o.seed},
          {"-pack_friction", "Friction of particles, walls and interface facets while packing", "-",
           &o.friction, Range::at_least(0)},
          {"-pack_rolling", "Rolling resistance while packing", &o.rolling},
          {"-pack_freeze_depth",
           "Particles deeper than this below the surface are held still while a layer settles (0: none)", "m",
           &o.freeze_depth, Range::at_least(0)},
          {"-pack_damping", "Cundall local damping while packing", "-", &o.damping, Range::closed_open(0, 1)},
          {"-pack_viscous_damping",
           "Background viscous damping while packing: each step v <- v / (1 + c dt); it stops a "
           "frictionless layer's slow sloshing (0: none)",
           "1/s", &o.viscous, Range::at_least(0)},
          {"-pack_young",
           "Young's modulus of the particles and walls while packing: softer contacts take a step longer "
           "by sqrt(-dem_young / this), their overlaps deeper by as much as -dem_young / this (0: the "
           "run's)",
           "Pa", &o.young, Range::at_least(0)},
          {"-pack_shake_amplitude", "Amplitude of the box's lateral shaking while a layer settles (0: none)",
           "m", &o.shake_amplitude, Range::at_least(0)},
          {"-pack_shake_frequency", "Frequency of the shaking", "Hz", &o.shake_frequency,
           Range::greater_than(0)},
          {"-pack_shake_time", "Simulated time a layer is shaken from its release; then the box is still",
           "s", &o.shake_time, Range::at_least(0)},
          {"-pack_shake_axis", "Direction of the shaking", &o.shake_axis, {"x", "y", "xy"}},
          {"-pack_tolerance",
           "The sample has settled (after a trim, at the end) when the unbalanced-force ratio is below this",
           "-", &o.settle.unbalanced, Range::greater_than(0)},
          {"-pack_layer_tolerance",
           "A layer has settled enough for the next cloud when the unbalanced-force ratio is below this, "
           "at least -pack_tolerance",
           "-", &o.layer_tolerance, Range::greater_than(0).or_value(-1, "-pack_tolerance")},
          {"-pack_check_every", "DE steps between equilibrium checks", "", &o.settle.check_every,
           Range::at_least(1)},
          {"-pack_max_steps", "DE steps a layer may take to settle; more is an error", "",
           &o.settle.max_steps, Range::at_least(1)},
          {"-pack_sheet_placement",
           "How a geogrid sheet is placed: press (lay it -pack_sheet_press_depth above its level, the "
           "particles above removed, and press it down), cut (remove the particles above its bottom face, "
           "lay it at its level) or ribs (remove only the particles overlapping its ribs)",
           &o.sheet_placement,
           {"press", "cut", "ribs"}},
          {"-pack_sheet_press_depth",
           "press: how far above its level a sheet is laid before it is pressed down, < 0 for two mean "
           "diameters",
           "m", &o.press_depth},
          {"-pack_sheet_press_speed", "press: the sheet's speed", "m/s", &o.press_speed,
           Range::greater_than(0)},
          {"-pack_region", "Clouds' region xlo,xhi,ylo,yhi (default: the box)", "m", &o.region, 4},
          {"-pack_shear_box",
           "Pack into a two-part shear box lx,ly,lower height,upper height, centred on the floor", "m",
           &o.shear_box, 4, Range::greater_than(0)},
          {"-pack_file", "Packing file (HDF5) a study starts from; the pack study writes it", &o.file},
      });
  OptionErrors e;
  e.require(d.min_diameter() > 0, "-pack_truncate_sd: mean - truncate_sd x SD must stay > 0");
  e.require(o.layer_thickness > d.max_diameter(),
            "-pack_layer_thickness must exceed the largest diameter (mean + truncate_sd x SD)");
  // -1, the default, stands for -pack_tolerance; any other value below it is an error.
  e.require(o.layer_tolerance == -1 || o.layer_tolerance >= o.settle.unbalanced,
            "-pack_layer_tolerance must be >= -pack_tolerance (the final settling is the strict one)");
  e.require(o.region.empty() || (o.region[1] > o.region[0] && o.region[3] > o.region[2]),
            "-pack_region needs xlo,xhi,ylo,yhi with xhi > xlo and yhi > ylo");
  e.throw_if_any();
  return o;
}

}  // namespace fedem
