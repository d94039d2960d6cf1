// The distributed mesh: generators (SS-0 counts and volume), METIS partition and DMPlex
// distribution (every cell once, every node owned once, positions kept, orientation as DMPlex
// sees it), exposed surface, lumped mass and element deactivation.
#include <gtest/gtest.h>
#include <petscdmplex.h>

#include <cmath>

#include "fe_test_util.hpp"
#include "fem/fe_boundary.hpp"
#include "fem/fe_mesh.hpp"
#include "fem/fe_model.hpp"
#include "fem/formation_mesh.hpp"
#include "fem/geogrid_mesh.hpp"
#include "mpi/error.hpp"

using namespace fedem;
using namespace fedem::test;

TEST(GeogridMesh, DefaultSS0CountsAndVolume) {
  const GeogridParams p;
  const HexMesh m = build_geogrid(p, 0.1, "g");
  // 231 junctions + (11 x 20 + 21 x 10) segments x 4 bricks: the paper's "about 1,900".
  EXPECT_EQ(m.num_cells(), 1951);
  EXPECT_EQ(p.cell_count(), 1951);
  // Junction nodes are shared: two node layers of (rib-line nodes) with no duplicates.
  const double w = p.rib_width, t = p.rib_thickness;
  // Ribs run the sheet's full outer size (760 x 300 mm is 760 x 300 mm).
  const double v_exact = t * w * (11 * p.length + 21 * p.width - 11 * 21 * w);
  EXPECT_NEAR(mesh_volume(m), v_exact, 1e-12 * v_exact);
  // The outer rib faces lie on the stated sheet size, to the bit (they are the first and last
  // lattice lines): 760 x 300 mm, not 763 x 303 mm as when the outer rib centre lines sat there.
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (std::int64_t v = 0; v < m.num_nodes(); ++v)
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::fmin(lo[i], m.coords[3 * v + i]);
      hi[i] = std::fmax(hi[i], m.coords[3 * v + i]);
    }
  EXPECT_EQ(lo[0], p.x_min());
  EXPECT_EQ(hi[0], p.x_max());
  EXPECT_EQ(lo[1], p.y_min());
  EXPECT_EQ(hi[1], p.y_max());
  EXPECT_NEAR(hi[0] - lo[0], 0.760, 1e-15);
  EXPECT_NEAR(hi[1] - lo[1], 0.300, 1e-15);
  EXPECT_NEAR(p.pitch_y(), 0.0297, 1e-15);
  const auto nbr = face_neighbours(m);
  std::int64_t interior = 0;
  for (auto n : nbr) interior += n >= 0;
  // Every brick of a rib line touches its neighbours along the line: a connected sheet.
  EXPECT_GT(interior, 2 * (m.num_cells() - 1) - 1);
  const HexMesh two = build_geogrid_layers(p, {0.2, 0.175});
  EXPECT_EQ(two.num_cells(), 2 * 1951);
  EXPECT_EQ(two.group_names.size(), 2u);
  GeogridParams fine = p;
  fine.segment_elements = 8;
  fine.width_elements = 2;
  fine.thickness_elements = 2;
  EXPECT_EQ(build_geogrid(fine, 0, "g").num_cells(), fine.cell_count());
}

TEST(FeMesh, DistributionKeepsEveryCellAndNode) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  GeogridParams p;
  p.length = 0.193;
  p.width = 0.093;
  p.transverse_ribs = 6;
  p.longitudinal_ribs = 4;
  const HexMesh serial = build_geogrid(p, 0.05, "g");
  FeMesh mesh(comm, serial);
  EXPECT_EQ(mesh.global_cells(), serial.num_cells());
  EXPECT_EQ(mesh.global_nodes(), serial.num_nodes());
  // Each cell id once: the sums of ids and of squared ids match.
  double s1 = 0, s2 = 0;
  for (PetscInt c = 0; c < mesh.num_cells(); ++c) {
    s1 += double(mesh.cell_id(c));
    s2 += double(mesh.cell_id(c)) * double(mesh.cell_id(c));
  }
  const double n = double(serial.num_cells());
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, s1), n * (n - 1) / 2);
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, s2), (n - 1) * n * (2 * n - 1) / 6);
  // Positions and connectivity as generated.
  double err = 0;
  for (PetscInt v = 0; v < mesh.num_nodes(); ++v)
    for (int i = 0; i < 3; ++i)
      err = std::fmax(err, std::fabs(mesh.reference_position(v)[i] - serial.coords[3 * mesh.node_id(v) + i]));
  for (PetscInt c = 0; c < mesh.num_cells(); ++c)
    for (int a = 0; a < 8; ++a)
      EXPECT_EQ(mesh.node_id(mesh.cell_nodes(c)[a]), serial.cells[8 * mesh.cell_id(c) + a]);
  EXPECT_EQ(err, 0.0);
  // The partition spreads the cells (METIS: within 10 % of the mean).
  int size = 1;
  MPI_Comm_size(comm, &size);
  const double mean = n / size, mine = mesh.num_cells();
  EXPECT_LT(max_over_ranks(comm, mine), 1.1 * mean + 1);
  // DMPlex agrees on the orientation: its own FE geometry has positive Jacobians.
  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(mesh.dm(), 0, &cStart, &cEnd);
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscReal v0[3], J[9], invJ[9], detJ = 0;
    EXPECT_EQ(DMPlexComputeCellGeometryFEM(mesh.dm(), c, nullptr, v0, J, invJ, &detJ), 0);
    EXPECT_GT(detJ, 0) << "cell " << mesh.cell_id(c - cStart);
  }
}

TEST(FeMesh, SurfaceFacesPointOutwards) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const int nx = 5, ny = 3, nz = 2;
  FeMesh mesh(comm, box_mesh(nx, ny, nz, {0, 0, 0}, {0.5, 0.3, 0.2}, 0.2));
  FeModel model(mesh, {hex8::Material{}}, hex8::Kinematics::small_strain);
  const auto &faces = model.surface_faces();
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, double(faces.size())), 2.0 * (nx * ny + ny * nz + nz * nx));
  for (const SurfaceFace &f : faces) {
    double fc[3] = {0, 0, 0}, cc[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) fc[i] += 0.25 * mesh.reference_position(f.nodes[a])[i];
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) cc[i] += 0.125 * mesh.reference_position(mesh.cell_nodes(f.cell)[a])[i];
    const double *x0 = mesh.reference_position(f.nodes[0]), *x1 = mesh.reference_position(f.nodes[1]),
                 *x3 = mesh.reference_position(f.nodes[3]);
    const double e1[3] = {x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]},
                 e2[3] = {x3[0] - x0[0], x3[1] - x0[1], x3[2] - x0[2]};
    const double nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
    EXPECT_GT(nrm[0] * (fc[0] - cc[0]) + nrm[1] * (fc[1] - cc[1]) + nrm[2] * (fc[2] - cc[2]), 0);
  }
}

TEST(FeModel, LumpedMassesSumToElementMass) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const GeogridParams p;
  const HexMesh serial = build_geogrid(p, 0.1, "g");
  FeMesh mesh(comm, serial);
  hex8::Material mat;
  mat.density = 910;
  FeModel model(mesh, {mat}, hex8::Kinematics::small_strain);
  const double expected = mat.density * mesh_volume(serial);
  const double total = model.total_physical_mass();  // collective: every rank calls it
  if (rank_of(comm) == 0)
    std::printf("[fe] SS-0 sheet: %lld bricks, %lld nodes, mass %.6f kg (rho V = %.6f kg)\n",
                (long long)mesh.global_cells(), (long long)mesh.global_nodes(), total, expected);
  EXPECT_NEAR(total, expected, 1e-12 * expected);
}

namespace {

// A 0.6 x 0.1 x 0.2 m formation block of 5 cm bricks with a 0.2 x 0.1 x 0.1 m cavity at the top
// of its middle (x in [0.2, 0.4], z in [0.1, 0.2]).
HexMesh small_formation() {
  FormationParams fp;
  fp.box = {0, 0.6, 0, 0.1, 0, 0.2};
  fp.cavity = {0.2, 0.4, 0, 0.1, 0.1, 0.2};
  fp.element_size = 0.05;
  return build_formation(fp);
}

const hex8::Material kFormation{30e9, 0.2, 2400};

}  // namespace

TEST(FeModel, DeactivatedElementsContributeNothing) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh serial = small_formation();
  ASSERT_EQ(serial.group_names.size(), 2u);
  FeMesh mesh(comm, serial);
  const int cavity = mesh.group_index("formation_cavity");
  ASSERT_GE(cavity, 0);
  const hex8::Material mat = kFormation;
  FeModel model(mesh, {mat, mat}, hex8::Kinematics::small_strain);
  const double faces_before = sum_over_ranks(comm, double(model.surface_faces().size()));
  const double mass_before = model.total_physical_mass();
  model.deactivate_group(cavity);
  const double cavity_volume = 0.2 * 0.1 * 0.1;
  EXPECT_NEAR(mass_before - model.total_physical_mass(), mat.density * cavity_volume, 1e-9 * mass_before);
  // The cavity's floor (4 x 2 faces) and sides (2 x 2 each) become surface; its top (4 x 2) and its
  // faces on the block's y = 0 and y = 0.1 sides (4 x 2 each) go with it: 16 in, 24 out.
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, double(model.surface_faces().size())), faces_before - 8);

  // Nodes that only deactivated cells hold: moving them changes no force anywhere.
  std::vector<char> in_active(mesh.num_nodes(), 0);
  for (PetscInt c = 0; c < mesh.num_cells(); ++c)
    if (model.cell_active(c))
      for (int a = 0; a < 8; ++a) in_active[mesh.cell_nodes(c)[a]] = 1;
  auto field = [](const double *x) {
    return std::array<double, 3>{1e-4 * std::sin(9 * x[0]), 2e-4 * x[2], 1e-4 * x[1]};
  };
  set_nodal(model, model.displacement(), field);
  model.refresh_local();
  model.compute_internal_force();
  const std::vector<double> f1 = gather_by_id(model, model.internal_force());
  set_nodal(model, model.displacement(), [&](const double *x) {
    auto u = field(x);
    // +1 mm at cavity-only nodes (a node strictly inside the old cavity: x in (0.2, 0.4), z > 0.1).
    if (x[0] > 0.2 + 1e-9 && x[0] < 0.4 - 1e-9 && x[2] > 0.1 + 1e-9) u[2] += 1e-3;
    return u;
  });
  model.refresh_local();
  model.compute_internal_force();
  const std::vector<double> f2 = gather_by_id(model, model.internal_force());
  double scale = 0, diff = 0;
  for (std::size_t k = 0; k < f1.size(); ++k) {
    scale = std::fmax(scale, std::fabs(f1[k]));
    diff = std::fmax(diff, std::fabs(f2[k] - f1[k]));
  }
  EXPECT_GT(scale, 0);
  EXPECT_EQ(diff, 0.0);
  // Those nodes are frozen (constrained) and hold no force.
  const std::vector<double> f = gather_by_id(model, model.internal_force());
  for (std::size_t k = 0; k < serial.coords.size() / 3; ++k) {
    const double *x = &serial.coords[3 * k];
    if (x[0] > 0.2 + 1e-9 && x[0] < 0.4 - 1e-9 && x[2] > 0.1 + 1e-9) {
      for (int i = 0; i < 3; ++i) EXPECT_EQ(f[3 * k + i], 0.0);
    }
  }
  std::int64_t frozen_local = 0;
  for (char c : model.constrained()) frozen_local += c;
  // 3 x 1 interior node columns of the old cavity (x = 0.25, 0.3, 0.35; z = 0.15, 0.2) x 3 y lines.
  EXPECT_DOUBLE_EQ(sum_over_ranks(comm, double(frozen_local)), 3.0 * (3 * 2 * 3));
}

// hex8_im's internal force is applied as K_c u with each brick's condensed stiffness formed once:
// on a distorted mesh it equals the element-by-element evaluation with the modes' solve
// (hex8::internal_force_im), assembled here by hand, to rounding.
TEST(FeModel, CondensedStiffnessGivesTheIncompatibleModesForce) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  // Two groups of different stiffness: each brick's K_c takes its own group's material.
  HexMesh serial = test::box_mesh(5, 3, 2, {0, 0, 0}, {0.5, 0.3, 0.1}, 0.3);
  const int stiff = serial.add_group("stiff");
  for (std::int64_t c = 0; c < serial.num_cells(); c += 2) serial.cell_group[c] = stiff;
  FeMesh mesh(comm, serial);
  const std::vector<hex8::Material> mats = {{1.4e9, 0.3, 910}, {30e9, 0.2, 2400}};
  FeModel model(mesh, mats, hex8::Kinematics::small_strain, hex8::ElementType::hex8_im);
  auto field = [](const double *x) {
    return std::array<double, 3>{1e-4 * std::sin(9 * x[0]) * x[2], 2e-4 * x[2] * x[1], 3e-4 * x[0] * x[0]};
  };
  set_nodal(model, model.displacement(), field);
  model.refresh_local();
  model.compute_internal_force();
  const std::vector<double> f = gather_by_id(model, model.internal_force());
  std::vector<double> ref(serial.coords.size(), 0.0);
  for (std::int64_t c = 0; c < serial.num_cells(); ++c) {
    const hex8::Lame lame = hex8::Lame::of(mats[serial.cell_group[c]]);
    double X[8][3], u[8][3], fe[8][3];
    for (int a = 0; a < 8; ++a) {
      const double *x = &serial.coords[3 * serial.cells[8 * c + a]];
      const std::array<double, 3> ua = field(x);
      for (int i = 0; i < 3; ++i) X[a][i] = x[i], u[a][i] = ua[i];
    }
    hex8::Geometry g;
    hex8::IncompatibleModes im;
    ASSERT_TRUE(hex8::compute_geometry(X, g));
    ASSERT_TRUE(hex8::compute_incompatible_modes(X, g, lame, im));
    hex8::internal_force_im(g, im, lame, u, fe);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) ref[3 * serial.cells[8 * c + a] + i] += fe[a][i];
  }
  ASSERT_EQ(f.size(), ref.size());
  double scale = 0, diff = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    scale = std::fmax(scale, std::fabs(ref[k]));
    diff = std::fmax(diff, std::fabs(f[k] - ref[k]));
  }
  EXPECT_GT(scale, 1.0);  // N: a field that loads the bricks
  EXPECT_LT(diff, 1e-11 * scale);
}

TEST(FeBoundary, RigidGroupAndNodeSetFixEveryNamedNodeOnce) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  const HexMesh serial = small_formation();
  FeMesh mesh(comm, serial);
  const hex8::Material mat = kFormation;
  FeModel model(mesh, {mat, mat}, hex8::Kinematics::small_strain);
  auto constrained_dofs = [&] {
    std::int64_t n = 0;
    for (char c : model.constrained()) n += c;
    return sum_over_ranks(comm, double(n));
  };
  // A node set by id (nodes shared between ranks are named by each and fixed once).
  std::vector<std::int64_t> ids;
  for (std::int64_t k = 0; k < serial.num_nodes(); k += 7) ids.push_back(k);
  fix_node_set(model, ids, {false, true, false});
  EXPECT_DOUBLE_EQ(constrained_dofs(), double(ids.size()));
  model.clear_constraints();
  // The rigid formation: every node of its bricks, all components; the cavity's own nodes stay free.
  make_rigid(model, mesh.group_index("formation"));
  std::vector<char> in_solid(static_cast<std::size_t>(serial.num_nodes()), 0);
  for (std::int64_t c = 0; c < serial.num_cells(); ++c)
    if (serial.group_names[serial.cell_group[c]] == "formation")
      for (int a = 0; a < 8; ++a) in_solid[serial.cells[8 * c + a]] = 1;
  double solid_nodes = 0;
  for (char s : in_solid) solid_nodes += s;
  EXPECT_LT(solid_nodes, double(serial.num_nodes()));
  EXPECT_DOUBLE_EQ(constrained_dofs(), 3 * solid_nodes);
  EXPECT_THROW(make_rigid(model, 7), Error);  // no such group: a collective error on every rank
}
