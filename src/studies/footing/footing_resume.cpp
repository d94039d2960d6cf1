// A footing run resumed from a checkpoint: the study's state (group "footing"), the packing or
// the released sheets it was in, the footing body, the engine's state, in that order.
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
  // The rows are stored flat: a checkpoint from a fedem with other columns cannot be read as ours,
  // except the rows before the step column, whose steps follow from the stage in progress.
  const int width = static_cast<int>(s.get("curve_width", 9));
  const StudyPosition p = read_study_position(r);
  if (width == kCurveWidth - 1 && curve_.size() % width == 0) add_curve_steps(p.stage_start_step);
  if (curve_.size() % kCurveWidth != 0 || (width != kCurveWidth && width != kCurveWidth - 1))
    throw Error("checkpoint '" + r.path() + "' holds load-settlement rows of " + std::to_string(width) +
                    " numbers; this fedem keeps " + std::to_string(kCurveWidth) +
                    " (resume it with the fedem that wrote it)",
                true);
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
  const std::string label = r.string_attribute("study", "stage_label");  // collective
  if (run.rank() == 0)
    std::printf(
        "[checkpoint] resuming %s at step %lld (t = %.6e s), stage %d (%s), %zu increment(s) recorded\n",
        r.path().c_str(), static_cast<long long>(dem_.step_count()), dem_.time(), p.stage, label.c_str(),
        curve_.size() / kCurveWidth);
  ck_.close_restart_file();
  return p;
}

// The rows of a checkpoint written before the curve kept each row's DE step: the stage in
// progress began on the step the last row was recorded, and each row's step is the next row's
// less the next row's own steps.
void FootingStudy::add_curve_steps(std::int64_t next_stage_start) {
  constexpr int w = kCurveWidth - 1;
  const std::size_t n = curve_.size() / w;
  std::vector<double> rows(n * kCurveWidth);
  double step = static_cast<double>(next_stage_start);
  for (std::size_t k = n; k-- > 0;) {
    std::copy(curve_.begin() + static_cast<std::ptrdiff_t>(k * w),
              curve_.begin() + static_cast<std::ptrdiff_t>((k + 1) * w),
              rows.begin() + static_cast<std::ptrdiff_t>(k * kCurveWidth));
    rows[k * kCurveWidth + w] = step;
    step -= curve_[k * w + 4];  // the row's steps
  }
  curve_.swap(rows);
}

}  // namespace fedem::footing
