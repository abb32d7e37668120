#include "coupling/cli/stop_signals.hpp"

#include <cstring>

namespace gouge {

namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void on_stop_signal(int signal) { received = signal; }

}  // namespace

StopSignals::StopSignals() {
  received = 0;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a sweep's wait() returns EINTR and forwards the stop
  sigaction(SIGTERM, &action, &old_term_);
  sigaction(SIGINT, &action, &old_int_);
}

StopSignals::~StopSignals() {
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
}

bool StopSignals::requested() { return received != 0; }
int StopSignals::signal_number() { return received; }
const char* StopSignals::signal_name() {
  return received == SIGTERM ? "SIGTERM" : received == SIGINT ? "SIGINT" : "no signal";
}

}  // namespace gouge
