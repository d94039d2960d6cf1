#include "mpi/error.hpp"

#include <vector>

namespace fedem {

namespace {
std::string &last_petsc_message() {
  static std::string m;
  return m;
}
PetscErrorCode record_error(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p,
                            const char *mess, void *) {
  if (p == PETSC_ERROR_INITIAL) last_petsc_message() = mess ? mess : "";
  return n;
}
}  // namespace

void install_petsc_error_handler() {
  PetscPushErrorHandler(record_error, nullptr);
}

void throw_petsc_error(PetscErrorCode code, const char *call, const char *file, int line, bool collective) {
  std::string msg = last_petsc_message();
  last_petsc_message().clear();
  if (msg.empty()) {
    const char *text = nullptr;
    PetscErrorMessage(code, &text, nullptr);
    msg = text ? text : "unknown PETSc error";
  }
  // Option errors name the option already; internal ones also say where.
  if (collective) throw Error(msg, true);
  throw Error("PETSc: " + msg + " (in " + call + " at " + file + ":" + std::to_string(line) + ")");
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
