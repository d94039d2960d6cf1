#include "dem/measured_contacts.hpp"

#include <algorithm>

#include "mpi/error.hpp"

namespace fedem {

ContactSet measured_contacts(DemSystem &dem) {
  const auto views = dem.contacts();  // refreshes the ghosts
  const ParticleStore &ps = dem.particles();
  // Storage index of every particle held here (owned and ghosts), by id: a table over the id range
  // when the ids are dense enough (they are for packings numbered 1..N), else a sorted list.
  std::int64_t lo = 0, hi = -1;
  if (ps.size() > 0) {
    const auto [mn, mx] = std::minmax_element(ps.gid.begin(), ps.gid.end());
    lo = *mn, hi = *mx;
  }
  const bool dense = hi - lo < 4 * static_cast<std::int64_t>(ps.size()) + 64;
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> table;
  std::vector<std::pair<std::int64_t, std::uint32_t>> by_id;
  if (dense) {
    table.assign(static_cast<std::size_t>(hi - lo + 1), kNone);
    for (std::size_t i = 0; i < ps.size(); ++i) table[ps.gid[i] - lo] = static_cast<std::uint32_t>(i);
  } else {
    by_id.resize(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) by_id[i] = {ps.gid[i], static_cast<std::uint32_t>(i)};
    std::sort(by_id.begin(), by_id.end());
  }
  auto index_of = [&](std::int64_t id) {
    std::uint32_t i = kNone;
    if (dense) {
      if (id >= lo && id <= hi) i = table[id - lo];
    } else {
      const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::make_pair(id, std::uint32_t{0}));
      if (it != by_id.end() && it->first == id) i = it->second;
    }
    if (i == kNone)
      throw Error("measured_contacts: particle " + std::to_string(id) + " of a contact is not held here");
    return i;
  };
  ContactSet out;
  out.pairs.reserve(views.size());
  for (const auto &c : views) {
    const std::uint32_t a = index_of(c.id_a), b = index_of(c.id_b);
    out.pairs.push_back({c.id_a, c.id_b, ps.x[a], ps.x[b], ps.r[a], ps.r[b], c.fn, c.ft});
  }
  for (const auto &w : dem.wall_contacts()) {
    const std::uint32_t i = index_of(w.id);
    out.boundary.push_back({w.id, ps.x[i], w.point, w.force, w.wall});
  }
  // The interface facets' contacts (the last step's forces, at the positions after it).
  if (dem.external() != nullptr) {
    std::vector<ExternalInteraction::Contact> facets;
    dem.external()->contacts(facets);
    for (const auto &c : facets)
      out.boundary.push_back({c.particle, ps.x[index_of(c.particle)], c.point, c.force});
  }
  return out;
}

}  // namespace fedem
