#pragma once
// SIGTERM and SIGINT as a request to stop cleanly: batch schedulers send SIGTERM some time
// before they kill, and Ctrl-C sends SIGINT. While a StopSignals guard lives, either signal only
// sets a flag; a DEM run checks it every 100 steps, writes a checkpoint at that step and its
// result file, and exits with stopped_exit_status (a sample's preparation checks it every 1000
// steps at most and stops with nothing kept); `--resume` continues it bit for bit. A repeated
// signal is the same request (a sweep forwards the one it got to its runs, which may have had
// it already); SIGKILL still kills. The guard restores the previous handlers when it goes.
#include <csignal>

namespace gouge {

/// The exit status of a run stopped cleanly by a signal (resumable with --resume).
inline constexpr int stopped_exit_status = 3;

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  static bool requested();
  /// The signal that asked (SIGTERM or SIGINT), 0 when none did.
  static int signal_number();
  static const char* signal_name();

 private:
  struct sigaction old_term_ {
  }, old_int_{};
};

}  // namespace gouge
