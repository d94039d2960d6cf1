#include "app/stop_signal.hpp"

#include <csignal>
#include <cstring>
#include <vector>

namespace fedem {

namespace {

std::vector<std::string> &command_line() {
  static std::vector<std::string> args;
  return args;
}

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int s) {
  if (g_signal != 0) {  // a second signal: stop now
    std::signal(s, SIG_DFL);
    std::raise(s);
    return;
  }
  g_signal = s;
}

struct sigaction g_previous[2];
constexpr int kSignals[2] = {SIGTERM, SIGINT};

std::string shell_quote(const std::string &a) {
  if (!a.empty() &&
      a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=/.,:@%") ==
          std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void set_command_line(int argc, char **argv) {
  command_line().assign(argv, argv + argc);
}

std::string resume_command(int ranks, const std::string &checkpoint) {
  std::string cmd = "mpirun -np " + std::to_string(ranks);
  const auto &args = command_line();
  bool replaced = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    cmd += " " + shell_quote(args[k]);
    if (args[k] == "-restart" && k + 1 < args.size()) {
      cmd += " " + shell_quote(checkpoint);
      ++k;
      replaced = true;
    }
  }
  if (!replaced) cmd += " -restart " + shell_quote(checkpoint);
  return cmd;
}

StopSignals::StopSignals() {
  g_signal = 0;
  for (int k = 0; k < 2; ++k) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(kSignals[k], &sa, &g_previous[k]);
  }
}

StopSignals::~StopSignals() {
  for (int k = 0; k < 2; ++k) sigaction(kSignals[k], &g_previous[k], nullptr);
}

int StopSignals::received() {
  return static_cast<int>(g_signal);
}

const char *StopSignals::name(int signal) {
  return signal == SIGINT ? "SIGINT" : "SIGTERM";
}

}  // namespace fedem
