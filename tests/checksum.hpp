#pragma once
// FNV-1a over the bytes of doubles: the checksums that pin a sample or a trajectory bit for bit.
#include <cstdint>
#include <cstring>

namespace gouge::testing {

class Checksum {
 public:
  void add(double v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) hash_ = (hash_ ^ b) * 1099511628211ULL;
  }
  template <class Range>
  void add_all(const Range& values) {
    for (double v : values) add(v);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 1469598103934665603ULL;
};

}  // namespace gouge::testing
