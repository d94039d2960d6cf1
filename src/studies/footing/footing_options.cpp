// The -footing_* options: declared, with their help and ranges, and checked.
#include "studies/footing/footing_options.hpp"

#include "mpi/option_table.hpp"

namespace fedem {

FootingOptions read_footing_options(MPI_Comm comm) {
  FootingOptions f;
  read_options(
      comm, "Strip footing study (-footing_)",
      {
          {"-footing_width", "Footing width B along x", "m", &f.width, Range::greater_than(0)},
          {"-footing_length", "Footing length along y, 0 for the box's width (plane strain)", "m", &f.length,
           Range::at_least(0)},
          {"-footing_height", "Footing thickness", "m", &f.height, Range::greater_than(0)},
          {"-footing_center_x", "Footing centre along x, < 0 for the box's centre", "m", &f.center_x},
          {"-footing_friction", "Friction of the footing's base: rough", "-", &f.friction,
           Range::at_least(0)},
          {"-footing_side_friction",
           "Friction of the footing's sides and top; 0: smooth, the edges of a plate", "-", &f.side_friction,
           Range::at_least(0)},
          {"-footing_u", "Depth of the top geogrid below the footing base", "m", &f.u,
           Range::greater_than(0)},
          {"-footing_h", "Vertical spacing of the geogrids", "m", &f.h, Range::greater_than(0)},
          {"-footing_seat_pressure", "Servo pressure while the footing is seated, before the first increment",
           "Pa", &f.seat_pressure, Range::at_least(0)},
          {"-footing_increment", "Load increment", "Pa", &f.increment, Range::greater_than(0)},
          {"-footing_min_increment", "Smallest load increment, at most -footing_increment", "Pa",
           &f.min_increment, Range::greater_than(0)},
          {"-footing_refine_settlement",
           "An increment settling more than this x B halves the next increments (not the first)", "-",
           &f.refine_settlement, Range::greater_than(0)},
          {"-footing_failure_rule",
           "When an increment has failed: secant (it settled more than -footing_failure_compliance times the "
           "curve's secant at the state held, per kPa of the increment) or settlement (more than "
           "-footing_failure_settlement x B), without equilibrium",
           &f.failure_rule,
           {"secant", "settlement"}},
          {"-footing_failure_compliance",
           "Failure (rule secant): the increment's settlement per kPa above this times the secant's, the "
           "settlement per kPa from the seated footing to the state held",
           "-", &f.failure_compliance, Range::greater_than(1)},
          {"-footing_failure_settlement",
           "Failure (rule settlement, and the first increment under secant): one increment settles on by "
           "more "
           "than this x B without equilibrium",
           "-", &f.failure_settlement, Range::greater_than(0)},
          {"-footing_resolution",
           "A failed increment goes back to the last state held and tries half of it, until the bracket "
           "[held, failed] is no wider than this; 0: the first failure ends the run",
           "Pa", &f.resolution, Range::at_least(0)},
          {"-footing_max_settlement", "Stop at this settlement / B", "-", &f.max_settlement,
           Range::greater_than(0)},
          {"-footing_max_pressure", "Largest pressure applied: the loading stops once it is held", "Pa",
           &f.max_pressure, Range::greater_than(0)},
          {"-footing_gain", "Servo gain", "-", &f.gain, Range::open_closed(0, 1)},
          {"-footing_max_speed", "Fastest footing motion the servo may ask for", "m/s", &f.max_speed,
           Range::greater_than(0)},
          {"-footing_tolerance",
           "Equilibrium: the DE unbalanced-force ratio below this, over all particles and over those within "
           "-footing_mechanism_radius of the footing",
           "-", &f.rule.unbalanced, Range::greater_than(0)},
          {"-footing_mechanism_radius",
           "Equilibrium: the mechanism's particles lie within this x B of the footing's base centre line",
           "-", &f.mechanism_radius, Range::greater_than(0)},
          {"-footing_fe_tolerance",
           "Equilibrium: FE residual ratio below this (it scales with the FE mass scale); 0: not checked",
           "-", &f.rule.fe_residual, Range::at_least(0)},
          {"-footing_rest_speed", "Equilibrium: the footing moves slower than this over the check window",
           "m/s", &f.rest_speed, Range::greater_than(0)},
          {"-footing_sheet_rest_speed",
           "Equilibrium: each sheet's largest sag changes slower than this over the check window", "m/s",
           &f.sheet_rest_speed, Range::greater_than(0)},
          {"-footing_pressure_tolerance",
           "Equilibrium: the pressure averaged over the check window within this fraction of the target", "-",
           &f.pressure_tolerance, Range::open(0, 1)},
          {"-footing_hold_checks", "Equilibrium: an increment is held when this many checks in a row pass",
           "", &f.hold_checks, Range::at_least(1)},
          {"-footing_check_every", "DE steps between equilibrium checks", "", &f.rule.check_every,
           Range::at_least(1)},
          {"-footing_max_steps",
           "DE steps an increment may take; more is failure (the release stage: an error)", "",
           &f.rule.max_steps, Range::at_least(1)},
          {"-footing_field_pressure", "The geogrid fields at this pressure are kept apart", "Pa",
           &f.field_pressure},
          {"-footing_tail_settlement",
           "After the load control ends, push the footing down at -footing_tail_speed from the last state "
           "held to this settlement / B, recording the base's pressure (load_settlement_tail.csv); 0: no "
           "tail",
           "-", &f.tail_settlement, Range::at_least(0)},
          {"-footing_tail_speed", "The footing's speed in the settlement-controlled tail", "m/s",
           &f.tail_speed, Range::greater_than(0)},
          {"-footing_tail_record_every",
           "DE steps between rows of the tail; each row's pressure is their mean", "", &f.tail_record_every,
           Range::at_least(1)},
          {"-footing_make_packing",
           "Make the packing first (the packing stages, saved to -pack_file) when -pack_file does not exist; "
           "false: a missing -pack_file is an error",
           &f.make_packing},
      });
  OptionErrors e;
  e.require(f.min_increment <= f.increment, "-footing_min_increment must be in (0, -footing_increment]");
  e.require(f.tail_settlement <= f.max_settlement,
            "-footing_tail_settlement must be in [0, -footing_max_settlement] (of B)");
  e.require(f.tail_speed <= f.max_speed, "-footing_tail_speed must be in (0, -footing_max_speed] (m/s)");
  e.throw_if_any();
  return f;
}

}  // namespace fedem
