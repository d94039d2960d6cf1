#include "app/progress.hpp"

#include <cmath>
#include <cstdio>

namespace fedem {

Progress::Progress(MPI_Comm comm, std::string stage, std::int64_t total_steps, double interval_seconds)
    : comm_(comm), stage_(std::move(stage)), total_(total_steps), interval_(interval_seconds) {
  MPI_Comm_rank(comm_, &rank_);
  start_ = last_ = MPI_Wtime();
}

void Progress::update(std::int64_t step, double time, const std::function<double()> &unbalanced) {
  if (first_step_ < 0) first_step_ = step;
  if (step % 50 != 0) return;
  int due = 0;
  if (rank_ == 0) due = MPI_Wtime() - last_ >= interval_;
  MPI_Bcast(&due, 1, MPI_INT, 0, comm_);
  if (due) print(step, time, unbalanced());
}

void Progress::finish(std::int64_t step, double time, double unbalanced) {
  print(step, time, unbalanced);
}

std::string unbalanced_text(double ratio) {
  if (std::isinf(ratio)) return "none (no contact forces)";
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", ratio);
  return b;
}

void Progress::print(std::int64_t step, double time, double unbalanced) {
  const double now = MPI_Wtime();
  last_ = now;
  if (rank_ != 0) return;
  const double rate = (step - std::max<std::int64_t>(first_step_, 0)) / std::max(1e-9, now - start_);
  if (total_ > 0) {
    const double eta = rate > 0 ? (total_ - step) / rate : 0.0;
    std::printf("[%s] step %lld/%lld  t = %.6e s  unbalanced force = %s  %.0f steps/s  ETA %.0f s\n",
                stage_.c_str(), static_cast<long long>(step), static_cast<long long>(total_), time,
                unbalanced_text(unbalanced).c_str(), rate, eta);
  } else {
    std::printf("[%s] step %lld  t = %.6e s  residual = %s  %.0f steps/s\n", stage_.c_str(),
                static_cast<long long>(step), time, unbalanced_text(unbalanced).c_str(), rate);
  }
  std::fflush(stdout);
}

}  // namespace fedem
