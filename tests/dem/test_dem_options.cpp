// dem/dem_options.cpp: the wall's stiffness follows the particles' unless -dem_wall_young or
// -dem_wall_kt_kn is given, and "given" is PETSc's flag, not a comparison with the default: an
// explicit value equal to the default used to be taken as not given (and replaced by the
// particles' value).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <string>
#include <utility>
#include <vector>

#include "dem/dem_options.hpp"

using namespace fedem;

namespace {

// read_dem_options with these options set, then cleared again.
DemOptions read_with(const std::vector<std::pair<const char *, const char *>> &options) {
  for (const auto &[name, value] : options) PetscOptionsSetValue(nullptr, name, value);
  DemOptions o = read_dem_options(PETSC_COMM_WORLD);
  for (const auto &[name, value] : options) PetscOptionsClearValue(nullptr, name);
  return o;
}

}  // namespace

TEST(DemOptions, WallStiffnessFollowsTheParticlesUnlessGiven) {
  const Material defaults;
  const DemOptions follow = read_with({{"-dem_young", "5e7"}, {"-dem_kt_kn", "0.3"}});
  ASSERT_EQ(follow.wall_materials.size(), 1u);
  EXPECT_EQ(follow.wall_materials[0].young, 5e7);
  EXPECT_EQ(follow.wall_materials[0].kt_kn, 0.3);
  EXPECT_EQ(follow.wall_materials[0].friction, 0.0) << "polished container by default";
  // Given explicitly, equal to the built-in defaults: kept.
  const std::string young = std::to_string(defaults.young), kt = std::to_string(defaults.kt_kn);
  const DemOptions given = read_with({{"-dem_young", "5e7"},
                                      {"-dem_kt_kn", "0.3"},
                                      {"-dem_wall_young", young.c_str()},
                                      {"-dem_wall_kt_kn", kt.c_str()}});
  EXPECT_EQ(given.wall_materials[0].young, defaults.young);
  EXPECT_EQ(given.wall_materials[0].kt_kn, defaults.kt_kn);
  // Given, other values.
  const DemOptions other = read_with({{"-dem_wall_young", "1e8"}, {"-dem_wall_kt_kn", "0.5"}});
  EXPECT_EQ(other.wall_materials[0].young, 1e8);
  EXPECT_EQ(other.wall_materials[0].kt_kn, 0.5);
}
