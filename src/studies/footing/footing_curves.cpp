// The footing's CSV files, rewritten whole (atomically) after every increment: the
// load-settlement curve and the geogrid maxima per sheet.
#include <cstdio>

#include "io/json.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

void FootingStudy::write_curves(StudyRun &run) {
  if (run.rank() != 0) return;
  std::string t =
      "# strip footing load-settlement curve (fedem -study footing); B = " + std::to_string(f_.width) +
      " m; settlement from the seated footing; converged = 1 for an increment held in equilibrium; each "
      "increment starts from the state of step start_step (the last one held)\n"
      "pressure_kPa,settlement_mm,s_over_B,measured_pressure_kPa,converged,steps,unbalanced_force_ratio,"
      "fe_residual_ratio,wall_seconds,increment,footing_speed_m_s,step,start_step,mechanism_unbalanced_ratio,"
      "sheet_speed_m_s,window_pressure_kPa,rejected_holds\n";
  char b[400];
  for (std::size_t k = 0; k + kCurveWidth <= curve_.size(); k += kCurveWidth) {
    const double *r = &curve_[k];
    std::snprintf(b, sizeof b,
                  "%.6g,%.6g,%.6g,%.6g,%d,%lld,%.4e,%.4e,%.2f,%d,%.4e,%lld,%lld,%.4e,%.4e,%.6g,%d\n",
                  1e-3 * r[0], 1e3 * r[2], r[2] / f_.width, 1e-3 * r[1], static_cast<int>(r[3]),
                  static_cast<long long>(r[4]), r[5], r[6], r[7], static_cast<int>(r[8]), r[9],
                  static_cast<long long>(r[10]), static_cast<long long>(r[11]), r[12], r[13], 1e-3 * r[14],
                  static_cast<int>(r[15]));
    t += b;
  }
  write_file_atomic(run.out_dir() + "/load_settlement.csv", t);
  if (fe_.grid_layers == 0) return;
  std::string g =
      "# geogrid maxima per sheet at each converged increment; sheet 0 is the lowest\n"
      "pressure_kPa,sheet,max_downward_displacement_mm,max_sxx_MPa,min_sxx_MPa\n";
  for (std::size_t k = 0; k + kProfileWidth <= profiles_.size(); k += kProfileWidth) {
    const double *r = &profiles_[k];
    std::snprintf(b, sizeof b, "%.6g,%d,%.6g,%.6g,%.6g\n", 1e-3 * r[0], static_cast<int>(r[1]), 1e3 * r[2],
                  1e-6 * r[3], 1e-6 * r[4]);
    g += b;
  }
  write_file_atomic(run.out_dir() + "/geogrid_profiles.csv", g);
}

void FootingStudy::write_tail(StudyRun &run) {
  if (run.rank() != 0) return;
  char b[240];
  std::snprintf(b, sizeof b,
                "# strip footing, settlement-controlled tail (fedem -study footing): from the last state "
                "held, the footing pushed down at %.6g m/s; B = %.6g m; pressure_kPa is the base's, "
                "averaged over the row's %lld steps\n",
                f_.tail_speed, f_.width, f_.tail_record_every);
  std::string t = b;
  t += "settlement_mm,s_over_B,pressure_kPa,last_pressure_kPa,step,mechanism_unbalanced_ratio\n";
  for (std::size_t k = 0; k + kTailWidth <= tail_.size(); k += kTailWidth) {
    const double *r = &tail_[k];
    std::snprintf(b, sizeof b, "%.6g,%.6g,%.6g,%.6g,%lld,%.4e\n", 1e3 * r[0], r[0] / f_.width, 1e-3 * r[1],
                  1e-3 * r[2], static_cast<long long>(r[3]), r[4]);
    t += b;
  }
  write_file_atomic(run.out_dir() + "/load_settlement_tail.csv", t);
}

}  // namespace fedem::footing
