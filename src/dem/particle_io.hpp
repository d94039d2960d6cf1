// Plain-text particle files, so that packings from YADE, LIGGGHTS or LAMMPS can be read and
// results compared.
//
// Reading, two forms (told apart by the first line):
//  - fedem's text (and YADE's export.text): one particle per line, SI units, '#' starts a
//    comment. Columns are named by an optional header comment "# columns: id x y z r mat vx vy vz
//    wx wy wz" (any order, a subset that contains x y z r; "radius" for r); without it, 4 numbers
//    are "x y z r", 5 are "x y z r mat" and 8 are "id x y z r vx vy vz" (the export format).
//    Ids default to the particle's 1-based rank in the file.
//  - a LAMMPS or LIGGGHTS `dump custom` text file, unedited ("ITEM: TIMESTEP" ... "ITEM: ATOMS id
//    type x y z radius vx vy vz omegax omegay omegaz ..."): the last frame, columns by name (x or
//    xu, radius or diameter, omega* or w* for spins, type t as material t - 1; other columns are
//    ignored, scaled coordinates refused), sorted by id; a truncated frame is an error.
// Writing: "id x y z r vx vy vz", sorted by id, 17 significant digits, with the header comment.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace fedem {

// Read on rank 0 (the others get an empty list); every error is collective and names the file
// and line. `max_count` < 0 reads all particles, otherwise the first max_count.
std::vector<ParticleInit> read_particles_text(MPI_Comm comm, const std::string &path,
                                              std::int64_t max_count = -1);

// Gathers the owned particles of all ranks on rank 0 and writes them (atomically: a temporary
// file renamed when complete).
void export_particles_text(const DemSystem &dem, const std::string &path);

struct ParticleRow {
  std::int64_t id;
  double x, y, z, r, vx, vy, vz;
};
// All owned particles gathered on rank 0, sorted by id (empty elsewhere).
std::vector<ParticleRow> gather_particles(const DemSystem &dem);

}  // namespace fedem
