#include "dem/particle_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fedem {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t mix64(std::uint64_t x) {  // splitmix64's finaliser: a bijective avalanche
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double sphere_volume(double d) {
  return kPi / 6.0 * d * d * d;
}

// Draws from one (seed, stream): a counter that every draw advances.
class Draws {
 public:
  Draws(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {}
  double uniform() { return cloud_uniform(seed_, stream_, counter_++); }
  // Standard normal by Box-Muller (one value per pair of uniforms; simple and reproducible).
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::uint64_t seed_, stream_, counter_ = 0;
};

}  // namespace

double cloud_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const std::uint64_t h = mix64(mix64(mix64(seed) ^ stream) ^ counter);
  return static_cast<double>(h >> 11) * 0x1p-53;
}

double SizeDistribution::mean_volume() const {
  // Simpson's rule over z in [-k, k] of V(mean + z sd) phi(z), normalised by the kept mass.
  const int n = 2000;
  const double k = truncate_sd, h = 2.0 * k / n;
  double num = 0, den = 0;
  for (int i = 0; i <= n; ++i) {
    const double z = -k + i * h, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double phi = std::exp(-0.5 * z * z);
    num += w * phi * sphere_volume(mean_diameter + z * sd_diameter);
    den += w * phi;
  }
  return num / den;
}

std::vector<CloudSphere> make_cloud(const CloudParams &p, std::string &error) {
  error.clear();
  const SizeDistribution &s = p.sizes;
  if (!(s.mean_diameter > 0) || !(s.sd_diameter >= 0) || !(s.truncate_sd >= 0) || !(s.min_diameter() > 0)) {
    error = "particle size distribution: the mean diameter must be > 0 and mean - " +
            std::to_string(s.truncate_sd) + " SD must stay positive";
    return {};
  }
  const Vec3 ext = p.hi - p.lo;
  if (!(ext.x > s.max_diameter() && ext.y > s.max_diameter() && ext.z > s.max_diameter())) {
    error = "cloud box is thinner than the largest particle diameter " + std::to_string(s.max_diameter()) +
            " m along some axis: enlarge the box or reduce the sizes";
    return {};
  }
  // 1. Diameters, until the solid volume is as close to the target as one more sphere allows.
  Draws draws(p.seed, p.stream);
  std::vector<double> d;
  double volume = 0;
  for (;;) {
    double z = draws.normal();
    while (std::fabs(z) > s.truncate_sd) z = draws.normal();
    const double di = s.mean_diameter + z * s.sd_diameter, v = sphere_volume(di);
    if (volume + 0.5 * v > p.solid_volume) break;
    d.push_back(di);
    volume += v;
  }
  // 2. Largest first (stable: equal diameters keep their draw order).
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
  const double cell = d.empty() ? 1.0 : d[order[0]];
  const int nx = std::max(1, static_cast<int>(ext.x / cell)),
            ny = std::max(1, static_cast<int>(ext.y / cell)),
            nz = std::max(1, static_cast<int>(ext.z / cell));
  const double cx = ext.x / nx, cy = ext.y / ny, cz = ext.z / nz;  // >= cell: 27 cells suffice
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny * nz);
  auto cell_of = [&](double v, double lo, double c, int n) {
    return std::min(n - 1, std::max(0, static_cast<int>((v - lo) / c)));
  };
  std::vector<CloudSphere> out;
  out.reserve(d.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double r = 0.5 * d[order[k]];
    bool placed = false;
    for (int attempt = 0; attempt < p.attempts_per_sphere && !placed; ++attempt) {
      const Vec3 x{p.lo.x + r + draws.uniform() * (ext.x - 2 * r),
                   p.lo.y + r + draws.uniform() * (ext.y - 2 * r),
                   p.lo.z + r + draws.uniform() * (ext.z - 2 * r)};
      const int ix = cell_of(x.x, p.lo.x, cx, nx), iy = cell_of(x.y, p.lo.y, cy, ny),
                iz = cell_of(x.z, p.lo.z, cz, nz);
      bool overlaps = false;
      for (int i = std::max(0, ix - 1); i <= std::min(nx - 1, ix + 1) && !overlaps; ++i)
        for (int j = std::max(0, iy - 1); j <= std::min(ny - 1, iy + 1) && !overlaps; ++j)
          for (int l = std::max(0, iz - 1); l <= std::min(nz - 1, iz + 1) && !overlaps; ++l)
            for (std::uint32_t q : grid[(static_cast<std::size_t>(i) * ny + j) * nz + l]) {
              const double rr = r + out[q].r;
              if (norm2(out[q].x - x) < rr * rr) {
                overlaps = true;
                break;
              }
            }
      if (overlaps) continue;
      grid[(static_cast<std::size_t>(ix) * ny + iy) * nz + iz].push_back(
          static_cast<std::uint32_t>(out.size()));
      out.push_back({p.first_id + static_cast<std::int64_t>(out.size()), x, r});
      placed = true;
    }
    if (!placed) {
      const double box = ext.x * ext.y * ext.z;
      error = "cannot place particle " + std::to_string(k + 1) + " of " + std::to_string(order.size()) +
              " without overlap after " + std::to_string(p.attempts_per_sphere) +
              " tries: the cloud box is too small for a solid fraction of " + std::to_string(volume / box) +
              " (a taller cloud box, for a lower solid fraction, gives them room)";
      return {};
    }
  }
  return out;
}

}  // namespace fedem
