// The stress state the loading starts from (summary.json, k0_at_release): the Love-Weber stress
// (dem/box_stress.hpp: every contact, the walls', the footing's and the sheets' facets' too) at the
// end of the release, in boxes B long along x and as long as the footing along y, in two layers
// from the base down to 2 B under it (or to the floor, if nearer): under the footing (its centre
// line) and beside it (centred 2 B from the centre line on both sides, where the footing's seating
// pressure hardly reaches). K0 = sigma_xx / sigma_zz, the horizontal stress across the footing's
// axis over the vertical: the sample was packed frictionless and then given its friction, so its
// K0 is what the packing left, not a value chosen.
#include <algorithm>
#include <cstdio>

#include "app/summary.hpp"
#include "dem/box_stress.hpp"
#include "dem/measured_contacts.hpp"
#include "mpi/error.hpp"
#include "studies/footing/footing_study.hpp"

namespace fedem::footing {

namespace {

// The box groups of k0_: under the footing (upper, lower layer), beside it (upper, lower).
constexpr int kGroups = 4;
constexpr const char *kGroupNames[kGroups] = {"under_upper", "under_lower", "beside_upper", "beside_lower"};

}  // namespace

void FootingStudy::measure_k0(StudyRun &run) {
  k0_.clear();
  const Box &d = dem_.params().domain;
  const double B = f_.width, base = base_z_ + dem_.body(footing_).displacement.z;
  const double bottom = std::max(d.lo.z, base - 2 * B);
  // Five boxes of B along x, centred on the footing: under it the middle one, beside it the ends.
  const Box region{{center_x_ - 2.5 * B, center_y_ - 0.5 * width_y_, bottom},
                   {center_x_ + 2.5 * B, center_y_ + 0.5 * width_y_, base}};
  if (region.lo.x < d.lo.x - 1e-12 || region.hi.x > d.hi.x + 1e-12 || !(base > bottom)) {
    if (run.rank() == 0)
      std::printf(
          "[footing] k0 at release not measured: the boxes 2.5 B either side of the footing leave the box\n");
    return;
  }
  BoxGrid grid;
  const std::string bad = make_box_grid(region, {B, width_y_, 0.5 * (base - bottom)}, grid);
  if (!bad.empty()) throw Error("k0 at release: " + bad + " (internal error)", true);
  const std::vector<BoxStress> boxes =
      reduce_box_stress(run.comm(), grid, stress_sums(grid, measured_contacts(dem_)));
  // Group g: layer 1 (upper) or 0 (lower); under: i = 2, beside: i = 0 and 4 (equal volumes: their
  // mean is the stress of their union).
  k0_.push_back(0.5 * (base - bottom));
  for (int g = 0; g < kGroups; ++g) {
    const int k = g % 2 == 0 ? 1 : 0;
    const std::vector<int> is = g < 2 ? std::vector<int>{2} : std::vector<int>{0, 4};
    for (int a = 0; a < 3; ++a) {
      double sum = 0;
      for (int i : is) sum += boxes[grid.index(i, 0, k)].sigma[a][a];
      k0_.push_back(sum / static_cast<double>(is.size()));
    }
  }
  if (run.rank() == 0)
    std::printf(
        "[footing] K0 at release (sigma_xx / sigma_zz, %.3g m layers from the base): under %.3f, %.3f; "
        "beside %.3f, %.3f\n",
        k0_[0], k0_[1] / k0_[3], k0_[4] / k0_[6], k0_[7] / k0_[9], k0_[10] / k0_[12]);
}

void FootingStudy::report_k0() {
  if (k0_.size() != 1 + 3 * kGroups) return;
  JsonObject k0;
  const double h = k0_[0];
  // The two layers together: their mean stress (equal volumes).
  auto ratio = [&](int g0) {
    return (k0_[1 + 3 * g0] + k0_[1 + 3 * (g0 + 1)]) / (k0_[3 + 3 * g0] + k0_[3 + 3 * (g0 + 1)]);
  };
  k0.set("under", ratio(0));
  k0.set("beside", ratio(2));
  k0.set("layer_height_m", h);
  for (int g = 0; g < kGroups; ++g) {
    const double *s = &k0_[1 + 3 * g];
    JsonObject box;
    const double top = g % 2 == 0 ? 0.0 : h;
    box.set("depth_below_base_m", std::vector<double>{top, top + h});
    box.set("sigma_xx_kPa", 1e-3 * s[0]);
    box.set("sigma_yy_kPa", 1e-3 * s[1]);
    box.set("sigma_zz_kPa", 1e-3 * s[2]);
    box.set("k0", s[0] / s[2]);
    k0.set(kGroupNames[g], box);
  }
  summary_.set("k0_at_release", k0);
}

}  // namespace fedem::footing
