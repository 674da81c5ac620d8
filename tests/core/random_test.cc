// Rng: the SplitMix64 generator every reproducible draw comes from.
#include "biped/core/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace biped {
namespace {

// The published SplitMix64 test vector (seed 1234567): the same numbers on any platform.
TEST(Rng, MatchesTheReferenceSplitMix64Sequence) {
  Rng r(1234567);
  const uint64_t want[] = {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                           4593380528125082431ULL, 16408922859458223821ULL};
  for (uint64_t w : want) EXPECT_EQ(r.next(), w);
}

TEST(Rng, StreamsDependOnlyOnTheirTriple) {
  Rng a = Rng::stream(1, 2, 3), b = Rng::stream(1, 2, 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(Rng::stream(1, 2, 3).next(), Rng::stream(1, 2, 4).next());
  EXPECT_NE(Rng::stream(1, 2, 3).next(), Rng::stream(1, 3, 3).next());
  EXPECT_NE(Rng::stream(1, 2, 3).next(), Rng::stream(2, 2, 3).next());
}

TEST(Rng, UniformAndNormalHaveTheirMoments) {
  Rng r(7);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    su += u;
    su2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
  EXPECT_NEAR(sn4 / n, 3.0, 0.06);  // the normal's kurtosis
}

TEST(Rng, BelowStaysInRangeAndCoversIt) {
  Rng r(11);
  int count[7] = {};
  for (int i = 0; i < 70000; ++i) {
    const uint32_t k = r.below(7);
    ASSERT_LT(k, 7u);
    ++count[k];
  }
  for (int c : count) EXPECT_NEAR(c, 10000, 500);
}

}  // namespace
}  // namespace biped
