// The strip footing on (geogrid-reinforced) sand (the paper's study A): `-study footing`, its
// study and stage types. One file per job:
//   footing_study.cpp     the study: set-up, stages, the footing body and its servo, the entry point
//   footing_options.cpp   the -footing_* options
//   footing_stage.cpp     the release stage and the load increments (the stop rules)
//   footing_packing.cpp   the saved packing looked up and checked, or the packing stages planned
//   footing_resume.cpp    a run resumed from a checkpoint
//   footing_profiles.cpp  the geogrid maxima per sheet at each held increment
//   footing_bracket.cpp   the end of an increment: the failure rule, the state held and gone back to,
//                         the bisection of the bracket [held, failed]
//   footing_tail.cpp      the settlement-controlled tail after the load control
//   footing_curves.cpp    load_settlement.csv, load_settlement_tail.csv and geogrid_profiles.csv
//   footing_k0.cpp        the stress state beside and under the footing at the end of the release
//   footing_checkpoint.cpp  the study's checkpoint section (group "footing")
//   footing_summary.cpp   the results in summary.json
//
// footing_study.cpp says what the study does.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/equilibrium.hpp"
#include "app/held_state.hpp"
#include "app/stage.hpp"
#include "app/study_run.hpp"
#include "coupling/coupling_options.hpp"
#include "dem/dem_options.hpp"
#include "fem/fe_options.hpp"
#include "studies/common/fe_bodies.hpp"
#include "studies/common/packing.hpp"
#include "studies/footing/footing_options.hpp"

namespace fedem {
class Checkpointing;
class RunSummary;
}  // namespace fedem

namespace fedem::footing {

// One row of the load-settlement curve, kept flat in the study's state (series "curve"): q, sigma,
// s, converged, steps, unbalanced, fe residual, wall s, increment, footing speed, the DE step of
// the record (the snapshot files of the increment carry it in their names), the DE step of the
// state it started from (the previous held row's, or the seated footing's), the mechanism's
// unbalanced-force ratio, the sheets' speed, the window's mean pressure, the passing streaks broken.
constexpr int kCurveWidth = 16;
// One row of the settlement-controlled tail (series "tail"): s (m), the base's pressure averaged
// over the row's window and its last sample (Pa), the DE step, the mechanism's unbalanced-force
// ratio.
constexpr int kTailWidth = 5;
// One row of geogrid_profiles.csv (series "profiles").
constexpr int kProfileWidth = 5;  // q, sheet, max downward displacement, max Sxx, min Sxx

class FootingStudy;

// The release stage (target = the seating pressure) and the load increments (target = q).
class FootingStage : public Stage {
 public:
  FootingStage(FootingStudy &study, std::string label, double target, bool release);
  void begin(StudyRun &run) override;
  StageStatus after_step(StudyRun &run) override;
  void end(StudyRun &run, StageStatus status) override;
  std::string failure() const override { return failure_; }
  std::string progress(StudyRun &run) override;
  double eta_seconds(double rate) const override { return watch_.eta_seconds(rate); }
  void save(SavedState &s) const override;
  void load(const SavedState &s) override;
  double target() const { return target_; }
  bool release() const { return release_; }
  double sigma() const { return sigma_; }
  // The last check's: the servo's pressure averaged over its window (Pa), the footing's and the
  // sheets' speed over it (m/s), the mechanism's unbalanced-force ratio; the passing streaks broken.
  double sigma_mean() const { return sigma_mean_; }
  double speed() const { return speed_; }
  double sheet_speed() const { return sheet_speed_; }
  double mechanism() const { return mechanism_; }
  std::int64_t rejected() const { return rejected_; }
  const EquilibriumWatch &watch() const { return watch_; }
  double start_settlement() const { return s_start_; }

 private:
  FootingStudy &study_;
  double target_;
  bool release_;
  EquilibriumWatch watch_;
  double s_start_ = 0, s_check_ = 0, sigma_ = 0, speed_ = 0;
  double failure_limit_ = 0;  // settlement within the increment that is failure (m)
  double sigma_sum_ = 0, sigma_mean_ = 0, mechanism_ = -1, sheet_speed_ = 0;
  std::int64_t sigma_steps_ = 0, streak_ = 0, rejected_ = 0;
  std::vector<double> sags_;  // each sheet's largest sag at the last check (m)
  std::string failure_;
};

// The settlement-controlled tail (footing_tail.cpp): from the last state held, the footing pushed
// down at -footing_tail_speed to -footing_tail_settlement x B; a row every
// -footing_tail_record_every steps.
class FootingTail : public Stage {
 public:
  explicit FootingTail(FootingStudy &study) : Stage("tail"), study_(study) {}
  void begin(StudyRun &run) override;
  StageStatus after_step(StudyRun &run) override;
  std::string progress(StudyRun &run) override;
  double eta_seconds(double steps_per_second) const override;
  void save(SavedState &s) const override;
  void load(const SavedState &s) override;

 private:
  FootingStudy &study_;
  double q_sum_ = 0, q_last_ = 0, q_mean_ = 0;  // Pa: the window's sum of samples, the last sample and mean
  std::int64_t samples_ = 0;
  double remaining_steps_ = -1;
};

class FootingStudy : public Study {
 public:
  FootingStudy(const std::string &out_dir, const DemOptions &o, const FeOptions &fe, const CouplingParams &cp,
               const PackOptions &po, const FootingOptions &f, DemSystem &dem, Checkpointing &ck,
               RunSummary &summary);
  std::string name() const override { return "footing"; }
  std::unique_ptr<Stage> stage(int index) override;
  bool stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) override;
  std::string save(CheckpointWriter &w) override;

  // Collective: sets everything up (a fresh run or a resumed one); returns where to start.
  StudyPosition start(StudyRun &run);
  // The DEM state's rebuild count once set up (a packing file's or a checkpoint's state carries
  // its own): the summary reports the rebuilds of this run.
  void mark_start() { rebuilds_at_start_ = dem_.rebuild_count(); }
  void finish(StudyRun &run);

  // --- what the stages use ---
  const FootingOptions &f() const { return f_; }
  int footing() const { return footing_; }
  double area() const { return width_y_ * f_.width; }
  // Settlement since the footing was seated (m, positive downwards).
  double settlement() const { return -(dem_.body(footing_).displacement.z - seated_dz_); }
  void place_footing(StudyRun &run);
  void release_sheets(StudyRun &run);
  BodyMotion servo(double target) const;
  // The pressure of the state an increment starts from: the last increment held, or the seated
  // footing's seating pressure.
  double q_from() const { return held_increments_ > 0 ? q_held_ : f_.seat_pressure; }
  // The settlement within an increment to `target` beyond which it has failed (m; the failure
  // rule, footing_bracket.cpp), and the rule's verdict in words.
  double failure_limit(double target) const;
  // The curve's secant at the held state: its settlement per Pa from the seated footing (m/Pa).
  double secant() const;
  std::string failure_words(double settled, double target) const;
  // Collective: the unbalanced-force ratio of the particles within -footing_mechanism_radius B of
  // the base's centre line; each sheet's largest downward displacement (m; none without sheets),
  // and the largest rate of change of those since `sags` over `window` s (sags updated).
  double mechanism_unbalanced();
  void sheet_sags(std::vector<double> &sags);
  double sheet_speed(std::vector<double> &sags, double window);
  // The tail (footing_tail.cpp): whether it is still to run; collective: its start from the last
  // state held (gone back to if the last increment failed) and the footing's motion; a row of it.
  bool tail_wanted() const;
  void start_tail(StudyRun &run);
  void add_tail_row(StudyRun &run, const double (&row)[kTailWidth]);
  void end_tail() { tail_done_ = true; }
  double tail_target() const { return f_.tail_settlement * f_.width; }

 private:
  // Collective: the study's state and the engine's back from the -restart checkpoint
  // (footing_resume.cpp); returns where the run resumes.
  StudyPosition resume(StudyRun &run);
  // Collective: the saved packing read and checked against this run's sheets, or the packing
  // stages planned when there is none (footing_packing.cpp).
  void open_packing(StudyRun &run);
  // The end of a load increment, held or failed: its row, the held state kept or gone back to,
  // the next target (footing_bracket.cpp). Returns whether the loading goes on.
  bool increment_finished(StudyRun &run, int index, FootingStage &stage, StageStatus status);
  // Collective: the run's state becomes the one to go back to (after the release and each
  // increment held), or the run goes back to it.
  void hold_state();
  void restore_held();  // the held state back, not counted (the tail's start)
  void go_back(StudyRun &run);
  void report_bracket();
  void write_curves(StudyRun &run);
  void write_tail(StudyRun &run);
  void report_tail();
  // The target pressure at settlement ratio s/B on the held curve (Pa); NaN when not reached.
  double pressure_at(double ratio) const;
  void record_profiles(StudyRun &run, double q);
  // Collective, at the end of the release: the Love-Weber stress in the boxes beside and under the
  // footing (footing_k0.cpp), for summary.json's k0_at_release.
  void measure_k0(StudyRun &run);
  void report_k0();
  void add_curve_steps(int width, std::int64_t next_stage_start);
  void add_footing_body(double base_z);
  // Table 1 for the loading: the run's particle and wall materials and damping (-dem_*).
  void use_run_materials();
  Vec3 gravity() const { return o_.params.gravity; }

  const DemOptions &o_;
  FeOptions fe_;
  CouplingParams cp_;
  PackOptions po_;
  FootingOptions f_;
  DemSystem &dem_;
  Checkpointing &ck_;
  RunSummary &summary_;
  std::unique_ptr<Packing> packing_;
  std::unique_ptr<FeBodies> fe_bodies_;
  int pack_stages_ = 0;
  std::string pack_path_;
  double width_y_ = 0, center_x_ = 0, center_y_ = 0;
  // State (checkpointed in group "footing"):
  int footing_ = -1;      // the footing's body index, once placed
  double base_z_ = 0;     // the footing's base when placed (m)
  double seated_dz_ = 0;  // its vertical displacement when seated (m)
  double q_next_ = 0, dq_ = 0, q_held_ = 0;
  bool released_ = false, finished_ = false, failed_ = false;
  // The bracket: increments held; the settlement of the last one; the lowest target that failed
  // from the held states (0: none); how often the run went back; the state it goes back to
  // (checkpointed in "footing/held").
  int held_increments_ = 0;
  double s_held_ = 0, q_failed_ = 0;
  std::int64_t go_backs_ = 0;
  HeldState held_;
  std::vector<double> curve_, profiles_;
  // The tail's rows, and whether it has ended.
  std::vector<double> tail_;
  bool tail_done_ = false;
  std::vector<double> positions_;  // the FE nodes' current positions (scratch of sheet_sags)
  // At the end of the release (series "k0"): the box height (m), then per box group (under, upper
  // and lower; beside, upper and lower) sigma_xx, sigma_yy, sigma_zz (Pa); empty if not measured.
  std::vector<double> k0_;
  std::int64_t rebuilds_at_start_ = 0;
};

}  // namespace fedem::footing
