#include "coupling/cli/progress.hpp"

#include <cstdio>

namespace gouge {

void Progress::update(double fraction, const std::string& detail) {
  if (quiet_) return;
  const auto now = clock::now();
  if (start_fraction_ < 0) {
    start_fraction_ = fraction;
    start_ = now;
  }
  if (printed_ && now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = fraction - start_fraction_;
  char eta[32] = "--:--:--";
  if (done > 1e-6 && fraction < 1.0) {
    const long s = static_cast<long>(elapsed * (1.0 - fraction) / done);
    std::snprintf(eta, sizeof eta, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  }
  std::fprintf(stderr, "\r[%s] %5.1f%%  %s  ETA %s   ", label_.c_str(), 100.0 * fraction, detail.c_str(), eta);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (!quiet_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace gouge
