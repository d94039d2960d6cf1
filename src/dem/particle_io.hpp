// Plain-text particle files, so that packings from YADE, LIGGGHTS or LAMMPS can be read and
// results compared.
//
// Reading: one particle per line, SI units, '#' starts a comment. Columns are named by an optional
// header comment "# columns: id x y z r mat vx vy vz" (any order, a subset that contains x y z r);
// without it, 4 numbers are "x y z r", 5 are "x y z r mat" and 8 are "id x y z r vx vy vz" (the
// export format). Ids default to the particle's 1-based rank in the file.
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
