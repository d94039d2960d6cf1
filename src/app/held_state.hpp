// A run's whole state held in memory, to go back to later in the same run: the footing's last
// held load increment, to which a failed increment returns (studies/footing). It is what a
// checkpoint holds (dem_checkpoint.hpp, coupled_checkpoint.hpp), kept as data: the particles with
// their contact records (particle, wall and facet springs), the bodies' motion, the slabs and, in
// a coupled run, the FE state, the dynamic relaxation's and the coupled cycle's. restore() puts it
// back as a restart from a checkpoint does, bit for bit (test held_state_restore), except the DE
// step count and time, which go on from where the run is (DemSystem::set_clock: the snapshots'
// and checkpoints' step numbers keep rising). write() and read() keep it in a group of a
// checkpoint, so that a resumed run can still go back to it.
//
// Cost: a copy of the DEM state (about 0.5 kB per particle with its records) and of the FE rows;
// a capture is a pass over the particles (the export a checkpoint makes), no file.
#pragma once
#include <cstdint>
#include <string>

#include "app/coupled_checkpoint.hpp"
#include "dem/dem_system.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

class HeldState {
 public:
  bool empty() const { return !held_; }
  bool coupled() const { return coupled_; }
  // The DE step it was captured at.
  std::int64_t step() const { return dem_.step; }
  // Collective: the state now (the FE side when `coupling` is given; then model and dr too).
  // Changes nothing: the run goes on bitwise as if it had not been taken.
  void capture(DemSystem &dem, FeModel *model, DynamicRelaxation *dr, Coupling *coupling);
  // Collective: the run's state becomes the held one (the same FE side as captured).
  void restore(DemSystem &dem, FeModel *model, DynamicRelaxation *dr, Coupling *coupling) const;
  // Collective: into group `group` of a checkpoint (made here; its parent made already), and back.
  // `model` is the run's FE model, nullptr without one (the file's state must then have none).
  void write(CheckpointWriter &w, const std::string &group) const;
  void read(const CheckpointReader &r, const std::string &group, const FeModel *model);
  void clear();

 private:
  bool held_ = false, coupled_ = false;
  DemState dem_;
  CoupledState fe_;
};

}  // namespace fedem
