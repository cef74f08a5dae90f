#pragma once
// sin and cos of one angle together, by table and short series: the plant derivative needs the
// sines and cosines of φ, θ and ψ at every Runge-Kutta stage (four times per millisecond of
// flight), and libm's sin/cos cost about 100 instructions each away from zero. This costs about a
// quarter of that, with the accuracy stated below.
//
// Method. For |x| ≤ kSinCosTableRange_rad, let k = round(64 x), a = k/64 and δ = x − a:
//   - 64 x and the rounding are exact, and so is δ (for k ≠ 0, a/2 ≤ |x| ≤ 2a by |δ| ≤ 1/128,
//     so the subtraction is exact by Sterbenz's lemma; for k = 0, δ = x);
//   - sin δ = δ − δ³/3! + δ⁵/5! − δ⁷/7!  and  cos δ − 1 = −δ²/2! + δ⁴/4! − δ⁶/6!, whose first
//     omitted terms are below δ⁹/9! ≤ 2⁻⁶³·2⁻¹⁸ and δ⁸/8! ≤ 2⁻⁵⁶·2⁻¹⁵ (|δ| ≤ 2⁻⁷): far below an
//     ulp;
//   - sin x = S + (S (cos δ − 1) + C sin δ), cos x = C + (C (cos δ − 1) − S sin δ), with the
//     table's S = sin a, C = cos a from libm (glibc: within an ulp, almost always correctly
//     rounded, so within 0.5 ulp(S) here). The bracket is at most 0.008 in magnitude, so its
//     own rounding (a few ε of it) is below 2⁻⁶¹.
// Error bound: 0.5 ulp(S) + 0.5 ulp(result) + 2⁻⁶¹. Where |result| ≥ 0.016, |S| ≤ 2 |result| and
// this is at most 1.5 ulp(result) + 2⁻⁶¹; where it is smaller, |S| < 0.024 and the error is
// below 2⁻⁵⁹ + 2⁻⁶⁰ + 2⁻⁶¹ < 2⁻⁵⁸ absolute (there libm's range reduction is
// relatively better; irrelevant for attitude angles). Stated bound: 2 ulp(result) + 2⁻⁵⁸; the
// test core/sincos_test checks it against long double sinl/cosl at a million angles and at every
// table node and cell edge. Outside the table (|x| > 8 rad) and for NaN/Inf, std::sin and
// std::cos decide; at k = 0 the series alone gives the result (signed zeros as libm).
//
// The result is a pure function of x (no state), so parallel campaigns stay bitwise
// reproducible.
#include <cmath>

#include "l1andi/core/round.hpp"

namespace l1andi {

struct SinCos {
  double sin;
  double cos;
};

/// |x| up to which the table is used, rad (beyond: libm).
inline constexpr double kSinCosTableRange_rad = 8.0;

namespace detail {
inline constexpr int kSinCosStepsPerRad = 64;   // table step 1/64 rad
inline constexpr int kSinCosHalfEntries = 512;  // k ∈ [−512, 512]: |a| ≤ 8 rad
struct SinCosEntry {
  double s, c;
};
/// The table sin(k/64), cos(k/64) for k = −512 … 512, index k + 512 (built once, on first use).
const SinCosEntry* sincos_table();
}  // namespace detail

/// sin x and cos x (x in rad), see the top of this file for the method and the accuracy.
inline SinCos sincos(double x) {
  if (!(std::fabs(x) <= kSinCosTableRange_rad)) return {std::sin(x), std::cos(x)};
  static const detail::SinCosEntry* const table = detail::sincos_table();
  const double k = round_to_integer(x * detail::kSinCosStepsPerRad);
  const double d = x - k * (1.0 / detail::kSinCosStepsPerRad);  // exact
  const double d2 = d * d;
  const double sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0)));
  const double cos_d_m1 = d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0)));
  if (k == 0.0) return {x == 0.0 ? x : sin_d, 1.0 + cos_d_m1};  // x = −0: sin = −0
  const detail::SinCosEntry& e = table[static_cast<int>(k) + detail::kSinCosHalfEntries];
  return {e.s + (e.s * cos_d_m1 + e.c * sin_d), e.c + (e.c * cos_d_m1 - e.s * sin_d)};
}

}  // namespace l1andi
