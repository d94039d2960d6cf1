// Contact history carried by particles across neighbour rebuilds and migration (LAMMPS'
// fix_history idea): at a rebuild every owned particle gets a record of each contact with a
// non-zero history for which it is the lower-id particle A (and of its wall contacts), keyed by
// the partner's global id (walls: -(wall index + 1); an ExternalInteraction's keys below those). The records
// travel with migrating particles and with ghost copies (A's owner computes every pair of A, and a rank that
// sees a pair sees A, owned or as a ghost); the new neighbour list looks a pair's history up in A's records,
// so a contact survives any rebuild, re-sort or change of owner. One record per contact: 56 bytes.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/contact_law.hpp"

namespace fedem {

struct ContactRecords {
  std::vector<std::size_t> offset{0};  // records of particle i: [offset[i], offset[i+1])
  std::vector<std::int64_t> partner;
  std::vector<ContactHistory> hist;

  void clear() {
    offset.assign(1, 0);
    partner.clear();
    hist.clear();
  }
  // Appends a particle with no records / closes the record list of the last particle.
  void close_particle() { offset.push_back(partner.size()); }
  void add(std::int64_t p, const ContactHistory &h) {
    partner.push_back(p);
    hist.push_back(h);
  }
  // History of particle i's contact with `p`, or nullptr.
  const ContactHistory *find(std::size_t i, std::int64_t p) const {
    for (std::size_t k = offset[i]; k < offset[i + 1]; ++k)
      if (partner[k] == p) return &hist[k];
    return nullptr;
  }
};

inline std::int64_t wall_partner_id(int wall) {
  return -static_cast<std::int64_t>(wall) - 1;
}

// Histories of an ExternalInteraction (key >= 0) sit below every wall id.
constexpr std::int64_t kExternalPartnerBase = -(std::int64_t{1} << 40);
inline std::int64_t external_partner_id(std::int64_t key) {
  return kExternalPartnerBase - key;
}
inline bool is_external_partner(std::int64_t partner) {
  return partner <= kExternalPartnerBase;
}
inline std::int64_t external_key(std::int64_t partner) {
  return kExternalPartnerBase - partner;
}

}  // namespace fedem
