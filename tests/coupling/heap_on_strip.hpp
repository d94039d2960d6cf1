// A heap of grains on a geogrid strip clamped at both ends, coupled (the coupling tests' and the
// held-state test's problem): the strip, the grains (layers dropped on it, or seated in its
// apertures) and the whole coupled system on a communicator; a run's particles and nodal sums
// gathered on rank 0 and compared bit for bit.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "coupling/coupling.hpp"
#include "coupling/fe_supports.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_io.hpp"
#include "fem/dynamic_relaxation.hpp"
#include "fem/fe_mesh.hpp"
#include "fem/fe_model.hpp"
#include "fem/geogrid_mesh.hpp"

namespace fedem {
namespace {

// An 83 x 35 mm strip (outer faces), 8 mm pitch (5 mm apertures), ribs 3 mm wide and 4 mm thick, two bricks
// per segment, mid-plane at z = 20 mm (top at 22 mm); spans the DEM box in x and y.
GeogridParams strip() {
  GeogridParams g;
  g.length = 0.083;
  g.width = 0.035;
  g.transverse_ribs = 11;
  g.longitudinal_ribs = 5;
  g.rib_width = 3e-3;
  g.rib_thickness = 4e-3;
  g.center_x = 0.0415;
  g.center_y = 0.0175;
  g.segment_elements = 2;
  return g;
}
constexpr double kGridTop = 0.022;

// Layers of particles (r 3.6-4.4 mm, larger than the apertures) over the strip, jittered so that
// they pack instead of standing in columns; the lowest layer just touches the grid.
std::vector<ParticleInit> heap_particles(int layers) {
  std::vector<ParticleInit> p;
  std::int64_t id = 0;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 8; ++i) {
        ParticleInit q;
        q.gid = id++;
        q.r = 0.004 + 0.0004 * std::sin(1.3 * static_cast<double>(q.gid));
        q.x = {0.0055 + 0.0102 * i + 0.0008 * std::sin(2.1 * q.gid),
               0.0065 + 0.0107 * j + 0.0008 * std::cos(1.7 * q.gid), kGridTop + 0.0044 + 0.0095 * k};
        if (k == 0) q.x.z = kGridTop + q.r - 1e-6;
        p.push_back(q);
      }
  return p;
}

// A heap that starts near rest: a 4 mm grain seated in each of the strip's 40 apertures (on the
// four rib edges, 10 nm overlap), and a second layer of 3.9 mm grains in the hollows between them,
// over the junctions.
std::vector<ParticleInit> seated_heap() {
  std::vector<ParticleInit> p;
  const double r = 0.004, half = 0.0025, seat = std::sqrt((r - 1e-8) * (r - 1e-8) - half * half);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 10; ++i) {
      ParticleInit q;
      q.gid = static_cast<std::int64_t>(p.size());
      q.r = r;
      q.x = {0.0055 + 0.008 * i, 0.0055 + 0.008 * j, kGridTop + seat};
      p.push_back(q);
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 9; ++i) {
      ParticleInit q;
      q.gid = static_cast<std::int64_t>(p.size());
      q.r = 0.0039;
      q.x = {0.0095 + 0.008 * i, 0.0095 + 0.008 * j, kGridTop + seat + 0.0056};
      p.push_back(q);
    }
  return p;
}

struct Coupled {
  std::unique_ptr<FeMesh> mesh;
  std::unique_ptr<FeModel> model;
  std::unique_ptr<DynamicRelaxation> dr;
  std::unique_ptr<DemSystem> dem;
  std::unique_ptr<Coupling> coupling;

  // layers > 0: heap_particles(layers); 0: seated_heap(); or the given particles. The FE body is
  // the geogrid strip, or `body` if given.
  Coupled(MPI_Comm comm, int layers, int substeps, FacetMotion motion = FacetMotion::velocity,
          const std::vector<ParticleInit> *given = nullptr, const HexMesh *body = nullptr,
          int subcycles = 1) {
    DemParams p;
    p.dt = 8e-6;
    p.domain = {{0, 0, 0}, {0.083, 0.035, 0.2}};
    Material soil;  // Table 1 sand: E = 38 MPa, friction 0.68, rolling resistance
    Material wall;
    wall.friction = 0;  // frictionless walls carry no vertical load
    std::vector<Wall> walls;
    for (const auto &[name, point, normal] :
         {std::tuple<const char *, Vec3, Vec3>{"x0", {0, 0, 0}, {1, 0, 0}},
          {"x1", {0.083, 0, 0}, {-1, 0, 0}},
          {"y0", {0, 0, 0}, {0, 1, 0}},
          {"y1", {0, 0.035, 0}, {0, -1, 0}}}) {
      Wall w;
      w.name = name, w.point = point, w.normal = normal;
      walls.push_back(w);
    }
    dem = std::make_unique<DemSystem>(comm, p, MaterialTable({soil}), std::vector<Material>{wall}, walls);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank != 0)
      dem->set_particles({});
    else
      dem->set_particles(given ? *given : (layers > 0 ? heap_particles(layers) : seated_heap()));
    const HexMesh hm = body ? *body : build_geogrid(strip(), kGridTop - 0.002, "geogrid0");
    mesh = std::make_unique<FeMesh>(comm, hm);
    model = std::make_unique<FeModel>(*mesh, std::vector<hex8::Material>{{1.4e9, 0.3, 910}},
                                      hex8::Kinematics::small_strain);
    clamp_x_ends(*model, 1.5e-3);
    model->add_body_force({0, 0, -9.81});
    DrParams d;
    d.mass_scaling = MassScaling::automatic;
    d.damping_mode = DampingMode::fixed;  // Underwood's adaptive estimate follows the grains' rattle
    d.damping = 300;                      // 1/s: about critical for the strip's first mode
    dr = std::make_unique<DynamicRelaxation>(*model, d);
    CouplingParams cp;
    cp.substeps = substeps;
    cp.subcycles = subcycles;
    cp.motion = motion;
    coupling = std::make_unique<Coupling>(*dem, *model, *dr, cp);
  }
  void step() {
    dem->step();
    coupling->after_dem_step();
  }
};

int rank_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}

// Particles and nodal sums of a run, gathered on rank 0.
struct Result {
  std::vector<ParticleRow> particles;
  std::vector<std::int64_t> nodes;
  std::vector<double> sums;  // 3 per node
};

Result gather(Coupled &c) {
  Result r;
  r.particles = gather_particles(*c.dem);
  const auto sums = c.coupling->interval_sums();
  std::vector<std::int64_t> ids;
  std::vector<double> f;
  for (const auto &s : sums) {
    ids.push_back(s.node);
    for (int d = 0; d < 3; ++d) f.push_back(s.f[d].value());
  }
  int n = static_cast<int>(ids.size()), size = 1;
  MPI_Comm comm = c.dem->comm();
  MPI_Comm_size(comm, &size);
  std::vector<int> counts(size), disp(size), counts3(size), disp3(size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  int total = 0;
  for (int k = 0; k < size; ++k) {
    disp[k] = total, total += counts[k];
    counts3[k] = 3 * counts[k], disp3[k] = 3 * disp[k];
  }
  std::vector<std::int64_t> all_ids(total);
  std::vector<double> all_f(3 * static_cast<std::size_t>(total));
  MPI_Gatherv(ids.data(), n, MPI_INT64_T, all_ids.data(), counts.data(), disp.data(), MPI_INT64_T, 0, comm);
  MPI_Gatherv(f.data(), 3 * n, MPI_DOUBLE, all_f.data(), counts3.data(), disp3.data(), MPI_DOUBLE, 0, comm);
  // By node id.
  std::vector<std::size_t> order(all_ids.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return all_ids[a] < all_ids[b]; });
  for (std::size_t k : order) {
    r.nodes.push_back(all_ids[k]);
    for (int d = 0; d < 3; ++d) r.sums.push_back(all_f[3 * k + d]);
  }
  return r;
}

// Bitwise comparison of two gathered results (rank 0).
void expect_identical(const Result &a, const Result &b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const ParticleRow &p = a.particles[i], &q = b.particles[i];
    ASSERT_EQ(p.id, q.id);
    EXPECT_EQ(p.x, q.x) << "particle " << p.id;
    EXPECT_EQ(p.y, q.y) << "particle " << p.id;
    EXPECT_EQ(p.z, q.z) << "particle " << p.id;
    EXPECT_EQ(p.vz, q.vz) << "particle " << p.id;
  }
  ASSERT_EQ(a.nodes, b.nodes);
  ASSERT_EQ(a.sums.size(), b.sums.size());
  for (std::size_t k = 0; k < a.sums.size(); ++k)
    EXPECT_EQ(a.sums[k], b.sums[k]) << "node " << a.nodes[k / 3];
}

}  // namespace
}  // namespace fedem
