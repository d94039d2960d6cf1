// Where the footing's sample comes from: the packing file of -pack_file (made by -study pack or an
// earlier footing run), checked against this run's sheets and surface; without one the run plans
// the packing stages itself and saves the packing when they end.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mpi/error.hpp"
#include "studies/common/pack_file.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

void FootingStudy::open_packing(StudyRun &run) {
  MPI_Comm comm = dem_.comm();
  if (pack_file_exists(comm, pack_path_)) {
    const PackFileInfo info = read_pack_file(comm, pack_path_, dem_);
    const std::vector<double> want = [&] {
      std::vector<double> z = fe_.layer_heights();
      std::sort(z.begin(), z.end());
      return z;
    }();
    bool same = info.sheet_levels.size() == want.size() && std::fabs(info.top_z - po_.top_z) < 1e-9;
    for (std::size_t k = 0; same && k < want.size(); ++k)
      same = std::fabs(info.sheet_levels[k] - want[k]) < 1e-9;
    if (!same)
      throw Error("packing file '" + pack_path_ + "' has " + std::to_string(info.sheet_levels.size()) +
                      " geogrid sheet(s) and its surface at z = " + std::to_string(info.top_z) +
                      " m; this run asks for " + std::to_string(want.size()) + " (-fe_grid_layers) at u = " +
                      std::to_string(f_.u) + " m, h = " + std::to_string(f_.h) + " m below -pack_top_z " +
                      std::to_string(po_.top_z) + " m: give another -pack_file",
                  true);
    if (run.rank() == 0)
      std::printf("[footing] packing %s: %lld particles, porosity %.4f, %zu sheet(s)\n", pack_path_.c_str(),
                  static_cast<long long>(info.particles), info.porosity, info.sheet_levels.size());
  } else if (!f_.make_packing) {
    throw Error("packing file '" + pack_path_ +
                    "' does not exist (-pack_file): make it with -study pack (inputs/pack-footing.opts for "
                    "the full-scale samples), or give -footing_make_packing true to make it in this run",
                true);
  } else {
    packing_ = std::make_unique<Packing>(po_, o_, fe_, cp_, dem_);
    pack_stages_ = packing_->stage_count();
    packing_->start_in_empty_system();
    if (run.rank() == 0)
      std::printf("[footing] no packing at %s: the run makes it (%d stages)\n", pack_path_.c_str(),
                  pack_stages_);
  }
}

}  // namespace fedem::footing
