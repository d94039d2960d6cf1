// Per-phase wall-clock accounting: each phase is a PETSc log event (so -log_view explains a run)
// and also keeps its own accumulated seconds for summary.json.
#pragma once
#include <petsclog.h>
#include <petscsys.h>

#include <string>
#include <vector>

namespace fedem {

class PhaseTimer {
 public:
  // Registers (once per process) a PETSc log event called `name`.
  explicit PhaseTimer(const std::string &name);
  void begin() {
    PetscLogEventBegin(event_, 0, 0, 0, 0);
    start_ = MPI_Wtime();
  }
  void end() {
    seconds_ += MPI_Wtime() - start_;
    PetscLogEventEnd(event_, 0, 0, 0, 0);
  }
  double seconds() const { return seconds_; }
  const std::string &name() const { return name_; }
  void reset() { seconds_ = 0; }

 private:
  std::string name_;
  PetscLogEvent event_ = 0;
  double start_ = 0, seconds_ = 0;
};

// RAII section of a phase.
class PhaseScope {
 public:
  explicit PhaseScope(PhaseTimer &t) : t_(t) { t_.begin(); }
  ~PhaseScope() { t_.end(); }
  PhaseScope(const PhaseScope &) = delete;
  PhaseScope &operator=(const PhaseScope &) = delete;

 private:
  PhaseTimer &t_;
};

}  // namespace fedem
