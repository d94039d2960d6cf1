#include "mpi/error.hpp"

#include <vector>

namespace fedem {

void throw_petsc_error(PetscErrorCode code, const char *call, const char *file, int line) {
  const char *text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw Error(std::string("PETSc error ") + std::to_string(code) + " (" + (text ? text : "?") +
              ") in " + call + " at " + file + ":" + std::to_string(line));
}

void check_collective(MPI_Comm comm, const std::string &local_message) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int mine = local_message.empty() ? size : rank, first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return;
  int len = rank == first ? static_cast<int>(local_message.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, comm);
  std::vector<char> text(local_message.begin(), local_message.end());
  text.resize(static_cast<size_t>(len));
  MPI_Bcast(text.data(), len, MPI_CHAR, first, comm);
  throw Error(std::string(text.begin(), text.end()), true);
}

}  // namespace fedem
