// Progress lines for a run outside the staged studies' loop (the FE-only geogrid tension; the
// staged studies' lines are StudyRun's, study_run.hpp): step, simulated time, unbalanced force,
// steps/s and ETA, printed by rank 0 about every `interval` seconds (the decision is rank 0's
// clock, broadcast, so every rank takes part in the same collectives). And the unbalanced-force
// ratio as every progress line prints it.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <string>

namespace fedem {

// The unbalanced-force ratio as printed: "%.3e", or what an infinite ratio means (no contact
// force to compare the net forces with: the particles are apart, or none has stepped yet).
std::string unbalanced_text(double ratio);

class Progress {
 public:
  // total_steps = 0: the stage ends on a criterion (convergence); no ETA is printed.
  Progress(MPI_Comm comm, std::string stage, std::int64_t total_steps, double interval_seconds);
  // Call every step; `unbalanced` is evaluated (collectively) only when a line is printed.
  void update(std::int64_t step, double time, const std::function<double()> &unbalanced);
  void finish(std::int64_t step, double time, double unbalanced);

 private:
  void print(std::int64_t step, double time, double unbalanced);
  MPI_Comm comm_;
  int rank_ = 0;
  std::string stage_;
  std::int64_t total_;
  double interval_, start_, last_;
  std::int64_t first_step_ = -1;
};

}  // namespace fedem
