#include "app/held_state.hpp"

#include "app/dem_checkpoint.hpp"
#include "mpi/error.hpp"

namespace fedem {

void HeldState::capture(DemSystem &dem, FeModel *model, DynamicRelaxation *dr, Coupling *coupling) {
  clear();
  dem.export_state(dem_);
  coupled_ = coupling != nullptr;
  if (coupled_) fe_ = capture_coupled_state(*model, *dr, *coupling);
  held_ = true;
}

void HeldState::restore(DemSystem &dem, FeModel *model, DynamicRelaxation *dr, Coupling *coupling) const {
  check_collective(dem.comm(), !held_ ? "no state held to go back to (internal error)"
                               : coupled_ != (coupling != nullptr)
                                   ? "the held state's FE side is not the run's "
                                     "(internal error)"
                                   : "");
  const std::int64_t step = dem.step_count();
  const double time = dem.time();
  // As a restart: the coupling joins the restored lists afterwards (apply_coupled_state).
  if (coupled_) dem.set_external(nullptr);
  dem.restore_state(dem_);
  dem.set_clock(step, time);
  if (coupled_) apply_coupled_state(fe_, *model, *dr, *coupling);
}

void HeldState::write(CheckpointWriter &w, const std::string &group) const {
  w.group(group);
  w.attribute(group, "held", static_cast<std::int64_t>(held_));
  w.attribute(group, "coupled", static_cast<std::int64_t>(coupled_));
  if (!held_) return;
  write_dem_state(w, dem_, group + "/dem");
  if (coupled_) write_coupled_state(w, fe_, group + "/coupled");
}

void HeldState::read(const CheckpointReader &r, const std::string &group, const FeModel *model) {
  clear();
  if (r.int_attribute(group, "held") == 0) return;
  const bool coupled = r.int_attribute(group, "coupled") != 0;
  r.check(coupled != (model != nullptr) ? "holds a state to go back to whose FE side is not this run's" : "");
  dem_ = read_dem_state(r, group + "/dem");
  if (coupled) fe_ = read_coupled_state(r, group + "/coupled", *model);
  coupled_ = coupled;
  held_ = true;
}

void HeldState::clear() {
  held_ = coupled_ = false;
  dem_ = DemState{};
  fe_ = CoupledState{};
}

}  // namespace fedem
