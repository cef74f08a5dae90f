// l1andi::sincos against an independent reference: long double sinl/cosl (x87 extended
// precision, 64-bit significand, so its own error is about 2⁻¹¹ of a double ulp), at a million
// random angles over the table's range and at the table's nodes and cell edges. The bound is the
// header's: 2 ulp of the result plus 2⁻⁵⁸ absolute (derived: 1.5 ulp where |result| ≥ 0.016,
// below 2⁻⁵⁸ absolute where it is smaller).
#include "l1andi/core/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace l1andi {
namespace {

double ulp(double y) {
  const double a = std::fabs(y);
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}

// |got − exact| in units of the bound 2 ulp(exact) + 2⁻⁵⁸ (≤ 1 passes).
double bound_ratio(double got, long double exact) {
  const double e = static_cast<double>(exact);
  const long double err = std::fabs(static_cast<long double>(got) - exact);
  return static_cast<double>(err / (2.0L * ulp(e) + std::ldexp(1.0L, -58)));
}

void expect_accurate(double x) {
  const SinCos sc = sincos(x);
  const long double xl = x;
  EXPECT_LE(bound_ratio(sc.sin, std::sin(xl)), 1.0) << "sin at x = " << x;
  EXPECT_LE(bound_ratio(sc.cos, std::cos(xl)), 1.0) << "cos at x = " << x;
}

TEST(SinCos, WithinTheDerivedBoundAtAMillionRandomAngles) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> wide(-kSinCosTableRange_rad, kSinCosTableRange_rad);
  std::uniform_real_distribution<double> attitude(-0.5, 0.5);
  double worst = 0.0;
  for (int i = 0; i < 500000; ++i) {
    for (double x : {wide(rng), attitude(rng)}) {
      const SinCos sc = sincos(x);
      const long double xl = x;
      worst =
          std::max({worst, bound_ratio(sc.sin, std::sin(xl)), bound_ratio(sc.cos, std::cos(xl))});
    }
  }
  EXPECT_LE(worst, 1.0);
}

TEST(SinCos, WithinTheBoundAtTheNodesTheCellEdgesAndTinyAngles) {
  for (int k = -512; k <= 512; ++k) {
    const double a = k / 64.0;
    for (double x :
         {a, std::nextafter(a, 9.0), std::nextafter(a, -9.0), a + 1.0 / 128.0, a - 1.0 / 128.0}) {
      if (std::fabs(x) <= kSinCosTableRange_rad) expect_accurate(x);
    }
  }
  for (double x : {0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e-8, -1e-8, 1.0 / 256.0})
    expect_accurate(x);
  // Signed zero: sin(−0) = −0, as libm.
  EXPECT_TRUE(std::signbit(sincos(-0.0).sin));
  EXPECT_EQ(sincos(0.0).cos, 1.0);
}

TEST(SinCos, OutsideTheTableAndForNonFiniteArgumentsLibmDecides) {
  for (double x : {8.0000001, -9.0, 1e6, -1e300}) {
    EXPECT_EQ(sincos(x).sin, std::sin(x)) << x;
    EXPECT_EQ(sincos(x).cos, std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(sincos(std::numeric_limits<double>::quiet_NaN()).sin));
  EXPECT_TRUE(std::isnan(sincos(std::numeric_limits<double>::infinity()).cos));
}

TEST(SinCos, PythagoreanIdentityHoldsToRounding) {
  // sin² + cos² = 1 within 4 ε (each result within ~1 ulp; the sum of squares adds ≤ 2 ε).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-8.0, 8.0);
  for (int i = 0; i < 10000; ++i) {
    const SinCos sc = sincos(wide(rng));
    EXPECT_NEAR(sc.sin * sc.sin + sc.cos * sc.cos, 1.0, 4 * std::numeric_limits<double>::epsilon());
  }
}

}  // namespace
}  // namespace l1andi
