// round_to_integer against std::nearbyint (default rounding mode: to nearest, ties to even).
#include "l1andi/core/round.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace l1andi {
namespace {

TEST(RoundToInteger, EqualsNearbyintIncludingTies) {
  // (Equal as numbers: for −0.5 < x < 0 the result is +0 where nearbyint gives −0; the callers
  // use it as a table index and compare it with 0 only.)
  for (double x : {0.0, 0.25, 0.5, 1.5, 2.5, -0.5, -1.5, -2.5, 511.5, -511.5, 0.49999999999999994,
                   1e15 + 0.5, -1e15 - 0.5, 0x1.0p51, -0x1.0p51}) {
    EXPECT_EQ(round_to_integer(x), std::nearbyint(x)) << x;
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-600.0, 600.0);
  for (int i = 0; i < 100000; ++i) {
    const double x = d(rng);
    ASSERT_EQ(round_to_integer(x), std::nearbyint(x)) << x;
  }
}

}  // namespace
}  // namespace l1andi
