// The coupled cycle across ranks: particles in DEM slabs on a geogrid strip in METIS
// parts, facets distributed to the slabs, reactions reduced into the FE owners, multiple time
// stepping. Run at np = 1, 2 and 3; the parallel results are compared with a serial run of the
// same problem made on rank 0 (MPI_COMM_SELF) inside the same test.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "coupling/coupling.hpp"
#include "coupling/fe_supports.hpp"
#include "coupling_test_util.hpp"
#include "dem/box_stress.hpp"
#include "dem/measured_contacts.hpp"
#include "dem/particle_io.hpp"
#include "fem/fe_mesh.hpp"
#include "fem/geogrid_mesh.hpp"
#include "heap_on_strip.hpp"

namespace fedem {
namespace {

TEST(Coupled, FacetsAreHeldNearEverySlabAndNowhereElse) {
  Coupled c(MPI_COMM_WORLD, 2, 10);
  c.step();  // the first step distributes the facets
  const InterfaceFacets &f = c.coupling->exchange().facets();
  const SlabDecomposition &s = c.dem->slabs();
  const double margin = c.dem->max_radius() + c.dem->skin();
  Vec3 lo, hi;
  f.bounds(lo, hi);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size > 1) {
    // Every held facet is within the margin of this slab, and the slab's neighbourhood is covered.
    if (s.rank() > 0) {
      EXPECT_GE(hi.x, s.lo() - margin);
    }
    if (s.rank() + 1 < size) {
      EXPECT_LE(lo.x, s.hi() + margin);
    }
    for (std::size_t q = 0; q < f.num_quads(); ++q) {
      double qlo = 1e300, qhi = -1e300;
      for (int k = 0; k < 4; ++k) {
        qlo = std::min(qlo, f.node_position(f.corner(q, k)).x);
        qhi = std::max(qhi, f.node_position(f.corner(q, k)).x);
      }
      if (s.rank() > 0) {
        EXPECT_GE(qhi, s.lo() - margin - 1e-12);
      }
      if (s.rank() + 1 < size) {
        EXPECT_LE(qlo, s.hi() + margin + 1e-12);
      }
    }
  }
  // The union of the held facets is the whole surface (a quad near a slab face is held twice).
  const std::int64_t held = c.coupling->held_facets_total();
  std::int64_t surface = static_cast<std::int64_t>(c.model->surface_faces().size());
  MPI_Allreduce(MPI_IN_PLACE, &surface, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_GE(held, 4 * surface);
  if (size == 1) {
    EXPECT_EQ(held, 4 * surface);
  }
}

TEST(Coupled, GrainsRestingOnAPlateLoadItWithTheirWeightAtAnyNp) {
  // 24 separate grains, each at the overlap where the interface spring carries its weight, on a
  // held plate of 10 x 4 distorted bricks (top at z = kGridTop): grains sit anywhere relative to
  // facet edges and centre nodes, several near the slab faces at np = 2, 3. After 7 DE steps
  // (no FE step) the reaction sums on the FE owners total 7 weights, and match the serial run
  // node by node, bitwise.
  HexMesh plate = test::brick_plate(10, 4, 0.083, 0.035, 0.004, 0.3);
  for (std::size_t k = 2; k < plate.coords.size(); k += 3) plate.coords[k] += kGridTop;
  std::vector<ParticleInit> grains;
  const PairMaterial pm = mix(Material{}, interface_material());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 8; ++i) {
      ParticleInit q;
      q.gid = 100 + 8 * j + i;
      q.r = 0.0030 + 0.0003 * std::sin(1.1 * q.gid);
      const double weight = 9.81 * sphere_mass(q.r, Material{}.density);
      const double dn = weight / normal_stiffness(pm.young_a, q.r, pm.young_b, q.r);
      q.x = {0.005 + 0.0103 * i + 0.0011 * std::sin(3.3 * q.gid), 0.006 + 0.0112 * j, kGridTop + q.r - dn};
      grains.push_back(q);
    }
  auto run = [&](MPI_Comm comm, double &weight) {
    Coupled c(comm, 0, 1000, FacetMotion::velocity, &grains, &plate);
    c.coupling->hold(true);
    for (int k = 0; k < 7; ++k) c.step();
    weight = c.dem->weight();
    EXPECT_EQ(c.coupling->contact_count(), 24);
    // The Love-Weber stress sees the facet contacts: a box around the grains measures
    // sigma_zz V = sum of (centre - contact point)_z times the force = sum (r - dn) W.
    BoxGrid box;
    box.lo = {0, 0, kGridTop - 0.001};
    box.size = {0.083, 0.035, 0.02};
    box.n[0] = box.n[1] = box.n[2] = 1;
    const std::vector<BoxStress> sigma =
        reduce_box_stress(comm, box, stress_sums(box, measured_contacts(*c.dem)));
    double expected = 0;
    for (const ParticleInit &q : grains) {
      const double w = 9.81 * sphere_mass(q.r, Material{}.density);
      expected += (q.x.z - kGridTop) * w;
    }
    expected /= box.size.x * box.size.y * box.size.z;
    EXPECT_EQ(sigma[0].contacts, 24);
    EXPECT_NEAR(sigma[0].sigma[2][2], expected, 1e-6 * expected);
    return gather(c);
  };
  double weight = 0;
  const Result par = run(MPI_COMM_WORLD, weight);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    double total = 0;
    for (std::size_t k = 2; k < par.sums.size(); k += 3) total += par.sums[k];
    EXPECT_NEAR(-total / 7, weight, 1e-10 * weight);
    double w1 = 0;
    const Result ser = run(MPI_COMM_SELF, w1);
    expect_identical(par, ser);
  }
}

TEST(Coupled, ActionEqualsReactionAtEveryStep) {
  Coupled c(MPI_COMM_WORLD, 3, 5);
  double largest = 0;
  for (int k = 0; k < 600; ++k) {
    c.step();
    const Vec3 fp = c.coupling->step_force_on_particles(), fnode = c.coupling->step_force_on_nodes();
    const double scale = std::max(norm(fp), 1e-300);
    largest = std::max(largest, norm(fp));
    // Round-off of the Eq. 12 split (1e-16 relative) plus the exact sums' resolution (2^-60 N
    // per contribution).
    ASSERT_LE(norm(fp + fnode), 1e-13 * scale + 1e-16)
        << "step " << k << ": particles " << fp.z << " N, nodes " << fnode.z;
  }
  EXPECT_GT(largest, 0.0);  // the particles did load the grid
  EXPECT_GT(c.coupling->fe_steps(), 100);
}

TEST(Coupled, SameFacetForcesWhicheverRankOwnsTheParticles) {
  // Held grid: the FE does not move, so this isolates the facet distribution, the particle-facet
  // contacts of particles near slab faces and the reduction into the FE owners. 1,500 steps (214 FE
  // intervals and 2 steps): the sums of an unfinished interval are compared too.
  auto run = [](MPI_Comm comm) {
    Coupled c(comm, 3, 7);
    c.coupling->hold(true);
    for (int k = 0; k < 1500; ++k) c.step();
    return gather(c);
  };
  const Result par = run(MPI_COMM_WORLD);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    const Result ser = run(MPI_COMM_SELF);
    double total = 0;
    for (std::size_t k = 2; k < ser.sums.size(); k += 3) total += ser.sums[k];
    EXPECT_LT(total, 0.0);  // the interval's facet reactions push the grid down
    expect_identical(par, ser);
  }
}

TEST(Coupled, HeapOnClampedStripIsCarriedByTheClamps) {
  // The seated heap settles on the strip held rigid for 4,000 steps, then the strip is released
  // and sags for 20,000 steps until grains and grid are at rest (an FE step every 5 DE steps, fictitious FE
  // masses, mass-proportional damping 300/s). At equilibrium the facets carry the grains' weight and the
  // clamps carry it plus the grid's own.
  auto run = [](MPI_Comm comm, double &reaction, double &weight, double &grid, double &iface) {
    Coupled c(comm, 0, 5);
    for (int k = 0; k < 24000; ++k) {
      c.coupling->hold(k < 4000);
      c.step();
    }
    EXPECT_GT(c.coupling->fe_steps(), 3000);
    reaction = support_reaction(*c.model, 2);
    weight = c.dem->weight();
    grid = 9.81 * c.model->total_physical_mass();
    iface = c.coupling->step_force_on_particles().z;
    EXPECT_LT(c.dem->kinetic_energy(), 1e-12);  // J: at rest
    return gather(c);
  };
  double reaction = 0, weight = 0, grid = 0, iface = 0;
  const Result par = run(MPI_COMM_WORLD, reaction, weight, grid, iface);
  if (rank_of(MPI_COMM_WORLD) == 0)
    std::printf(
        "[heap] clamps %.9g N, grains %.9g N, grid %.9g N: clamps / (grains + grid) = %.7f, facets / grains "
        "= %.7f\n",
        reaction, weight, grid, reaction / (weight + grid), iface / weight);
  EXPECT_NEAR(reaction / (weight + grid), 1.0, 1e-4);
  EXPECT_NEAR(iface / weight, 1.0, 1e-4);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    double r1 = 0, w1 = 0, g1 = 0, i1 = 0;
    const Result ser = run(MPI_COMM_SELF, r1, w1, g1, i1);
    EXPECT_EQ(w1, weight);
    // The whole coupled run is the same at any np: particles, the FE assembly (exact sums) and
    // the facet reactions are rank-count independent, bit for bit.
    EXPECT_EQ(r1, reaction) << "np 1 vs this np";
    EXPECT_EQ(i1, iface);
    expect_identical(par, ser);
  }
}

// Sub-cycling: 5 FE steps per interval of 10 DE steps. The FE mass scale is 25 times smaller than
// with one step per interval; the facets follow the 5 steps' central-difference path without a
// jump, at the velocity the contact law sees (x(j+1) - x(j) = dt_DE v(j) at every DE step, across
// sub-step and interval boundaries alike); and the run is the same at any np, bit for bit.
TEST(Coupled, SubcycledFacetsFollowTheFePathAtAnyNp) {
  auto run = [](MPI_Comm comm, int subcycles, double &mass_scale, double &worst, double &largest) {
    Coupled c(comm, 0, 10, FacetMotion::velocity, nullptr, nullptr, subcycles);
    mass_scale = c.model->mass_scale();
    EXPECT_EQ(c.coupling->fe_dt(), 10 * c.dem->dt() / subcycles);
    // A facet corner near the middle of the strip (free to move), tracked on the rank that holds it.
    worst = largest = 0;
    std::int64_t node = -1;
    Vec3 x_prev{}, v_prev{};
    bool have_prev = false;
    for (int k = 0; k < 3000; ++k) {
      c.coupling->hold(k < 500);
      // Sampled after the DE step, where the facets are and move at, before the coupling's FE step
      // (which sets the next interval's path).
      c.dem->step();
      const InterfaceFacets &f = c.coupling->exchange().facets();
      std::size_t facet = f.num_facets();
      for (std::size_t q = 0; q < f.num_facets() && facet == f.num_facets(); ++q) {
        const Vec3 p = f.node_position(f.facet_corner_a(q));
        if ((node < 0 && std::fabs(p.x - 0.04) < 2e-3 && std::fabs(p.y - 0.0175) < 2e-3 &&
             p.z > kGridTop - 1e-3) ||
            f.node_id(f.facet_corner_a(q)) == node)
          facet = q;
      }
      if (facet == f.num_facets()) {
        have_prev = false;
        c.coupling->after_dem_step();
        continue;
      }
      node = f.node_id(f.facet_corner_a(facet));
      const double w[3] = {1, 0, 0};
      const Vec3 x = f.node_position(f.facet_corner_a(facet)), v = f.velocity_at(facet, w);
      if (have_prev) {
        worst = std::max(worst, norm(x - x_prev - c.dem->dt() * v_prev));
        largest = std::max(largest, norm(c.dem->dt() * v_prev));
      }
      x_prev = x, v_prev = v, have_prev = true;
      c.coupling->after_dem_step();
    }
    int size = 1;
    MPI_Comm_size(comm, &size);
    if (size == 1) {
      EXPECT_GE(node, 0);  // the path is checked on the serial runs (every rank holds every facet)
    }
    EXPECT_EQ(c.coupling->fe_steps(), (3000 - 500) / 10 * subcycles);
    return gather(c);
  };
  double s1 = 0, s5 = 0, worst = 0, largest = 0, w1 = 0, l1 = 0;
  const Result par = run(MPI_COMM_WORLD, 5, s5, worst, largest);
  if (rank_of(MPI_COMM_WORLD) == 0) {
    run(MPI_COMM_SELF, 1, s1, w1, l1);
    double ws = 0, ls = 0, s5s = 0;
    const Result ser = run(MPI_COMM_SELF, 5, s5s, ws, ls);
    std::printf(
        "[subcycles] mass scale %.6g (k = 1) / %.6g (k = 5) = %.6f; facet path: worst |x(j+1) - x(j) - dt "
        "v(j)| "
        "%.2e m for steps up to %.2e m (k = 5), %.2e m of %.2e m (k = 1)\n",
        s1, s5, s1 / s5, ws, ls, w1, l1);
    EXPECT_GT(s5, 1.0);  // still scaled, so the ratio is the square of the step ratio
    EXPECT_NEAR(s1 / s5, 25.0, 25.0 * 1e-12);
    // The grid moves (1e-10 m per DE step and more after the release) and the facets follow the
    // path to round-off of their positions (ulp(0.04 m) = 7e-18 m).
    EXPECT_GT(ls, 1e-11);
    EXPECT_LT(ws, 1e-16);
    EXPECT_LT(w1, 1e-16);
    EXPECT_EQ(s5s, s5);
    expect_identical(par, ser);
  }
}

}  // namespace
}  // namespace fedem
