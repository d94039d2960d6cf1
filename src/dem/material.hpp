// Contact materials (docs/model.md section 1.1, Table 1) and the per-pair parameters derived from them.
#pragma once
#include <string>
#include <vector>

namespace fedem {

struct Material {
  double density = 2650.0;     // kg/m^3
  double young = 38e6;         // Pa, contact modulus E of Eq. 5
  double kt_kn = 0.25;         // KT/KN ratio alpha (Eq. 6)
  double friction = 0.68;      // tan(phi_micro) (Eq. 7)
  double rolling_beta = 0.01;  // beta_r (Eq. 9)
  double rolling_eta = 1.0;    // eta_r (Eq. 10)
};

// Parameters of the contact between materials a and b. Mixing rule [ours]: friction and
// rolling eta are the smaller of the two (YADE takes the smaller friction angle), KT/KN and beta_r
// the mean; for one material they reduce to its values. The moduli enter Eq. 5 per contact.
struct PairMaterial {
  double young_a = 0, young_b = 0;
  double kt_kn = 0, friction = 0, rolling_beta = 0, rolling_eta = 0;
};

PairMaterial mix(const Material &a, const Material &b);
// A particle against a body (a wall, the footing, a shear-box half, the interface facets): the
// body states its contacts' modulus, KT/KN and friction, used as given (not mixed with the
// particle's, so a rough footing of friction 1.0 is not capped by the particles' 0.68); no rolling
// resistance. Eq. 5 then gives KN = E_body r with the particle's radius on both sides.
PairMaterial as_given(const Material &body);

class MaterialTable {
 public:
  explicit MaterialTable(std::vector<Material> m);
  int count() const { return static_cast<int>(mats_.size()); }
  const Material &operator[](int k) const { return mats_[k]; }
  // mix(material a, material b), a being body A of the contact.
  const PairMaterial &pair(int a, int b) const { return pairs_[a * count() + b]; }
  // Every particle material, by index.
  const std::vector<Material> &all() const { return mats_; }

 private:
  std::vector<Material> mats_;
  std::vector<PairMaterial> pairs_;
};

}  // namespace fedem
