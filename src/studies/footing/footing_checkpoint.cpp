// The footing's checkpoint: the engine's sections and the study's own state (group "footing":
// the footing body, the increment schedule and the bracket, the curve and profile rows, and in
// "footing/held" the state a failed increment goes back to); footing_resume.cpp reads it.
#include "app/coupled_checkpoint.hpp"
#include "app/dem_checkpoint.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

std::string FootingStudy::save(CheckpointWriter &w) {
  std::string note = write_dem_checkpoint(w, dem_);
  FeBodies *b = released_ ? fe_bodies_.get() : (packing_ ? packing_->fe() : nullptr);
  if (b != nullptr) note += "; " + write_coupled_checkpoint(w, b->model(), b->relaxation(), b->coupling());
  SavedState s;
  s.scalars["pack_stages"] = pack_stages_;
  s.scalars["footing"] = footing_;
  s.scalars["base_z"] = base_z_;
  s.scalars["seated_dz"] = seated_dz_;
  s.scalars["q_next"] = q_next_;
  s.scalars["dq"] = dq_;
  s.scalars["q_held"] = q_held_;
  s.scalars["released"] = released_;
  s.scalars["finished"] = finished_;
  s.scalars["failed"] = failed_;
  s.scalars["sheets"] = b != nullptr ? b->sheets() : 0;
  s.scalars["fe"] = b != nullptr;
  s.scalars["sheet_lift"] = !released_ && packing_ ? packing_->sheet_lift() : 0.0;
  s.scalars["curve_width"] = kCurveWidth;
  s.scalars["held_increments"] = held_increments_;
  s.scalars["q_failed"] = q_failed_;
  s.scalars["s_held"] = s_held_;
  s.scalars["go_backs"] = static_cast<double>(go_backs_);
  s.series["curve"] = curve_;
  s.series["profiles"] = profiles_;
  s.series["k0"] = k0_;
  s.series["tail"] = tail_;
  s.scalars["tail_done"] = tail_done_;
  s.write(w, "footing");
  // The state a failed increment goes back to (the loading's; empty before it).
  held_.write(w, "footing/held");
  return note;
}

}  // namespace fedem::footing
