// The direct-shear study's options (-shear_*), declared with their ranges.
#include "studies/shear/shear_options.hpp"

#include "mpi/option_table.hpp"

namespace fedem {

ShearOptions read_shear_options(MPI_Comm comm) {
  ShearOptions s;
  read_options(
      comm, "Direct-shear study (-shear_)",
      {
          {"-shear_normal_stress", "Normal stress held on the platen", "Pa", &s.normal_stress,
           Range::greater_than(0)},
          {"-shear_rate", "Speed of the upper half along +x", "m/s", &s.rate, Range::greater_than(0)},
          {"-shear_max_displacement", "Travel of the upper half", "m", &s.max_displacement,
           Range::greater_than(0)},
          {"-shear_gap", "The upper half is lifted by this before it moves; below the smallest diameter", "m",
           &s.gap, Range::at_least(0)},
          {"-shear_wall_friction", "Friction of the halves' inner faces", "-", &s.wall_friction,
           Range::at_least(0)},
          {"-shear_platen_friction", "Friction of the platen's face", "-", &s.platen_friction,
           Range::at_least(0)},
          {"-shear_base_friction", "Friction of the lower half's floor (the container's walls, -dem_walls)",
           "-", &s.base_friction, Range::at_least(0)},
          {"-shear_gain", "Platen servo gain", "-", &s.gain, Range::open_closed(0, 1)},
          {"-shear_max_speed", "Fastest platen motion the servo may ask for", "m/s", &s.max_speed,
           Range::greater_than(0)},
          {"-shear_rest_speed", "Consolidation: the platen moves slower than this", "m/s", &s.rest_speed,
           Range::greater_than(0)},
          {"-shear_stress_tolerance", "Consolidation: the platen's stress within this fraction of the target",
           "-", &s.stress_tolerance, Range::open(0, 1)},
          {"-shear_tolerance", "Consolidation: DE unbalanced-force ratio below this", "-", &s.rule.unbalanced,
           Range::greater_than(0)},
          {"-shear_check_every", "DE steps between consolidation checks", "", &s.rule.check_every,
           Range::at_least(1)},
          {"-shear_max_steps", "DE steps the consolidation may take (more is an error)", "",
           &s.rule.max_steps, Range::at_least(1)},
          {"-shear_record_every", "DE steps between rows of shear.csv", "", &s.record_every,
           Range::at_least(1)},
          {"-shear_band_diameters",
           "Shear-zone thickness in mean diameters: the shear rate is -shear_rate over it", "-",
           &s.band_diameters, Range::greater_than(0)},
          {"-shear_smooth_fraction", "Peak: tau/sigma averaged over this fraction of the travel", "-",
           &s.smooth_fraction, Range::closed_open(0, 1)},
          {"-shear_dilation_fraction",
           "Dilation angle: the platen's rise fitted over this fraction of the travel at the peak", "-",
           &s.dilation_fraction, Range::open(0, 1)},
          {"-shear_residual_fraction",
           "Residual angle: tau/sigma averaged over the last fraction of the travel", "-",
           &s.residual_fraction, Range::open_closed(0, 1)},
          {"-shear_make_packing", "A missing -pack_file is packed by this run (otherwise it is an error)",
           &s.make_packing},
      });
  return s;
}

}  // namespace fedem
