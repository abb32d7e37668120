// The sample cache can never serve a stale sample: a prepared sample changes only together
// with dem::preparation_version (a part of the cache key). When this test fails after a change
// to the preparation, raise preparation_version and put the new checksum and version here.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "checksum.hpp"
#include "dem/preparation.hpp"

namespace gouge::dem {
namespace {

/// FNV-1a over the bytes of every grain's position and radius and the top wall's height.
std::uint64_t sample_checksum(const System& s) {
  gouge::testing::Checksum h;
  for (const std::vector<double>* a : {&s.grains.x, &s.grains.y, &s.grains.radius}) h.add_all(*a);
  h.add(s.top.y);
  return h.value();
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
