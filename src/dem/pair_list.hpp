// The particle-particle neighbour list as columns (structure of arrays), so that the force loop
// over pairs vectorises: pair k joins particles a[k] < b[k] in global-id order, with the pair's
// constant normal stiffness (Eq. 5), its material-pair index and its contact history (one 48-byte
// record per pair: the force loop reads and writes it whole).
// Pairs are stored in the canonical order of DemSystem (the order forces are summed in).
// Memory: 4 + 4 + 8 + 2 + 48 + 1 = 67 bytes per pair.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/contact_law.hpp"

namespace fedem {

struct PairList {
  std::vector<std::uint32_t> a, b;
  std::vector<double> kn;
  std::vector<std::uint16_t> pm;
  std::vector<ContactHistory> hist;  // tangential force, rolling angle
  // 1 when the history may be non-zero (the pair touched since it was last reset), so that the
  // force loop finds the pairs that just separated without reading the history of every pair.
  std::vector<std::uint8_t> live;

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
    hist.push_back(h);
    live.push_back(has_history(hist.size() - 1));
  }
  const ContactHistory &history(std::size_t k) const { return hist[k]; }
  bool has_history(std::size_t k) const {
    const ContactHistory &h = hist[k];
    return h.ft.x != 0 || h.ft.y != 0 || h.ft.z != 0 || h.roll.x != 0 || h.roll.y != 0 || h.roll.z != 0;
  }
  std::size_t bytes() const {
    std::size_t s = 0;
    for_each_column([&s](const auto &c) { s += c.capacity() * sizeof(c[0]); });
    return s;
  }

 private:
  template <class F>
  void for_each_column(F f) {
    columns(*this, f);
  }
  template <class F>
  void for_each_column(F f) const {
    columns(*this, f);
  }
  template <class List, class F>
  static void columns(List &l, F &f) {
    f(l.a), f(l.b), f(l.kn), f(l.pm), f(l.hist), f(l.live);
  }
};

}  // namespace fedem
