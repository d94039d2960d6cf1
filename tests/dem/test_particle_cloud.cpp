// dem/particle_cloud.cpp, the clouds of the multilayer packing: no two spheres overlap and every
// sphere lies inside the box; the diameters follow the truncated normal distribution (mean and SD
// within 4 standard errors of the truncated distribution's, none outside mean +- k SD, the tails
// reached); the solid volume is the one asked for; and the same parameters give the same cloud on
// every rank (the pack study makes a layer's cloud on rank 0: this is what lets any rank count
// reproduce it), registered at np 1, 2 and 3.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "dem/particle_cloud.hpp"

using namespace fedem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The paper's upscaled sand (its study A) in a box 0.2 x 0.2 x 0.4 m at the packing's
// default cloud fraction of 0.25: about 6,800 spheres.
CloudParams sand_cloud() {
  CloudParams c;
  c.sizes = {10.2e-3, 2.0e-3, 2.0};
  c.lo = {0.0, 0.0, 0.1};
  c.hi = {0.2, 0.2, 0.5};
  c.solid_volume = 0.25 * 0.2 * 0.2 * 0.4;
  c.seed = 7;
  c.stream = 3;
  c.first_id = 101;
  return c;
}

std::vector<CloudSphere> cloud_of(const CloudParams &c) {
  std::string error;
  std::vector<CloudSphere> s = make_cloud(c, error);
  EXPECT_EQ(error, "");
  return s;
}

// Moments of the standard normal truncated to [-k, k]: E[z^2] and E[z^4] (E[z] = 0), from
// I_n = -2 k^(n-1) phi(k) + (n-1) I_(n-2) with I_0 = 2 Phi(k) - 1.
void truncated_moments(double k, double &m2, double &m4) {
  const double phi = std::exp(-0.5 * k * k) / std::sqrt(2 * kPi), i0 = std::erf(k / std::sqrt(2.0));
  const double i2 = i0 - 2 * k * phi, i4 = 3 * i2 - 2 * k * k * k * phi;
  m2 = i2 / i0;
  m4 = i4 / i0;
}

std::uint64_t fnv1a(std::uint64_t h, const void *data, std::size_t n) {
  const unsigned char *b = static_cast<const unsigned char *>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001B3ull;
  return h;
}

std::uint64_t cloud_hash(const std::vector<CloudSphere> &s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const CloudSphere &c : s) {
    h = fnv1a(h, &c.id, sizeof c.id);
    h = fnv1a(h, &c.x, sizeof c.x);
    h = fnv1a(h, &c.r, sizeof c.r);
  }
  return h;
}

}  // namespace

TEST(ParticleCloud, NoOverlapAndInsideTheBox) {
  const CloudParams c = sand_cloud();
  const std::vector<CloudSphere> s = cloud_of(c);
  ASSERT_GT(s.size(), 5000u);
  int outside = 0, overlaps = 0;
  for (const CloudSphere &a : s)
    outside += a.x.x - a.r < c.lo.x || a.x.x + a.r > c.hi.x || a.x.y - a.r < c.lo.y || a.x.y + a.r > c.hi.y ||
               a.x.z - a.r < c.lo.z || a.x.z + a.r > c.hi.z;
  // Every pair, not the generator's grid: a cell-size error would show here.
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double rr = s[i].r + s[j].r;
      overlaps += norm2(s[i].x - s[j].x) < rr * rr;
    }
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(overlaps, 0);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s[i].id, c.first_id + static_cast<std::int64_t>(i));
}

TEST(ParticleCloud, SizesFollowTheTruncatedNormal) {
  const CloudParams c = sand_cloud();
  const std::vector<CloudSphere> s = cloud_of(c);
  const double n = static_cast<double>(s.size());
  double sum = 0, lo = 1, hi = 0, volume = 0;
  for (const CloudSphere &a : s) {
    sum += 2 * a.r;
    lo = std::min(lo, 2 * a.r);
    hi = std::max(hi, 2 * a.r);
    volume += 4.0 / 3.0 * kPi * a.r * a.r * a.r;
  }
  const double mean = sum / n;
  double ss = 0;
  for (const CloudSphere &a : s) ss += (2 * a.r - mean) * (2 * a.r - mean);
  const double sd = std::sqrt(ss / (n - 1));
  // The distribution's own moments (k = 2: SD 0.880 of the untruncated one).
  double m2 = 0, m4 = 0;
  truncated_moments(c.sizes.truncate_sd, m2, m4);
  const double sigma = c.sizes.sd_diameter * std::sqrt(m2);
  const double se_mean = sigma / std::sqrt(n);
  // Var(s^2) = (mu4 - sigma^4) / n, and s = sqrt(s^2): se(s) = se(s^2) / (2 sigma).
  const double se_sd =
      c.sizes.sd_diameter * c.sizes.sd_diameter * std::sqrt((m4 - m2 * m2) / n) / (2 * sigma);
  std::printf("  %zu spheres: mean %.5f mm (expected %.5f, se %.5f), SD %.5f mm (expected %.5f, se %.5f)\n",
              s.size(), 1e3 * mean, 1e3 * c.sizes.mean_diameter, 1e3 * se_mean, 1e3 * sd, 1e3 * sigma,
              1e3 * se_sd);
  EXPECT_NEAR(mean, c.sizes.mean_diameter, 4 * se_mean);
  EXPECT_NEAR(sd, sigma, 4 * se_sd);
  // Truncated at mean +- 2 SD, and not narrower: about 1.4 % of the draws lie in each outer
  // 0.2 SD band, so 6,000 draws reach both.
  EXPECT_GE(lo, c.sizes.min_diameter());
  EXPECT_LE(hi, c.sizes.max_diameter());
  EXPECT_LT(lo, c.sizes.min_diameter() + 0.2 * c.sizes.sd_diameter);
  EXPECT_GT(hi, c.sizes.max_diameter() - 0.2 * c.sizes.sd_diameter);
  // The solid volume within half the largest sphere of the target; the quadrature's mean sphere
  // volume within 4 standard errors of the sample's.
  const double vmax = kPi / 6 * std::pow(c.sizes.max_diameter(), 3), vmean = volume / n;
  double vss = 0;
  for (const CloudSphere &a : s) vss += std::pow(4.0 / 3.0 * kPi * a.r * a.r * a.r - vmean, 2);
  EXPECT_NEAR(volume, c.solid_volume, 0.5 * vmax);
  EXPECT_NEAR(vmean, c.sizes.mean_volume(), 4 * std::sqrt(vss / (n - 1) / n));
}

TEST(ParticleCloud, SameCloudOnEveryRankAndAgain) {
  const CloudParams c = sand_cloud();
  const std::uint64_t h = cloud_hash(cloud_of(c));
  EXPECT_EQ(h, cloud_hash(cloud_of(c)));
  unsigned long long mine = h, lo = 0, hi = 0;
  MPI_Allreduce(&mine, &lo, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &hi, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(lo, hi);
  // Another layer (stream) or seed: another cloud.
  CloudParams other = c;
  other.stream = 4;
  EXPECT_NE(h, cloud_hash(cloud_of(other)));
  other = c;
  other.seed = 8;
  EXPECT_NE(h, cloud_hash(cloud_of(other)));
}

TEST(ParticleCloud, TooDenseIsAnErrorWithItsFix) {
  CloudParams c = sand_cloud();
  c.solid_volume = 0.6 * 0.2 * 0.2 * 0.4;  // random sequential addition jams near 0.38
  c.attempts_per_sphere = 200;
  std::string error;
  EXPECT_TRUE(make_cloud(c, error).empty());
  EXPECT_NE(error.find("a taller cloud box"), std::string::npos) << error;
  // The DEM layer names no option of the studies above it: the packing adds them.
  EXPECT_EQ(error.find("-pack_"), std::string::npos) << error;
}
