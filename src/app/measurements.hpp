// The paper's measurements inside the sample (docs/model.md section 4), requested by -measure_*
// options and taken at the end of named stages: a study's run loop calls at_stage_end(label, dem)
// when a stage ends, and every measurement asked for at that label is written into -out_dir, in
// files named after the measurement and the stage (the label with every character outside
// [A-Za-z0-9._-] replaced by '_'). A list of labels may hold "all": every stage.
//
//   -measure_fabric_at L        fabric_<L>.csv   fabric tensor (Eq. 13), principal values and axes
//                               rose_<L>.csv     contact-orientation histograms, xz, yz, xy planes
//   -measure_stress_at L        stress_<L>.csv   Love-Weber stress (Eq. 14) of a grid of boxes
//                               stress_profile_<L>.csv  the column of boxes on a vertical line
//   -measure_porosity_at L      porosity_<L>.csv exact porosity of a grid of boxes
//   -measure_porosity_change A,B  porosity_change_<A>_to_<B>.csv (both stages' porosity files too)
//   -measure_displacement A,B,..  displacement_<A>_to_<B>.h5/.xdmf: every particle, id order
//   -measure_network_at L       network_<L>.h5, network_<L>.xdmf (the contact force network as
//                               lines) and network_<L>_particles.xdmf (the particles)
//
// CSV files start with '#' comment lines (what, where, which stage), then a header whose columns
// carry their units. How contacts are assigned to regions and boxes: dem/fabric.hpp (by the
// contact point), dem/box_stress.hpp (by the clipped branch segment; walls included). Every
// number written is the same bits at any rank count (exact sums; files in id order).
//
// The displacement's reference stage sets the particles' reference positions (x_ref) at its end,
// so that the particle snapshots report their displacement from that stage too; before it ends
// they count from wherever the run set them (the particles' initial positions).
#pragma once
#include <mpi.h>

#include <map>
#include <string>
#include <vector>

#include "app/summary.hpp"
#include "dem/box_grid.hpp"
#include "dem/box_porosity.hpp"
#include "dem/dem_system.hpp"

namespace fedem {

struct MeasureOptions {
  std::vector<std::string> fabric_at, stress_at, porosity_at, network_at;
  std::vector<std::string> porosity_change;  // {A, B}, or empty
  std::vector<std::string> displacement;     // {reference, later stages...}, or empty
  // xlo,xhi,ylo,yhi,zlo,zhi (m); empty: the DEM box.
  std::vector<double> fabric_region, stress_region, porosity_region;
  std::vector<double> stress_box{0.05, 0.3, 0.025};  // m
  std::vector<double> porosity_box{0.1, 0.3, 0.1};   // m
  std::vector<double> stress_profile;                // x,y of a vertical line (m), or empty
  long long rose_bins = 18;
};

class Measurements {
 public:
  using Options = MeasureOptions;
  // Every -measure_ option, read in one place (its help under -help). Range errors are collective.
  static Options read(MPI_Comm comm);
  // Collective: lays the grids out over their regions (`domain` where none is given); a box size
  // that does not tile its region is a collective error naming the option.
  Measurements(MPI_Comm comm, Options o, std::string out_dir, const Box &domain);

  // Collective: the measurements asked for at the end of `stage_label`, written to out_dir.
  void at_stage_end(const std::string &stage_label, DemSystem &dem);
  // Collective: the seconds spent in each kind of measurement so far, as summary phases.
  void summarize(RunSummary &summary) const;
  bool any() const;

 private:
  std::vector<BoxPorosity> porosity_of(const std::string &label, DemSystem &dem, bool write);
  std::vector<BoxPorosity> earlier_porosity(const std::string &label);
  void write_text(const std::string &name, const std::string &text) const;  // collective
  std::string path(const std::string &name) const { return dir_ + "/" + name; }

  MPI_Comm comm_;
  int rank_ = 0;
  Options o_;
  std::string dir_;
  Box fabric_region_, stress_region_, porosity_region_;
  BoxGrid stress_grid_, profile_grid_, porosity_grid_;
  bool profile_ = false;
  std::map<std::string, std::vector<BoxPorosity>> porosity_;  // by stage, for the change
  std::map<std::string, double> seconds_;                     // by measurement
};

// The part of a file name that a stage label gives.
std::string stage_file_name(const std::string &label);

}  // namespace fedem
