#include "mpi/phase_timer.hpp"

#include <map>

#include "mpi/error.hpp"

namespace fedem {

PhaseTimer::PhaseTimer(const std::string &name) : name_(name) {
  // One PETSc event per name for the whole process (several systems may share it).
  static std::map<std::string, PetscLogEvent> registered;
  static PetscClassId class_id = 0;
  if (!class_id) FEDEM_PETSC(PetscClassIdRegister("fedem", &class_id));
  auto it = registered.find(name);
  if (it == registered.end()) {
    FEDEM_PETSC(PetscLogEventRegister(name.c_str(), class_id, &event_));
    registered[name] = event_;
  } else {
    event_ = it->second;
  }
}

}  // namespace fedem
