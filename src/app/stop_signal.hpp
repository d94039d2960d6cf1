// Stopping a run on SIGTERM or SIGINT, and the command that resumes it.
//
// The handlers only set a flag (async-signal-safe). Checkpointing looks at it on every rank every
// few steps, in one small reduction, so that every rank stops after the same step with a
// checkpoint. A second signal kills at once.
#pragma once
#include <string>

namespace fedem {

// The program's command line as typed, for resume_command (main).
void set_command_line(int argc, char **argv);

// The command that resumes the run from `checkpoint` at `ranks` ranks: the command line given to
// set_command_line, with -restart set to `checkpoint`.
std::string resume_command(int ranks, const std::string &checkpoint);

// Installs the SIGTERM and SIGINT handlers for its lifetime (the previous handlers are put back
// by the destructor) and clears the flag. One at a time.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals &) = delete;
  StopSignals &operator=(const StopSignals &) = delete;

  // The signal received since construction (SIGTERM or SIGINT), or 0. This process only.
  static int received();
  static const char *name(int signal);  // "SIGTERM", "SIGINT"
};

}  // namespace fedem
