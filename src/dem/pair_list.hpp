// The particle-particle neighbour list as columns (structure of arrays), so that the force loop
// over pairs vectorises: pair k joins particles a[k] < b[k] in global-id order, with the pair's
// constant normal stiffness (Eq. 5), its material-pair index and its contact history.
// Pairs are stored in the canonical order of DemSystem (the order forces are summed in).
// Memory: 4 + 4 + 8 + 2 + 6*8 = 66 bytes per pair.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/contact_law.hpp"

namespace fedem {

struct PairList {
  std::vector<std::uint32_t> a, b;
  std::vector<double> kn;
  std::vector<std::uint16_t> pm;
  std::vector<double> ftx, fty, ftz, rx, ry, rz;  // history: tangential force, rolling angle

  std::size_t size() const { return a.size(); }
  void clear() {
    for_each_column([](auto &c) { c.clear(); });
  }
  void reserve(std::size_t n) {
    for_each_column([n](auto &c) { c.reserve(n); });
  }
  void push(std::uint32_t ia, std::uint32_t ib, double k, std::uint16_t m, const ContactHistory &h) {
    a.push_back(ia);
    b.push_back(ib);
    kn.push_back(k);
    pm.push_back(m);
    ftx.push_back(h.ft.x);
    fty.push_back(h.ft.y);
    ftz.push_back(h.ft.z);
    rx.push_back(h.roll.x);
    ry.push_back(h.roll.y);
    rz.push_back(h.roll.z);
  }
  ContactHistory history(std::size_t k) const { return {{ftx[k], fty[k], ftz[k]}, {rx[k], ry[k], rz[k]}}; }
  bool has_history(std::size_t k) const {
    return ftx[k] != 0 || fty[k] != 0 || ftz[k] != 0 || rx[k] != 0 || ry[k] != 0 || rz[k] != 0;
  }
  std::size_t bytes() const {
    std::size_t s = 0;
    for_each_column([&s](const auto &c) { s += c.capacity() * sizeof(c[0]); });
    return s;
  }

 private:
  template <class F>
  void for_each_column(F f) {
    f(a), f(b), f(kn), f(pm), f(ftx), f(fty), f(ftz), f(rx), f(ry), f(rz);
  }
  template <class F>
  void for_each_column(F f) const {
    f(a), f(b), f(kn), f(pm), f(ftx), f(fty), f(ftz), f(rx), f(ry), f(rz);
  }
};

}  // namespace fedem
