// l1andi::table_atan2 against an independent reference: long double atan2l (x87 extended
// precision: its own error is about 2⁻¹¹ of a double ulp), at random points over the table's
// cone |y| ≤ 8 x, at the table's nodes and cell edges (where the series' argument is largest),
// and in the fallback region. The bound is the header's: 3.5 ulp of the result plus 2⁻⁵⁹.
#include "l1andi/core/atan2.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace l1andi {
namespace {

double ulp(double y) {
  const double a = std::fabs(y);
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}

// |table_atan2(y, x) − atan2l(y, x)| in units of 3.5 ulp + 2⁻⁵⁹ (≤ 1 passes).
double bound_ratio(double y, double x) {
  const long double exact = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
  const long double err = std::fabs(static_cast<long double>(table_atan2(y, x)) - exact);
  return static_cast<double>(err /
                             (3.5L * ulp(static_cast<double>(exact)) + std::ldexp(1.0L, -59)));
}

TEST(TableAtan2, WithinTheDerivedBoundAtAMillionRandomPoints) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> ratio(-kAtan2TableRange, kAtan2TableRange);
  std::uniform_real_distribution<double> small(-0.3, 0.3);  // angles of attack of flight
  std::uniform_real_distribution<double> speed(1.0, 300.0);
  double worst = 0.0;
  for (int i = 0; i < 500000; ++i) {
    const double x = speed(rng);
    worst = std::max({worst, bound_ratio(ratio(rng) * x, x), bound_ratio(small(rng) * x, x)});
  }
  EXPECT_LE(worst, 1.0);
}

TEST(TableAtan2, WithinTheBoundAtTheNodesTheCellEdgesAndTinyRatios) {
  for (int k = -512; k <= 512; ++k) {
    const double t = k / 64.0;
    for (double y :
         {t, std::nextafter(t, 9.0), std::nextafter(t, -9.0), t + 1.0 / 128.0, t - 1.0 / 128.0}) {
      EXPECT_LE(bound_ratio(y, 1.0), 1.0) << "y = " << y;
      EXPECT_LE(bound_ratio(3.0 * y, 3.0), 1.0) << "y = " << 3.0 * y;
    }
  }
  for (double y : {1e-300, -1e-300, 5e-324, 1e-8, -1e-8}) EXPECT_LE(bound_ratio(y, 1.0), 1.0) << y;
  // Signed zeros as libm: atan2(±0, x > 0) = ±0.
  EXPECT_TRUE(std::signbit(table_atan2(-0.0, 2.0)));
  EXPECT_FALSE(std::signbit(table_atan2(0.0, 2.0)));
}

TEST(TableAtan2, OutsideTheConeAndForNonFiniteArgumentsLibmDecides) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto [y, x] : {std::pair{1.0, -1.0},
                      {1.0, 0.0},
                      {-0.0, -0.0},
                      {9.0, 1.0},
                      {-8.5, 1.0},
                      {1.0, inf},
                      {inf, 1.0},
                      {-inf, -inf},
                      {inf, inf},  // t = ∞/∞ = NaN: once a NaN table index (a crash)
                      {-inf, inf}}) {
    EXPECT_EQ(table_atan2(y, x), std::atan2(y, x)) << y << ", " << x;
  }
  EXPECT_TRUE(std::isnan(table_atan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(table_atan2(1.0, nan)));
}

}  // namespace
}  // namespace l1andi
