// The sample cache can never serve a stale sample: a prepared sample changes only together
// with dem::preparation_version (a part of the cache key). When this test fails after a change
// to the preparation, raise preparation_version and put the new checksum and version here.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "dem/preparation.hpp"

namespace gouge::dem {
namespace {

/// FNV-1a over the bytes of every grain's position and radius and the top wall's height.
std::uint64_t sample_checksum(const System& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto add = [&](double v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ULL;
  };
  for (const std::vector<double>* a : {&s.grains.x, &s.grains.y, &s.grains.radius})
    for (double v : *a) add(v);
  add(s.top.y);
  return h;
}

TEST(PreparationVersion, ASmallSampleChangesOnlyWithTheVersion) {
  SampleSpec spec;
  spec.layer = {12.0, 10.0};
  spec.seed = 3;
  const System s = prepare_sample(spec);
  const std::uint64_t checksum = sample_checksum(s);
  // Recorded with preparation_version 3 (the slow pre-shear to I = 1e-3 added).
  EXPECT_EQ(preparation_version, 3u) << "the version moved: record this sample's checksum " << std::hex << checksum;
  EXPECT_EQ(checksum, 0x0244ebee15df9729ULL)
      << "the prepared sample changed without a new preparation_version: raise it (the "
         "sample cache would otherwise serve stale samples) and record "
      << std::hex << checksum;
}

}  // namespace
}  // namespace gouge::dem
