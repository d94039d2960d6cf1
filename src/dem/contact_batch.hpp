// The scratch of the force loop (force_loop.cpp): a batch of touching pairs as contiguous columns.
// Internal to the DEM engine's sources (DemSystem holds one through a pointer).
#pragma once
#include <cstddef>

namespace fedem {

// Inputs and results of a batch of touching pairs, as contiguous columns (cache resident), so
// that the contact law vectorises without gathers. d = xB - xA.
struct ContactBatch {
  static constexpr int kSize = 64;
  static constexpr int kLanes = 8;  // the law runs on a multiple of this (the widest SIMD: AVX-512)
  std::size_t pair[kSize];          // the touching pairs of the block
  std::size_t separated[kSize];     // the pairs of the block that stopped touching
  double d[3][kSize], va[3][kSize], vb[3][kSize], wa[3][kSize], wb[3][kSize];
  double ra[kSize], rb[kSize], kn[kSize];
  double kt_kn[kSize], mu[kSize], beta[kSize], eta[kSize];  // only with several material pairs
  double h[6][kSize];  // history in and out: tangential force, rolling angle
  double f[3][kSize], ta[3][kSize], tb[3][kSize];
};

}  // namespace fedem
