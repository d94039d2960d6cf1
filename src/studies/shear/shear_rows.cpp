#include "studies/shear/shear_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fedem {

ShearResult analyse_shear_rows(const std::vector<double> &rows, const ShearOptions &s) {
  ShearResult out;
  const std::size_t n = rows.size() / kRowWidth;
  if (n < 2) return out;
  auto at = [&](std::size_t i, int c) { return rows[i * kRowWidth + c]; };
  const double travel = at(n - 1, kTravel);
  // tau / sigma averaged over rows within half the smoothing window on either side.
  auto smoothed = [&](int tau, int sigma, std::size_t i) {
    const double h = 0.5 * s.smooth_fraction * s.max_displacement;
    double sum = 0;
    int count = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (std::fabs(at(j, kTravel) - at(i, kTravel)) <= h) sum += at(j, tau) / at(j, sigma), ++count;
    return sum / count;
  };
  std::size_t peak = 0;
  double best = -1e300, best_c = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = smoothed(kTauBox, kSigmaN, i);
    if (r > best) best = r, peak = i;
    best_c = std::max(best_c, smoothed(kTauContacts, kSigmaContacts, i));
  }
  out.peak_ratio = best;
  out.peak_ratio_contacts = best_c;
  out.peak_travel = at(peak, kTravel);
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (at(i, kTravel) >= (1 - s.residual_fraction) * travel) sum += at(i, kTauBox) / at(i, kSigmaN), ++count;
  out.residual_ratio = count ? sum / count : 0;
  // The platen's rise against the travel, a least-squares line over the window at the peak.
  const double h = 0.5 * s.dilation_fraction * s.max_displacement;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = at(i, kTravel), y = at(i, kRise);
    if (std::fabs(x - out.peak_travel) > h) continue;
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
  }
  const double den = m * sxx - sx * sx;
  out.dilation_slope = m >= 2 && den > 0 ? (m * sxy - sx * sy) / den : 0;
  // Past the first tenth of the travel: the box's and the contacts' shear stress, the servo.
  double diff = 0, mean_box = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out.servo_deviation =
        std::max(out.servo_deviation, std::fabs(at(i, kSigmaPlaten) - s.normal_stress) / s.normal_stress);
    out.inertial_max = std::max(out.inertial_max, at(i, kInertial));
    if (at(i, kTravel) < 0.1 * travel) continue;
    diff += at(i, kTauBox) - at(i, kTauContacts);
    mean_box += at(i, kTauBox);
  }
  out.box_contact_difference = mean_box > 0 ? std::fabs(diff) / mean_box : 0;
  return out;
}

std::string shear_csv(const std::vector<double> &rows) {
  std::string t =
      "# direct shear (fedem -study shear), stresses over the box's nominal area: tau from the upper half "
      "(box), the fixed parts and the contacts across the shear plane; sigma_n = platen + weight of the "
      "grains "
      "above the plane; sigma_contacts = the grain-grain contacts' normal force across the plane; "
      "sigma_flange = "
      "what the lower flange carries\n"
      "step,time_s,shear_displacement_mm,tau_box_kPa,tau_fixed_kPa,tau_contacts_kPa,sigma_platen_kPa,"
      "sigma_contacts_kPa,sigma_n_kPa,tau_over_sigma,platen_rise_mm,unbalanced_force_ratio,inertial_number,"
      "sigma_flange_kPa\n";
  char b[400];
  for (std::size_t k = 0; k + kRowWidth <= rows.size(); k += kRowWidth) {
    const double *r = &rows[k];
    std::snprintf(b, sizeof b, "%lld,%.8e,%.6f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6f,%.6f,%.4e,%.4e,%.6g\n",
                  static_cast<long long>(r[kStep]), r[kTime], 1e3 * r[kTravel], 1e-3 * r[kTauBox],
                  1e-3 * r[kTauFixed], 1e-3 * r[kTauContacts], 1e-3 * r[kSigmaPlaten],
                  1e-3 * r[kSigmaContacts], 1e-3 * r[kSigmaN], r[kTauBox] / r[kSigmaN], 1e3 * r[kRise],
                  r[kUnbalanced], r[kInertial], 1e-3 * r[kSigmaFlange]);
    t += b;
  }
  return t;
}

}  // namespace fedem
