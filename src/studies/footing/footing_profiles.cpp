// The geogrid maxima per sheet at each held increment (series "profiles", geogrid_profiles.csv),
// and the measures of the equilibrium checks: the sheets' largest sag and its rate, the
// mechanism's unbalanced-force ratio.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mpi/reduce.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

void FootingStudy::record_profiles(StudyRun &run, double q) {
  if (!fe_bodies_) return;
  FeModel &model = fe_bodies_->model();
  const FeMesh &mesh = model.mesh();
  std::vector<double> x;
  model.current_positions(x);
  const std::vector<hex8::Stress> stress = model.element_stress();
  const std::vector<int> &groups = fe_bodies_->sheet_groups();
  // Per sheet: max downward displacement, max Sxx, -(min Sxx): one max reduction.
  std::vector<double> v(3 * groups.size(), -std::numeric_limits<double>::max());
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    const auto it = std::find(groups.begin(), groups.end(), mesh.cell_group(c));
    if (it == groups.end()) continue;
    const std::size_t k = static_cast<std::size_t>(it - groups.begin());
    for (int a = 0; a < 8; ++a) {
      const PetscInt n = mesh.cell_nodes(c)[a];
      v[3 * k] = std::max(v[3 * k], -(x[3 * n + 2] - mesh.reference_position(n)[2]));
    }
    v[3 * k + 1] = std::max(v[3 * k + 1], stress[c].sxx);
    v[3 * k + 2] = std::max(v[3 * k + 2], -stress[c].sxx);
  }
  max_over_ranks(run.comm(), v.data(), static_cast<int>(v.size()));
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const double row[kProfileWidth] = {q, static_cast<double>(k), v[3 * k], v[3 * k + 1], -v[3 * k + 2]};
    profiles_.insert(profiles_.end(), row, row + kProfileWidth);
  }
}

double FootingStudy::mechanism_unbalanced() {
  return dem_.unbalanced_force_ratio_near(center_x_, base_z_ + dem_.body(footing_).displacement.z,
                                          f_.mechanism_radius * f_.width);
}

void FootingStudy::sheet_sags(std::vector<double> &sags) {
  sags.clear();
  if (!fe_bodies_) return;
  FeModel &model = fe_bodies_->model();
  const FeMesh &mesh = model.mesh();
  model.current_positions(positions_);
  const std::vector<int> &groups = fe_bodies_->sheet_groups();
  sags.assign(groups.size(), -std::numeric_limits<double>::max());
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    const auto it = std::find(groups.begin(), groups.end(), mesh.cell_group(c));
    if (it == groups.end()) continue;
    double &v = sags[static_cast<std::size_t>(it - groups.begin())];
    for (int a = 0; a < 8; ++a) {
      const PetscInt n = mesh.cell_nodes(c)[a];
      v = std::max(v, -(positions_[3 * n + 2] - mesh.reference_position(n)[2]));
    }
  }
  max_over_ranks(dem_.comm(), sags.data(), static_cast<int>(sags.size()));
}

double FootingStudy::sheet_speed(std::vector<double> &sags, double window) {
  const std::vector<double> before = sags;
  sheet_sags(sags);
  double v = 0;
  for (std::size_t k = 0; k < sags.size() && k < before.size(); ++k)
    v = std::max(v, std::fabs(sags[k] - before[k]) / window);
  return v;
}

}  // namespace fedem::footing
