// The interface options (-iface_*) are read by the coupling module, in one place: the values as
// given, the interface material of docs/model.md section 3 by default, and a range error that every
// rank throws alike. Run at np = 1 and 2 (the errors are collective).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <string>
#include <utility>
#include <vector>

#include "coupling/coupling_options.hpp"
#include "mpi/error.hpp"

namespace fedem {
namespace {

// Sets options in PETSc's database for the lifetime of the object, then clears them.
class ScopedOptions {
 public:
  explicit ScopedOptions(std::vector<std::pair<std::string, std::string>> opts) : opts_(std::move(opts)) {
    for (const auto &[name, value] : opts_) PetscOptionsSetValue(nullptr, name.c_str(), value.c_str());
  }
  ~ScopedOptions() {
    for (const auto &o : opts_) PetscOptionsClearValue(nullptr, o.first.c_str());
  }

 private:
  std::vector<std::pair<std::string, std::string>> opts_;
};

TEST(CouplingOptions, DefaultsAreTheModelsInterface) {
  const CouplingOptions o = read_coupling_options(PETSC_COMM_WORLD);
  EXPECT_EQ(o.params.interface.young, 38e6);
  EXPECT_EQ(o.params.interface.kt_kn, 0.25);
  EXPECT_EQ(o.params.interface.friction, 0.42);
  EXPECT_EQ(o.params.motion, FacetMotion::velocity);
  // 30 deg converted gives the bits of CouplingParams' default, so a run that does not set the
  // angle is the run it was before the option was read here.
  EXPECT_EQ(o.params.smoothing_angle, CouplingParams{}.smoothing_angle);
  EXPECT_EQ(o.hold_steps, 0);
}

TEST(CouplingOptions, ReadsEveryOption) {
  const ScopedOptions set({{"-iface_young", "2e7"},
                           {"-iface_kt_kn", "0.5"},
                           {"-iface_friction", "0.3"},
                           {"-iface_smoothing_angle", "45"},
                           {"-iface_facet_motion", "fixed"},
                           {"-iface_hold_steps", "250"}});
  const CouplingOptions o = read_coupling_options(PETSC_COMM_WORLD);
  EXPECT_EQ(o.params.interface.young, 2e7);
  EXPECT_EQ(o.params.interface.kt_kn, 0.5);
  EXPECT_EQ(o.params.interface.friction, 0.3);
  EXPECT_EQ(o.params.motion, FacetMotion::fixed);
  // Degrees to radians: pi/4 within a few ulps of the conversion's rounding.
  EXPECT_NEAR(o.params.smoothing_angle, 0.7853981633974483, 1e-15);
  EXPECT_EQ(o.hold_steps, 250);
}

// Each bad value is a collective error naming the option.
TEST(CouplingOptions, RangeErrorsNameTheOption) {
  const std::vector<std::pair<std::string, std::string>> bad = {{"-iface_hold_steps", "-1"},
                                                                {"-iface_smoothing_angle", "90"},
                                                                {"-iface_young", "0"},
                                                                {"-iface_kt_kn", "-0.1"},
                                                                {"-iface_friction", "-1"}};
  for (const auto &b : bad) {
    const ScopedOptions set({b});
    std::string message;
    bool collective = false;
    try {
      read_coupling_options(PETSC_COMM_WORLD);
    } catch (const Error &e) {
      message = e.what();
      collective = e.collective();
    }
    EXPECT_NE(message.find(b.first), std::string::npos)
        << b.first << " " << b.second << ": '" << message << "'";
    EXPECT_TRUE(collective) << b.first;
  }
}

}  // namespace
}  // namespace fedem
