// The measurements are the same bits at np = 1, 2 and 3: a settled bed (tests/data/bed_4k.txt)
// runs 120 steps under gravity with its reference positions reset at step 60; then the fabric and
// roses of a sub-region, the Love-Weber stress of a box grid and of a column, the porosity of a box
// grid and every particle's displacement are compared with those of a serial run of the same
// problem on rank 0's MPI_COMM_SELF (the engine is bitwise rank-count independent, the measurement
// sums exact).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cstring>
#include <memory>

#include "dem/box_porosity.hpp"
#include "dem/box_stress.hpp"
#include "dem/fabric.hpp"
#include "dem/measured_contacts.hpp"
#include "dem/particle_displacement.hpp"
#include "dem/particle_io.hpp"
#include "dem_test_util.hpp"

using namespace fedem;

namespace {

const Box kBed{{0, 0, 0}, {0.15, 0.3, 0.3}};

struct Results {
  Fabric fabric;
  std::vector<BoxStress> stress, column;
  std::vector<BoxPorosity> porosity;
  ParticleRows rows;  // all of them, on every rank
  std::int64_t contacts = 0;
};

template <class T>
bool same_bits(const T &a, const T &b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

Results run(MPI_Comm comm) {
  DemParams p;
  p.dt = 2e-5;
  p.domain = kBed;
  p.domain_margin = 0.05;
  DemSystem dem(comm, p, MaterialTable({Material{}}), {Material{}}, test::box_walls(kBed));
  dem.set_particles(read_particles_text(comm, FEDEM_TEST_DATA "/bed_4k.txt"));
  dem.run(60);
  dem.reset_reference_positions();
  dem.run(60);
  Results r;
  const ContactSet c = measured_contacts(dem);
  r.fabric = reduce_fabric(comm, fabric_sums(c.pairs, {{0.02, 0.0, 0.0}, {0.13, 0.3, 0.05}}, 12));
  BoxGrid g, column, pg;
  EXPECT_EQ(make_box_grid(kBed, {0.05, 0.1, 0.025}, g), "");
  EXPECT_EQ(make_box_grid({{0.05, 0.0, 0.0}, {0.1, 0.3, 0.3}}, {0.05, 0.3, 0.025}, column), "");
  EXPECT_EQ(make_box_grid(kBed, {0.05, 0.1, 0.02}, pg), "");
  r.stress = reduce_box_stress(comm, g, stress_sums(g, c));
  r.column = reduce_box_stress(comm, column, stress_sums(column, c));
  const ParticleStore &ps = dem.particles();
  r.porosity = box_porosity(comm, pg, ps.x.data(), ps.r.data(), ps.n_owned);
  r.contacts = dem.counts().contacts;
  // Gather the id-sorted runs of all ranks, in rank order: the whole list in id order.
  const ParticleRows mine = particle_rows_by_id(dem);
  std::vector<double> flat;
  for (std::size_t k = 0; k < mine.size(); ++k)
    for (double v :
         {static_cast<double>(mine.id[k]), mine.radius[k], mine.x[k].x, mine.x[k].y, mine.x[k].z,
          mine.x_ref[k].x, mine.x_ref[k].y, mine.x_ref[k].z, mine.rot[k].x, mine.rot[k].y, mine.rot[k].z})
      flat.push_back(v);
  int size = 1;
  MPI_Comm_size(comm, &size);
  int n = static_cast<int>(flat.size());
  std::vector<int> counts(size), displs(size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int k = 0; k < size; ++k) displs[k] = total, total += counts[k];
  std::vector<double> all(total);
  MPI_Allgatherv(flat.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm);
  for (int k = 0; k < total; k += 11) {
    r.rows.id.push_back(static_cast<std::int64_t>(all[k]));
    r.rows.radius.push_back(all[k + 1]);
    r.rows.x.push_back({all[k + 2], all[k + 3], all[k + 4]});
    r.rows.x_ref.push_back({all[k + 5], all[k + 6], all[k + 7]});
    r.rows.rot.push_back({all[k + 8], all[k + 9], all[k + 10]});
  }
  return r;
}

}  // namespace

TEST(MeasureRankInvariance, SameBitsAsSerial) {
  const Results par = run(PETSC_COMM_WORLD);
  // The state measured is not trivial: contacts everywhere, particles that moved.
  EXPECT_GT(par.fabric.contacts, 300);
  EXPECT_EQ(par.rows.size(), 4000u);
  double moved = 0;
  for (std::size_t k = 0; k < par.rows.size(); ++k)
    moved = std::max(moved, norm(par.rows.x[k] - par.rows.x_ref[k]));
  EXPECT_GT(moved, 1e-6);
  double turned = 0;
  for (const Vec3 &a : par.rows.rot) turned = std::max(turned, norm(a));
  EXPECT_GT(turned, 1e-6);  // rotations since the reference, not since the start
  for (std::size_t k = 1; k < par.rows.size(); ++k) EXPECT_LT(par.rows.id[k - 1], par.rows.id[k]);

  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) return;
  const Results ser = run(MPI_COMM_SELF);
  EXPECT_EQ(par.contacts, ser.contacts);
  EXPECT_EQ(par.fabric.contacts, ser.fabric.contacts);
  EXPECT_TRUE(same_bits(par.fabric.phi, ser.fabric.phi));
  EXPECT_TRUE(same_bits(par.fabric.eigenvalues, ser.fabric.eigenvalues));
  EXPECT_TRUE(same_bits(par.fabric.eigenvectors, ser.fabric.eigenvectors));
  EXPECT_EQ(par.fabric.rose, ser.fabric.rose);
  for (const auto &[a, b] : {std::pair{&par.stress, &ser.stress}, std::pair{&par.column, &ser.column}}) {
    ASSERT_EQ(a->size(), b->size());
    for (std::size_t k = 0; k < a->size(); ++k) {
      EXPECT_TRUE(same_bits((*a)[k].sigma, (*b)[k].sigma)) << "stress box " << k;
      EXPECT_EQ((*a)[k].contacts, (*b)[k].contacts) << "stress box " << k;
    }
  }
  ASSERT_EQ(par.porosity.size(), ser.porosity.size());
  for (std::size_t k = 0; k < par.porosity.size(); ++k) {
    EXPECT_TRUE(same_bits(par.porosity[k].porosity, ser.porosity[k].porosity)) << "porosity box " << k;
    EXPECT_EQ(par.porosity[k].particles, ser.porosity[k].particles);
  }
  ASSERT_EQ(par.rows.size(), ser.rows.size());
  EXPECT_EQ(par.rows.id, ser.rows.id);
  for (std::size_t k = 0; k < par.rows.size(); ++k) {
    EXPECT_TRUE(same_bits(par.rows.x[k], ser.rows.x[k])) << "particle " << par.rows.id[k];
    EXPECT_TRUE(same_bits(par.rows.x_ref[k], ser.rows.x_ref[k])) << "particle " << par.rows.id[k];
    EXPECT_TRUE(same_bits(par.rows.rot[k], ser.rows.rot[k])) << "particle " << par.rows.id[k];
  }
}
