// Rank-count and cell-order independence of the FE module, bit for bit: every assembly (internal
// force, lumped mass, tractions, forces at local nodes), the global sums (total mass, loaded
// area), the stable-step estimates and a dynamic-relaxation run with prescribed motion,
// deactivation, gravity and mass scaling give the same bits on this communicator, with the cells
// in a shuffled order, as on one rank with the cells in the generator's order. The helpers
// (to_double, round_significant_bits) are checked against their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>

#include "fe_test_util.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/exact_assembly.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/formation_mesh.hpp"
#include "fem/stable_step.hpp"

using namespace fedem;
using namespace fedem::test;

namespace {

const hex8::Material kGrid{1.4e9, 0.3, 910};
const hex8::Material kConcrete{30e9, 0.2, 2400};

}  // namespace

TEST(ExactAssembly, ToDoubleHasTheBitsOfValue) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    ExactSum s;
    if (k % 2 == 0) {
      // Words as sums leave them: a few terms of very different sizes.
      const int terms = 1 + k % 17;
      for (int t = 0; t < terms; ++t) s.add(std::ldexp(unit(rng), static_cast<int>(rng() % 100) - 60));
    } else {
      // Arbitrary words, hi up to about 2^54 (both sides of the fast path's 2^53 limit), lo of either sign.
      s.hi = static_cast<std::int64_t>(rng() >> (9 + rng() % 50)) * (rng() % 2 ? 1 : -1);
      s.lo = static_cast<std::int64_t>(rng() >> (2 + rng() % 60)) * (rng() % 2 ? 1 : -1);
    }
    const double a = to_double(s), b = s.value();
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0)
        << "hi " << s.hi << " lo " << s.lo << ": " << a << " vs " << b;
    ++checked;
  }
  EXPECT_EQ(checked, 200000);
  const ExactSum zero;
  EXPECT_EQ(to_double(zero), 0.0);
  EXPECT_FALSE(std::signbit(to_double(zero)));
}

TEST(StableStep, RoundSignificantBits) {
  EXPECT_EQ(round_significant_bits(1.0, 30), 1.0);
  EXPECT_EQ(round_significant_bits(1 + 0x1p-40, 30), 1.0);
  EXPECT_EQ(round_significant_bits(1 + 0x1p-29, 30), 1 + 0x1p-29);  // 30 bits: kept
  EXPECT_EQ(round_significant_bits(1 + 0x1p-30, 30), 1 + 0x1p-29);  // a tie, away from zero
  EXPECT_EQ(round_significant_bits(1 + 0x1.8p-30, 30), 1 + 0x1p-29);
  EXPECT_EQ(round_significant_bits(-3 * (1 + 0x1p-45), 30), -3.0);
  EXPECT_EQ(round_significant_bits(0.0, 30), 0.0);
  EXPECT_TRUE(std::isinf(round_significant_bits(HUGE_VAL, 30)));
  std::mt19937_64 rng(3);
  for (int k = 0; k < 1000; ++k) {
    const double x =
        std::ldexp(1 + static_cast<double>(rng() >> 11) * 0x1p-53, static_cast<int>(rng() % 80) - 40);
    const double r = round_significant_bits(x, 30);
    int e = 0;
    const double m = std::frexp(r, &e);
    EXPECT_EQ(std::ldexp(m, 30), std::round(std::ldexp(m, 30)));  // at most 30 significant bits
    EXPECT_LE(std::fabs(r - x), std::ldexp(std::fabs(x), -30));
  }
}

namespace {

// Nodal results of every assembly for one mesh (gathered by node id).
struct Assembled {
  std::vector<double> f_int, f_ext, mass;
  double total_mass = 0, area = 0, gershgorin = 0, lanczos = 0, lanczos_min = 0;
};

Assembled assemble_all(MPI_Comm comm, const HexMesh &serial) {
  FeMesh mesh(comm, serial);
  FeModel model(mesh, {kGrid}, hex8::Kinematics::total_lagrangian);
  // A smooth, large displacement field (total-Lagrangian terms matter).
  set_nodal(model, model.displacement(), [](const double *x) {
    return std::array<double, 3>{1e-3 * std::sin(40 * x[0]) + 0.01 * x[1], 0.2 * x[0] * x[2],
                                 -1e-3 * std::cos(30 * x[1]) + 0.05 * x[0] * x[0]};
  });
  model.refresh_local();
  model.compute_internal_force();
  Assembled r;
  r.f_int = gather_by_id(model, model.internal_force());
  // Tractions on two faces that meet (shared edge nodes), then forces that every rank's cells give
  // their nodes: as exact sums (as the coupling would), and as a local Vec whose entries are
  // multiples of 2^-10 (so that the rank's own partial sums are exact and only the reduction to
  // the owners is under test).
  r.area = add_traction_box(model, NodeBox{{-1, -1, 0.03}, {1, 1, 0.03}}, {1e3, -2e3, -5e3});
  r.area += add_traction_box(model, NodeBox{{0.1, -1, -1}, {0.1, 1, 1}}, {3e3, 0, 7e2});
  std::vector<ExactSum> exact(3 * static_cast<std::size_t>(mesh.num_nodes()));
  Vec fl = model.create_local_vec();
  PetscScalar *f;
  VecGetArray(fl, &f);
  for (PetscInt c = 0; c < mesh.num_cells(); ++c)
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) {
        const PetscInt d = 3 * mesh.cell_nodes(c)[a] + i;
        // Keyed by the cell's first node (cell ids change with the shuffle, node ids do not).
        const double x = std::sin(1.0 + 24 * mesh.node_id(mesh.cell_nodes(c)[0]) + 3 * a + i);
        exact[d].add(0.1 * x);
        f[d] += std::round(1000 * x) * 0x1p-10;
      }
  VecRestoreArray(fl, &f);
  model.add_external_force_local(exact);
  model.add_external_force_local(fl);
  VecDestroy(&fl);
  r.f_ext = gather_by_id(model, model.external_force());
  r.mass = gather_by_id(model, model.physical_mass());
  r.total_mass = model.total_physical_mass();
  fix_box(model, NodeBox{{-1, -1, -1}, {0, 1, 1}});
  const EigenEstimate e = estimate_lambda_max(model, 30);
  r.gershgorin = e.gershgorin;
  r.lanczos = e.lanczos;
  r.lanczos_min = e.lanczos_min;
  return r;
}

}  // namespace

TEST(RankInvariance, AssemblyIgnoresCellOrderAndPartition) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh ordered = box_mesh(10, 5, 3, {0, 0, 0}, {0.1, 0.05, 0.03}, 0.3);
  const Assembled run = assemble_all(comm, shuffled_cells(ordered, 11));
  const Assembled ref = assemble_all(PETSC_COMM_SELF, ordered);
  EXPECT_TRUE(same_bits(run.f_int, ref.f_int)) << "internal forces";
  EXPECT_TRUE(same_bits(run.f_ext, ref.f_ext)) << "tractions and local forces";
  EXPECT_TRUE(same_bits(run.mass, ref.mass)) << "lumped masses";
  EXPECT_TRUE(same_bits({run.total_mass, run.area, run.gershgorin, run.lanczos, run.lanczos_min},
                        {ref.total_mass, ref.area, ref.gershgorin, ref.lanczos, ref.lanczos_min}))
      << "total mass, area, Gershgorin, Lanczos max and min";
  // The sums are right too, not only reproducible.
  EXPECT_NEAR(run.total_mass, kGrid.density * mesh_volume(ordered), 1e-12 * run.total_mass);
  EXPECT_NEAR(run.area, 0.1 * 0.05 + 0.05 * 0.03, 1e-12);
  double fmax = 0;
  for (double x : run.f_int) fmax = std::fmax(fmax, std::fabs(x));
  EXPECT_GT(fmax, 1.0);
  if (rank_of(comm) == 0)
    std::printf("[invariance] max |f_int| %.4e N, mass %.9e kg, Gershgorin %.9e, Lanczos %.9e 1/s^2\n", fmax,
                run.total_mass, run.gershgorin, run.lanczos);
}

namespace {

struct Relaxed {
  std::vector<double> u, v, f_int;
  double dt = 0, damping = 0, residual = 0, mass_scale = 0;
};

// A formation block with its cavity switched off, under gravity, its base fixed and its top
// pushed down by a prescribed displacement that is not a round number (the nodes on the top are
// shared between ranks), relaxed with automatic mass scaling for a requested step.
Relaxed relax_formation(MPI_Comm comm, const HexMesh &serial, DampingMode damping,
                        hex8::ElementType element) {
  FeMesh mesh(comm, serial);
  FeModel model(mesh, {kConcrete, kConcrete}, hex8::Kinematics::small_strain, element);
  model.deactivate_group(mesh.group_index("formation_cavity"));
  fix_box(model, NodeBox{{-1, -1, -1}, {1, 1, 0}});
  fix_box(model, NodeBox{{-1, -1, 0.2}, {0.1, 1, 0.2}}, {false, false, true}, {0, 0, -1e-4 / 3});
  model.add_body_force({0, 0, -9.81});
  DrParams p;
  p.mass_scaling = MassScaling::automatic;
  p.damping_mode = damping;
  p.damping = 300;
  p.max_steps = 600;
  p.tolerance = 1e-300;
  DynamicRelaxation dr(model, p);
  dr.setup(2e-5);
  dr.solve();
  Relaxed r;
  r.u = gather_by_id(model, model.displacement());
  r.v = gather_by_id(model, model.velocity());
  r.f_int = gather_by_id(model, model.internal_force());
  r.dt = dr.dt();
  r.damping = dr.damping();
  r.residual = dr.last_residual_ratio();
  r.mass_scale = model.mass_scale();
  return r;
}

}  // namespace

TEST(RankInvariance, RelaxationRunIsTheSameBitForBit) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  FormationParams fp;
  fp.box = {0, 0.6, 0, 0.1, 0, 0.2};
  fp.cavity = {0.2, 0.4, 0, 0.1, 0.1, 0.2};
  fp.element_size = 0.025;
  const HexMesh ordered = build_formation(fp);
  // hex8 with both damping modes, and the incompatible-modes brick (its condensed kernel, stiffness
  // and stable step) with the adaptive one.
  const std::pair<DampingMode, hex8::ElementType> cases[3] = {
      {DampingMode::adaptive, hex8::ElementType::hex8},
      {DampingMode::fixed, hex8::ElementType::hex8},
      {DampingMode::adaptive, hex8::ElementType::hex8_im}};
  for (const auto &[mode, element] : cases) {
    const Relaxed run = relax_formation(comm, shuffled_cells(ordered, 5), mode, element);
    const Relaxed ref = relax_formation(PETSC_COMM_SELF, ordered, mode, element);
    const std::string name =
        std::string(hex8::element_name(element)) + (mode == DampingMode::adaptive ? ", adaptive" : ", fixed");
    EXPECT_TRUE(same_bits(run.u, ref.u)) << name << ": displacements";
    EXPECT_TRUE(same_bits(run.v, ref.v)) << name << ": velocities";
    EXPECT_TRUE(same_bits(run.f_int, ref.f_int)) << name << ": internal forces";
    EXPECT_TRUE(same_bits({run.dt, run.damping, run.residual, run.mass_scale},
                          {ref.dt, ref.damping, ref.residual, ref.mass_scale}))
        << name << ": dt, damping, residual ratio, mass scale";
    double umax = 0;
    for (double x : run.u) umax = std::fmax(umax, std::fabs(x));
    EXPECT_GT(umax, 1e-5) << name;  // it moved
    EXPECT_GT(run.mass_scale, 1.0) << name;
    if (rank_of(comm) == 0)
      std::printf("[invariance] formation, %s damping: dt %.6e s, mass x %.6g, c %.6e 1/s, max |u| %.4e m\n",
                  name.c_str(), run.dt, run.mass_scale, run.damping, umax);
  }
}
