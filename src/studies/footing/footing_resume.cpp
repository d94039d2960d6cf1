// A footing run resumed from a checkpoint: the study's state (group "footing"), the packing or
// the released sheets it was in, the footing body, the engine's state, in that order.
#include <algorithm>
#include <cstdio>

#include "app/checkpointing.hpp"
#include "app/coupled_checkpoint.hpp"
#include "app/dem_checkpoint.hpp"
#include "mpi/error.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

StudyPosition FootingStudy::resume(StudyRun &run) {
  const CheckpointReader &r = ck_.restart_file();
  const SavedState s = SavedState::read(r, "footing");
  pack_stages_ = static_cast<int>(s.get("pack_stages"));
  footing_ = static_cast<int>(s.get("footing", -1));
  base_z_ = s.get("base_z");
  seated_dz_ = s.get("seated_dz");
  q_next_ = s.get("q_next");
  dq_ = s.get("dq");
  q_held_ = s.get("q_held");
  released_ = s.get("released") != 0;
  finished_ = s.get("finished") != 0;
  failed_ = s.get("failed") != 0;
  curve_ = s.list("curve");
  profiles_ = s.list("profiles");
  k0_ = s.list("k0");
  tail_ = s.list("tail");
  tail_done_ = s.get("tail_done") != 0;
  q_failed_ = s.get("q_failed");
  s_held_ = s.get("s_held", -1);
  go_backs_ = static_cast<std::int64_t>(s.get("go_backs"));
  // The rows are stored flat: a checkpoint from a fedem with other columns cannot be read as ours,
  // except the rows before the step columns, whose steps follow from the stage in progress.
  const int width = static_cast<int>(s.get("curve_width", 10));
  const StudyPosition p = read_study_position(r);
  const bool older = width == 10 || width == 11;
  if (older && curve_.size() % width == 0) add_curve_steps(width, p.stage_start_step);
  if (curve_.size() % kCurveWidth != 0 || (width != kCurveWidth && !older))
    throw Error("checkpoint '" + r.path() + "' holds load-settlement rows of " + std::to_string(width) +
                    " numbers; this fedem keeps " + std::to_string(kCurveWidth) +
                    " (resume it with the fedem that wrote it)",
                true);
  // An earlier fedem's: the last held row's settlement.
  for (std::size_t k = 0; s_held_ < 0 && k < curve_.size(); k += kCurveWidth)
    if (curve_[k + 3] == 1.0 && curve_[k] == q_held_) s_held_ = curve_[k + 2];
  s_held_ = std::max(s_held_, 0.0);
  held_increments_ = static_cast<int>(s.get("held_increments", -1));
  if (held_increments_ < 0) {  // an earlier fedem's: every held row was held from the one before
    held_increments_ = 0;
    for (std::size_t k = 3; k < curve_.size(); k += kCurveWidth) held_increments_ += curve_[k] == 1.0;
  }
  if (pack_stages_ > 0) packing_ = std::make_unique<Packing>(po_, o_, fe_, cp_, dem_);
  if (footing_ >= 0) add_footing_body(base_z_);
  // The materials before the state: setting them asks for a neighbour rebuild, which the
  // restored state must be able to say no to (a rebuild the interrupted run did not make
  // changes the run), and the restored particles take their masses from them.
  if (released_)
    use_run_materials();
  else if (packing_)
    packing_->set_packing_materials(true);
  read_dem_checkpoint(r, dem_);
  // A packing's softer step (-pack_young) before the FE bodies take their interval from it.
  if (!released_ && packing_) packing_->use_packing_step();
  const int sheets = static_cast<int>(s.get("sheets"));
  if (released_ && fe_.grid_layers > 0) {
    fe_bodies_ = std::make_unique<FeBodies>(dem_, fe_, cp_, gravity(), -1, false);
    read_coupled_checkpoint(r, fe_bodies_->model(), fe_bodies_->relaxation(), fe_bodies_->coupling());
    run.attach(&fe_bodies_->coupling(), &fe_bodies_->model(), &fe_bodies_->relaxation());
  } else if (!released_ && s.get("fe") != 0) {
    packing_->rebuild_sheets(sheets, false, s.get("sheet_lift"));
    FeBodies &b = *packing_->fe();
    read_coupled_checkpoint(r, b.model(), b.relaxation(), b.coupling());
    run.attach(&b.coupling(), &b.model(), &b.relaxation());
  }
  // The state a failed increment goes back to, with the FE side just built.
  if (r.has("footing/held"))
    held_.read(r, "footing/held", released_ && fe_bodies_ ? &fe_bodies_->model() : nullptr);
  else if (released_ && run.rank() == 0)
    std::printf(
        "[checkpoint] warning: '%s' holds no state to go back to (an earlier fedem's): a failed "
        "increment ends the loading\n",
        r.path().c_str());
  const std::string label = r.string_attribute("study", "stage_label");  // collective
  if (run.rank() == 0)
    std::printf(
        "[checkpoint] resuming %s at step %lld (t = %.6e s), stage %d (%s), %zu increment(s) recorded\n",
        r.path().c_str(), static_cast<long long>(dem_.step_count()), dem_.time(), p.stage, label.c_str(),
        curve_.size() / kCurveWidth);
  ck_.close_restart_file();
  return p;
}

// The rows of a checkpoint written before the curve kept each row's DE step (`width` 10) or the
// step it started from and the held rule's measures (11); such a run never went back to a held state, so
// every increment began on the step the row before was recorded: the stage in progress began on the step the
// last row was recorded, and each row's step is the next row's less the next row's own steps.
void FootingStudy::add_curve_steps(int width, std::int64_t next_stage_start) {
  const std::size_t n = curve_.size() / static_cast<std::size_t>(width);
  constexpr int kStep = 10, kStart = 11;  // the columns
  std::vector<double> rows(n * kCurveWidth);
  double step = static_cast<double>(next_stage_start);
  for (std::size_t k = n; k-- > 0;) {
    const auto from = curve_.begin() + static_cast<std::ptrdiff_t>(k * static_cast<std::size_t>(width));
    std::copy(from, from + std::min(width, kStep + 1),
              rows.begin() + static_cast<std::ptrdiff_t>(k * kCurveWidth));
    double *r = &rows[k * kCurveWidth];
    if (width <= kStep) r[kStep] = step;
    r[kStart] = r[kStep] - r[4];  // less the row's steps
    step = r[kStart];
    // The measures of the held rule of later fedem (mechanism, sheets, the window's pressure): not
    // measured (-1, the pressure the instantaneous one), no streak broken.
    r[12] = r[13] = -1;
    r[14] = r[1];
    r[15] = 0;
  }
  curve_.swap(rows);
}

}  // namespace fedem::footing
