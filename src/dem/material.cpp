#include "dem/material.hpp"

#include <algorithm>

namespace fedem {

PairMaterial mix(const Material &a, const Material &b) {
  PairMaterial p;
  p.young_a = a.young;
  p.young_b = b.young;
  p.kt_kn = 0.5 * (a.kt_kn + b.kt_kn);
  p.friction = std::min(a.friction, b.friction);
  p.rolling_beta = 0.5 * (a.rolling_beta + b.rolling_beta);
  p.rolling_eta = std::min(a.rolling_eta, b.rolling_eta);
  return p;
}

PairMaterial as_given(const Material &body) {
  PairMaterial p;
  p.young_a = p.young_b = body.young;
  p.kt_kn = body.kt_kn;
  p.friction = body.friction;
  return p;
}

MaterialTable::MaterialTable(std::vector<Material> m) : mats_(std::move(m)) {
  const int n = count();
  pairs_.resize(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) pairs_[a * n + b] = mix(mats_[a], mats_[b]);
}

}  // namespace fedem
