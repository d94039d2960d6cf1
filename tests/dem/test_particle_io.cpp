// dem/particle_io.cpp: spin columns named in a "# columns:" header, and LAMMPS / LIGGGHTS
// `dump custom` files read as they are (the last frame, columns by name); what is wrong with a
// file is one error naming the file and line.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <fstream>
#include <string>

#include "dem/particle_io.hpp"
#include "mpi/error.hpp"

using namespace fedem;

namespace {

std::string write_file(const std::string &name, const std::string &text) {
  std::ofstream(name) << text;
  return name;
}

// The collective error reading `path` gives ("" if none).
std::string error_reading(const std::string &path) {
  try {
    read_particles_text(PETSC_COMM_WORLD, path);
  } catch (const Error &e) {
    EXPECT_TRUE(e.collective());
    return e.what();
  }
  return "";
}

// Two frames as LIGGGHTS writes them with
//   dump d all custom 1000 f id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius
// the atoms of the last frame not in id order.
const char *kDump =
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1.1\n0 0.3\n0 0.9\n"
    "ITEM: ATOMS id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius \n"
    "1 1 0.1 0.1 0.1 0 0 0 0 0 0 0 0 0 0 0 0 0.005\n"
    "2 1 0.2 0.1 0.1 0 0 0 0 0 0 0 0 0 0 0 0 0.004\n"
    "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n0 1.1\n0 0.3\n0 0.9\n"
    "ITEM: ATOMS id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius \n"
    "7 2 0.3 0.15 0.05 0 0 0 0.5 0 -1 1e-3 0 0 0 12.5 0 0.006\n"
    "2 1 0.2 0.1 0.095 0 0 0 0 0 -0.25 0 0 0 0 0 -3 0.004\n"
    "1 1 0.1 0.1 0.0951 0 0 0 0 0 -0.5 0 0 0 1 2 3 0.005\n";

}  // namespace

TEST(ParticleIo, SpinColumnsNamedInTheHeader) {
  const auto p = read_particles_text(PETSC_COMM_WORLD,
                                     write_file("spin.txt",
                                                "# a spinning pair\n# columns: id x y z r vx vy vz wx wy wz\n"
                                                "4 0.1 0.1 0.1 0.005 0 0 -1 0 50 0\n"
                                                "9 0.2 0.1 0.1 0.004 0 0 0 -1.5 0 2e2\n"));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].gid, 4);
  EXPECT_EQ(p[0].w.y, 50.0);
  EXPECT_EQ(p[0].v.z, -1.0);
  EXPECT_EQ(p[1].w.x, -1.5);
  EXPECT_EQ(p[1].w.z, 200.0);
  // Spins alone, any order, with "radius".
  const auto q = read_particles_text(
      PETSC_COMM_WORLD, write_file("spin2.txt", "# columns: wz radius x y z\n7 0.003 0.1 0.2 0.3\n"));
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].w.z, 7.0);
  EXPECT_EQ(q[0].r, 0.003);
  EXPECT_EQ(q[0].gid, 1);
  EXPECT_NE(error_reading(write_file("spin_bad.txt", "# columns: x y z r spin\n1 1 1 1 1\n"))
                .find("spin_bad.txt:1: unknown column 'spin' (known: id x y z r mat vx vy vz wx wy wz)"),
            std::string::npos);
}

TEST(ParticleIo, LammpsDumpCustomLastFrame) {
  const auto p = read_particles_text(PETSC_COMM_WORLD, write_file("frames.dump", kDump));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].gid, 1);  // sorted by id
  EXPECT_EQ(p[1].gid, 2);
  EXPECT_EQ(p[2].gid, 7);
  EXPECT_EQ(p[0].x.z, 0.0951);  // the last frame's
  EXPECT_EQ(p[0].v.z, -0.5);
  EXPECT_EQ(p[0].w.x, 1.0);
  EXPECT_EQ(p[0].w.z, 3.0);
  EXPECT_EQ(p[0].r, 0.005);
  EXPECT_EQ(p[2].mat, 1);  // type 2
  EXPECT_EQ(p[2].w.y, 12.5);
  EXPECT_EQ(p[2].v.x, 0.5);
  // -dem_particles_max: the first ids of the last frame.
  const auto two = read_particles_text(PETSC_COMM_WORLD, "frames.dump", 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].gid, 2);
  // Diameter instead of radius, unwrapped coordinates, no id (ids by rank in the frame).
  const auto d = read_particles_text(
      PETSC_COMM_WORLD, write_file("diameter.dump",
                                   "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\n"
                                   "ITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\n"
                                   "ITEM: ATOMS xu yu zu diameter c_ke\n0.5 0.25 0.125 0.01 3.5\n"));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].r, 0.005);
  EXPECT_EQ(d[0].x.y, 0.25);
  EXPECT_EQ(d[0].gid, 1);
}

TEST(ParticleIo, DumpProblemsNameTheFileAndLine) {
  std::string cut = kDump;
  cut.resize(cut.rfind("1 1 0.1"));  // the last frame loses its last atom
  EXPECT_EQ(error_reading(write_file("cut.dump", cut)),
            "cut.dump: the frame of timestep 2000 holds 2 of its 3 atoms (a truncated dump?)");
  EXPECT_EQ(
      error_reading(write_file("scaled.dump",
                               "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id xs ys zs radius\n"
                               "1 0.5 0.5 0.5 0.01\n")),
      "scaled.dump:5: scaled coordinates ('xs') are not read: dump x y z (or xu yu zu) instead");
  EXPECT_EQ(
      error_reading(write_file(
          "noradius.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z\n1 0 0 0\n")),
      "noradius.dump:5: the ATOMS line lacks x y z and radius (or diameter)");
  EXPECT_EQ(
      error_reading(write_file("short.dump",
                               "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n"
                               "1 0 0 0\n")),
      "short.dump:6: 4 numbers, expected 5 as in the ITEM: ATOMS line");
}
