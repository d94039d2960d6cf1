// fedem's error model (two zones; docs/design.md, "Errors"):
//  - C++ code throws fedem::Error; PETSc calls made from C++ go through FEDEM_PETSC, which turns a
//    non-zero PetscErrorCode into that exception.
//  - An Error is either *collective* (every rank of the communicator detected it, with the same
//    message: main prints it once and every rank exits non-zero) or *local* (one rank only: main
//    prints "[rank r] message" and calls MPI_Abort so that no rank hangs in a collective).
#pragma once
#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace fedem {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string &what, bool collective = false)
      : std::runtime_error(what), collective_(collective) {}
  bool collective() const { return collective_; }

 private:
  bool collective_;
};

[[noreturn]] void throw_petsc_error(PetscErrorCode code, const char *call, const char *file, int line,
                                    bool collective = false);

// Installs a PETSc error handler that records PETSc's own message (instead of printing a
// traceback), so that the Error thrown by FEDEM_PETSC carries it in one line.
void install_petsc_error_handler();

// Every rank calls this with its own verdict; if any rank has a message, every rank throws the
// same collective Error (the message of the lowest failing rank). Never hangs: it is one
// collective that all ranks reach.
void check_collective(MPI_Comm comm, const std::string &local_message);

}  // namespace fedem

#define FEDEM_PETSC(call)                                                                \
  do {                                                                                   \
    PetscErrorCode fedem_ierr_ = (call);                                                 \
    if (fedem_ierr_) ::fedem::throw_petsc_error(fedem_ierr_, #call, __FILE__, __LINE__); \
  } while (0)

// For calls that fail on every rank alike (reading the options database, which all ranks share).
#define FEDEM_PETSC_ALL(call)                                                                  \
  do {                                                                                         \
    PetscErrorCode fedem_ierr_ = (call);                                                       \
    if (fedem_ierr_) ::fedem::throw_petsc_error(fedem_ierr_, #call, __FILE__, __LINE__, true); \
  } while (0)
