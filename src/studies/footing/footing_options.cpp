// The -footing_* options: read, with their help, and checked.
#include "studies/footing/footing_options.hpp"

#include <petscsys.h>

#include "mpi/error.hpp"
#include "mpi/options.hpp"

namespace fedem {

namespace {

PetscErrorCode read_all(MPI_Comm comm, FootingOptions &f, long long &check_every, long long &max_steps) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Strip footing study (-footing_)", "");
  PetscCall(opt_real(PetscOptionsObject, "-footing_width", "Footing width B along x (m)", &f.width));
  PetscCall(opt_real(PetscOptionsObject, "-footing_length",
                     "Footing length along y (m); 0: the box's width (plane strain)", &f.length));
  PetscCall(opt_real(PetscOptionsObject, "-footing_height", "Footing thickness (m)", &f.height));
  PetscCall(opt_real(PetscOptionsObject, "-footing_center_x",
                     "Footing centre along x (m); < 0: the box's centre", &f.center_x));
  PetscCall(opt_real(PetscOptionsObject, "-footing_friction", "Friction of the footing's base (-): rough",
                     &f.friction));
  PetscCall(opt_real(PetscOptionsObject, "-footing_side_friction",
                     "Friction of the footing's sides and top (-); 0: smooth, the edges of a plate",
                     &f.side_friction));
  PetscCall(opt_real(PetscOptionsObject, "-footing_u", "Depth of the top geogrid below the footing base (m)",
                     &f.u));
  PetscCall(opt_real(PetscOptionsObject, "-footing_h", "Vertical spacing of the geogrids (m)", &f.h));
  PetscCall(opt_real(PetscOptionsObject, "-footing_seat_pressure",
                     "Servo pressure while the footing is seated, before the first increment (Pa)",
                     &f.seat_pressure));
  PetscCall(opt_real(PetscOptionsObject, "-footing_increment", "Load increment (Pa)", &f.increment));
  PetscCall(opt_real(PetscOptionsObject, "-footing_min_increment", "Smallest load increment (Pa)",
                     &f.min_increment));
  PetscCall(opt_real(PetscOptionsObject, "-footing_refine_settlement",
                     "An increment settling more than this x B halves the next increments (-; not the first)",
                     &f.refine_settlement));
  PetscCall(
      opt_choice(PetscOptionsObject, "-footing_failure_rule",
                 "When an increment has failed: secant (it settled more than -footing_failure_compliance "
                 "times the curve's secant at the state held, per kPa of the increment) or settlement "
                 "(more than -footing_failure_settlement x B), without equilibrium",
                 {"secant", "settlement"}, &f.failure_rule));
  PetscCall(
      opt_real(PetscOptionsObject, "-footing_failure_compliance",
               "Failure (rule secant): the increment's settlement per kPa above this times the secant's, "
               "the settlement per kPa from the seated footing to the state held (-)",
               &f.failure_compliance));
  PetscCall(opt_real(PetscOptionsObject, "-footing_failure_settlement",
                     "Failure (rule settlement, and the first increment under secant): one increment settles "
                     "on by more than this x B without equilibrium (-)",
                     &f.failure_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_resolution",
                     "A failed increment goes back to the last state held and tries half of it, until the "
                     "bracket [held, failed] is no wider than this (Pa); 0: the first failure ends the run",
                     &f.resolution));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_settlement", "Stop at this settlement / B (-)",
                     &f.max_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_pressure",
                     "Largest pressure applied: the loading stops once it is held (Pa)", &f.max_pressure));
  PetscCall(opt_real(PetscOptionsObject, "-footing_gain", "Servo gain (-), in (0, 1]", &f.gain));
  PetscCall(opt_real(PetscOptionsObject, "-footing_max_speed",
                     "Fastest footing motion the servo may ask for (m/s)", &f.max_speed));
  PetscCall(
      opt_real(PetscOptionsObject, "-footing_tolerance",
               "Equilibrium: the DE unbalanced-force ratio below this, over all particles and over those "
               "within -footing_mechanism_radius of the footing (-)",
               &f.rule.unbalanced));
  PetscCall(
      opt_real(PetscOptionsObject, "-footing_mechanism_radius",
               "Equilibrium: the mechanism's particles lie within this x B of the footing's base centre "
               "line (-)",
               &f.mechanism_radius));
  PetscCall(
      opt_real(PetscOptionsObject, "-footing_fe_tolerance",
               "Equilibrium: FE residual ratio below this (-; it scales with the FE mass scale); 0: not "
               "checked",
               &f.rule.fe_residual));
  PetscCall(opt_real(PetscOptionsObject, "-footing_rest_speed",
                     "Equilibrium: the footing moves slower than this over the check window (m/s)",
                     &f.rest_speed));
  PetscCall(
      opt_real(PetscOptionsObject, "-footing_sheet_rest_speed",
               "Equilibrium: each sheet's largest sag changes slower than this over the check window (m/s)",
               &f.sheet_rest_speed));
  PetscCall(opt_real(PetscOptionsObject, "-footing_pressure_tolerance",
                     "Equilibrium: the pressure averaged over the check window within this fraction of the "
                     "target (-)",
                     &f.pressure_tolerance));
  PetscCall(opt_int(PetscOptionsObject, "-footing_hold_checks",
                    "Equilibrium: an increment is held when this many checks in a row pass", &f.hold_checks));
  PetscCall(opt_int(PetscOptionsObject, "-footing_check_every", "DE steps between equilibrium checks",
                    &check_every));
  PetscCall(opt_int(PetscOptionsObject, "-footing_max_steps",
                    "DE steps an increment may take; more is failure (the release stage: an error)",
                    &max_steps));
  PetscCall(opt_real(PetscOptionsObject, "-footing_field_pressure",
                     "The geogrid fields at this pressure are kept apart (Pa)", &f.field_pressure));
  PetscCall(opt_real(PetscOptionsObject, "-footing_tail_settlement",
                     "After the load control ends, push the footing down at -footing_tail_speed from the "
                     "last state held to this settlement / B, recording the base's pressure "
                     "(load_settlement_tail.csv) (-); 0: no tail",
                     &f.tail_settlement));
  PetscCall(opt_real(PetscOptionsObject, "-footing_tail_speed",
                     "The footing's speed in the settlement-controlled tail (m/s)", &f.tail_speed));
  PetscCall(opt_int(PetscOptionsObject, "-footing_tail_record_every",
                    "DE steps between rows of the tail; each row's pressure is the mean over them",
                    &f.tail_record_every));
  PetscCall(opt_bool(PetscOptionsObject, "-footing_make_packing",
                     "Make the packing first (the packing stages, saved to -pack_file) when -pack_file does "
                     "not exist; false: a missing -pack_file is an error",
                     &f.make_packing));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace

FootingOptions read_footing_options(MPI_Comm comm) {
  FootingOptions f;
  long long check_every = f.rule.check_every, max_steps = f.rule.max_steps;
  FEDEM_PETSC_ALL(read_all(comm, f, check_every, max_steps));
  OptionErrors e;
  e.require(f.width > 0, "-footing_width must be > 0 (m)");
  e.require(f.length >= 0, "-footing_length must be >= 0 (m)");
  e.require(f.height > 0, "-footing_height must be > 0 (m)");
  e.require(f.friction >= 0, "-footing_friction must be >= 0");
  e.require(f.side_friction >= 0, "-footing_side_friction must be >= 0");
  e.require(f.u > 0 && f.h > 0, "-footing_u and -footing_h must be > 0 (m)");
  e.require(f.seat_pressure >= 0, "-footing_seat_pressure must be >= 0 (Pa)");
  e.require(f.increment > 0, "-footing_increment must be > 0 (Pa)");
  e.require(f.min_increment > 0 && f.min_increment <= f.increment,
            "-footing_min_increment must be in (0, -footing_increment]");
  e.require(f.refine_settlement > 0, "-footing_refine_settlement must be > 0");
  e.require(f.failure_settlement > 0, "-footing_failure_settlement must be > 0");
  e.require(f.failure_compliance > 1, "-footing_failure_compliance must be > 1");
  e.require(f.resolution >= 0, "-footing_resolution must be >= 0 (Pa)");
  e.require(f.max_settlement > 0, "-footing_max_settlement must be > 0");
  e.require(f.max_pressure > 0, "-footing_max_pressure must be > 0 (Pa)");
  e.require(f.gain > 0 && f.gain <= 1, "-footing_gain must be in (0, 1]");
  e.require(f.max_speed > 0, "-footing_max_speed must be > 0 (m/s)");
  e.require(f.rule.unbalanced > 0, "-footing_tolerance must be > 0");
  e.require(f.rule.fe_residual >= 0, "-footing_fe_tolerance must be >= 0");
  e.require(f.rest_speed > 0, "-footing_rest_speed must be > 0 (m/s)");
  e.require(f.sheet_rest_speed > 0, "-footing_sheet_rest_speed must be > 0 (m/s)");
  e.require(f.mechanism_radius > 0, "-footing_mechanism_radius must be > 0");
  e.require(f.hold_checks >= 1, "-footing_hold_checks must be >= 1");
  e.require(f.pressure_tolerance > 0 && f.pressure_tolerance < 1,
            "-footing_pressure_tolerance must be in (0, 1)");
  e.require(f.tail_settlement >= 0 && f.tail_settlement <= f.max_settlement,
            "-footing_tail_settlement must be in [0, -footing_max_settlement] (of B)");
  e.require(f.tail_speed > 0 && f.tail_speed <= f.max_speed,
            "-footing_tail_speed must be in (0, -footing_max_speed] (m/s)");
  e.require(f.tail_record_every >= 1, "-footing_tail_record_every must be >= 1");
  e.require(check_every >= 1, "-footing_check_every must be >= 1");
  e.require(max_steps >= 1, "-footing_max_steps must be >= 1");
  e.throw_if_any();
  f.rule.check_every = check_every;
  f.rule.max_steps = max_steps;
  return f;
}

}  // namespace fedem
