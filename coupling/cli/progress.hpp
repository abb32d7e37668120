#pragma once
// Progress with ETA on stderr, at most once a second.
#include <chrono>
#include <string>

namespace gouge {

class Progress {
 public:
  Progress(std::string label, bool quiet) : label_(std::move(label)), quiet_(quiet), start_(clock::now()) {}
  /// fraction in [0, 1]; detail is printed after the percentage.
  void update(double fraction, const std::string& detail);
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  std::string label_;
  bool quiet_;
  clock::time_point start_, last_{};
  double start_fraction_ = -1.0;
  bool printed_ = false;
};

}  // namespace gouge
