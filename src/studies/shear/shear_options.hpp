// Options of the direct-shear study (-shear_*), read in one place; the study is shear_study.cpp.
#pragma once
#include <mpi.h>

#include <cstdint>

#include "app/equilibrium.hpp"

namespace fedem {

struct ShearOptions {
  double normal_stress = 50e3;     // Pa, held on the platen by the servo
  double rate = 0.01;              // m/s, the upper half's speed along +x
  double max_displacement = 9e-3;  // m of travel of the upper half
  double gap = 0;                  // m the upper half is lifted by before it moves
  double wall_friction = 0;        // the halves' inner faces (-)
  double platen_friction = 1.0;    // the platen's face (-): rough
  double base_friction = 1.0;      // the lower half's floor, the container's walls (-): rough
  double gain = 0.5;               // platen servo gain (-)
  double max_speed = 0.05;         // fastest platen motion the servo may ask for (m/s)
  double rest_speed = 1e-4;        // consolidation: the platen slower than this (m/s)
  double stress_tolerance = 0.01;  // consolidation: the platen's stress within this fraction (-)
  EquilibriumRule rule{1e-2, 0, 500, 0, 400000};  // consolidation; its cap is an error
  std::int64_t record_every = 200;                // DE steps between rows of shear.csv
  double band_diameters = 10;      // shear-zone thickness in mean diameters (the shear rate's length)
  double smooth_fraction = 0.05;   // the peak: tau / sigma averaged over this fraction of the travel
  double dilation_fraction = 0.1;  // the dilation angle: slope fitted over this fraction at the peak
  double residual_fraction = 0.2;  // the residual: mean over the last fraction of the travel
  bool make_packing = false;       // a missing -pack_file is made by the run (else an error)
};

// Collective (range errors too); prints the help under -help.
ShearOptions read_shear_options(MPI_Comm comm);

}  // namespace fedem
