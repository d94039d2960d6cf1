// Uniaxial tension of one geogrid sheet (the SS-0 index test: secant modulus at 2 % strain, per
// metre of width). The sheet is gripped on its two end faces (x = x_min and x = x_max of the
// sheet, the outer faces of the first and last transverse ribs, 760 mm apart for SS-0): all
// components fixed at x_min, x_max displaced by strain x grip length along x with y and z held
// (clamping grips). The pull force is the x reaction at the moving grip.
//
// Two strain measures: grip-to-grip (stretch / grip length: the whole sheet, junctions included;
// the SS-0 index test's measure) and a rib gauge (the mean strain of the longitudinal rib segments
// between junctions, as an extensometer on the ribs reads it). At a junction the rib's tension
// spreads sideways into the transverse rib, so a junction strains less than a bare rib and the
// grip-to-grip stiffness is above E w t / pitch_y: by about 1.2 % in the converged limit, but by
// 5.1 % at the paper's 4 bricks per segment and 1 across a rib with hex8 (4.8 % with hex8_im),
// since coarse bricks cannot follow the spreading at the re-entrant corners (32 per segment and 2
// across: +1.9 % / +1.6 %; the table is in inputs/geogrid-tension.opts). The rib-gauge stiffness
// is the rib section's, within 1 % of E w t / pitch_y at any of those meshes.
//
// Width per rib: a sheet cut from a roll carries one longitudinal rib per pitch, so the stiffness
// per metre of width is force / (strain x ribs x pitch_y); the expected value is E w t / pitch_y
// (183.84 kN/m for the SS-0 defaults: pitch (300 - 3)/10 = 29.7 mm).
#pragma once
#include "fem/fe_model.hpp"
#include "fem/geogrid_mesh.hpp"

namespace fedem {

struct TensionGrips {
  double x_lo = 0, x_hi = 0;   // grip faces (m)
  double grip_length = 0;      // x_hi - x_lo (m)
  double stretch = 0;          // imposed displacement of the x_hi grip (m)
  double tributary_width = 0;  // ribs x pitch_y (m)
};

// Collective: sets the grips on `model` (a mesh holding the one sheet described by p) and starts
// from the uniform stretch u_x = strain (x - x_lo), which dynamic relaxation then corrects.
TensionGrips grip_for_tension(FeModel &model, const GeogridParams &p, double strain);
// Collective: x reaction (N) at the moving grip for the current displacement.
double grip_force(FeModel &model, const TensionGrips &g);
// Collective: mean x strain of the longitudinal rib segments (-).
double rib_gauge_strain(const FeModel &model, const GeogridParams &p);
// E w t / pitch_y (N/m).
double expected_tension_stiffness(const GeogridParams &p, double young);

}  // namespace fedem
