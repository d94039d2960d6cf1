// Options of the strip-footing study (-footing_*), read in one place (footing_options.cpp).
#pragma once
#include <mpi.h>

#include <string>

#include "app/equilibrium.hpp"

namespace fedem {

struct FootingOptions {
  double width = 0.076;         // B along x (m)
  double length = 0;            // along y (m); 0: the box's width
  double height = 0.05;         // thickness of the footing block (m)
  double center_x = -1;         // m; < 0: the box's centre
  double friction = 1.0;        // the base: rough (the paper's)
  double side_friction = 0.0;   // the sides and the top: smooth (a plate's edges)
  double u = 0.025, h = 0.025;  // depth of the top sheet below the base, spacing of the sheets (m)
  double seat_pressure = 1e3;   // Pa
  double increment = 10e3, min_increment = 1.25e3;  // Pa
  double refine_settlement = 0.01;                  // of B, per increment
  double failure_settlement = 0.05;                 // of B, within one increment (rule "settlement")
  // Failure rule: "secant" (an increment settles more than failure_compliance x the curve's secant
  // at the held state, per Pa of the increment) or "settlement" (more than failure_settlement B).
  std::string failure_rule = "secant";
  double failure_compliance = 5;     // -
  double resolution = 2.5e3;         // Pa: bisect a failed increment until the bracket is this narrow; 0: no
  double max_settlement = 0.25;      // of B
  double max_pressure = 2e6;         // Pa
  double gain = 0.5;                 // servo gain (-)
  double max_speed = 0.01;           // m/s
  double rest_speed = 1e-4;          // m/s
  double pressure_tolerance = 0.02;  // -
  // Held after this many checks in a row pass: the unbalanced-force ratio over all particles and
  // over those within mechanism_radius B of the footing, the window's mean pressure, the footing's
  // and the sheets' speed (their largest sag's rate over the window), the FE residual if asked.
  long long hold_checks = 3;
  double mechanism_radius = 3;     // of B
  double sheet_rest_speed = 1e-4;  // m/s
  EquilibriumRule rule{1e-2, 0, 500, 0, 200000};
  double field_pressure = 125e3;  // Pa
  // The settlement-controlled tail after the load control has ended (footing_tail.cpp): the footing
  // pushed down at tail_speed from the last state held to tail_settlement x B (0: no tail), the
  // base's pressure averaged over each row's tail_record_every steps.
  double tail_settlement = 0;  // of B
  double tail_speed = 2.5e-3;  // m/s
  long long tail_record_every = 500;
  bool make_packing = false;  // a missing -pack_file is made by the run (else an error)
};

// Collective (range errors too); prints the help under -help.
FootingOptions read_footing_options(MPI_Comm comm);

}  // namespace fedem
