// The rows of shear.csv as the direct-shear study keeps them (flat, kRowWidth numbers a row, in
// SI units), and the angles read from them.
#pragma once
#include <string>
#include <vector>

#include "studies/shear/shear_options.hpp"

namespace fedem {

// One row of shear.csv, kept flat in the study's state (series "rows").
enum Column : int {
  kStep,
  kTime,
  kTravel,         // m
  kTauBox,         // Pa, from the upper half
  kTauFixed,       // Pa, from the fixed parts
  kTauContacts,    // Pa, across the shear plane
  kSigmaPlaten,    // Pa
  kSigmaContacts,  // Pa, across the shear plane
  kSigmaN,         // Pa: the platen's plus the weight of the grains above the plane
  kRise,           // m, the platen's since the shear began (dilation positive)
  kSigmaFlange,    // Pa: what the lower flange carries (the upper sand overhanging the lower half)
  kUnbalanced,
  kInertial,
  kRowWidth
};

// The numbers of a sheared sample, from its rows (every rank has them all).
struct ShearResult {
  double peak_ratio = 0, peak_travel = 0, residual_ratio = 0, dilation_slope = 0;
  double peak_ratio_contacts = 0, box_contact_difference = 0, servo_deviation = 0, inertial_max = 0;
};

// Peak (running mean over smooth_fraction of the travel), residual (mean over the last
// residual_fraction), dilation slope (least squares over dilation_fraction at the peak), and the
// checks (servo deviation, box against contacts past the first tenth, largest inertial number).
ShearResult analyse_shear_rows(const std::vector<double> &rows, const ShearOptions &s);

// shear.csv: a comment line, the header and one line per row (stresses in kPa, lengths in mm).
std::string shear_csv(const std::vector<double> &rows);

}  // namespace fedem
