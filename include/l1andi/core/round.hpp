#pragma once
// Rounding to the nearest integer without a library call: std::nearbyint is a call into libm on
// x86-64 without SSE4.1 (no roundsd), and the table lookups of core/sincos.hpp, core/atan2.hpp
// and the ISA pressure need one per evaluation.

namespace l1andi {

/// x rounded to the nearest integer, ties to even, for |x| ≤ 2⁵¹ (equal to std::nearbyint in
/// the default rounding mode there, except that −0.5 < x < 0 gives +0, not −0). Adding 1.5·2⁵²
/// pushes the fraction bits out of the significand (the sum is rounded to an integer, ties to
/// even), and subtracting it again is exact. Needs IEEE arithmetic without reassociation: the
/// project never builds with -ffast-math (core/round_test checks the equality, ties included).
inline double round_to_integer(double x) {
  constexpr double kShift = 0x1.8p52;
  return (x + kShift) - kShift;
}

}  // namespace l1andi
