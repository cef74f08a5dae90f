#pragma once
// atan2(y, x) for x > 0 by table and short series: the angle of attack α = atan2(w, u) is needed
// at every aerodynamic evaluation (five per millisecond of flight), and libm's atan2 costs about
// 130 instructions. This costs about a quarter of that, with the accuracy stated below.
//
// Method. For x > 0 and |y| ≤ kAtan2TableRange x, let t = y/x (rounded: 0.5 ulp), k = round(64 t),
// t_k = k/64 and
//   atan t = atan t_k + atan r,   r = (t − t_k) / (1 + t t_k)
// (the addition formula of atan, exact in real arithmetic). t − t_k is exact (Sterbenz, as
// |t − t_k| ≤ 1/128 and t_k/2 ≤ |t| ≤ 2 t_k for k ≠ 0), t t_k ≥ 0, so |r| ≤ 1/128 and
//   atan r = r − r³/3 + r⁵/5 − r⁷/7 + r⁹/9
// with a first omitted term below |r|¹¹/11 < 2⁻⁸⁰: far below an ulp. The table's atan t_k comes
// from libm (within 0.5 ulp once rounded, glibc). Error, with u = 2⁻⁵³ (so u|z| < ulp(z)):
//   - the quotient t (0.5 ulp(t) ≤ u|t|, which libm's atan2 avoids) moves the result by at most
//     u|t|/(1 + t²) ≤ u|atan t| < 1 ulp(result), as |t|/(1 + t²) ≤ |atan t|;
//   - the node value: 0.5 ulp(atan t_k) ≤ u |atan t_k| ≤ 2u |result| < 2 ulp(result), since
//     |atan t_k| ≤ 2 |result| for k ≠ 0 (|t − t_k| ≤ 1/128);
//   - r's rounding (about 2 ε |r| < 2⁻⁵⁹) and the final rounding (0.5 ulp).
// Bound: 3.5 ulp(result) + 2⁻⁵⁹ (measured: 2.08 ulp at ten million points; libm's atan2: 0.52
// ulp); core/atan2_test checks it against long double atan2l.
// At k = 0 the series alone gives atan t; atan2(±0, x) = ±0 as libm. Elsewhere (x ≤ 0, |y| > 8 x,
// NaN, x = ∞) std::atan2 decides. A pure function of (y, x), so campaigns stay bitwise
// reproducible.
#include <cmath>

#include "l1andi/core/round.hpp"

namespace l1andi {

/// |y/x| up to which the table is used (beyond: libm).
inline constexpr double kAtan2TableRange = 8.0;

namespace detail {
inline constexpr int kAtanStepsPerUnit = 64;  // table step 1/64 in t = y/x
inline constexpr int kAtanEntries = 512;      // k = 0 … 512 (atan is odd: −k by symmetry)
/// atan(k/64) for k = 0 … 512 (built once, on first use).
const double* atan_table();
}  // namespace detail

/// atan2(y, x) in rad, see the top of this file for the method and the accuracy (named so that
/// it never hides std::atan2 by accident).
inline double table_atan2(double y, double x) {
  // x = +∞ with y = ±∞ would give t = NaN and a NaN table index: libm decides for infinite x.
  if (!(x > 0.0 && x < HUGE_VAL && std::fabs(y) <= kAtan2TableRange * x)) return std::atan2(y, x);
  if (y == 0.0) return y;  // atan2(±0, x > 0) = ±0
  static const double* const table = detail::atan_table();
  const double t = y / x;
  const double k = round_to_integer(t * detail::kAtanStepsPerUnit);
  const double tk = k * (1.0 / detail::kAtanStepsPerUnit);
  const double r = k == 0.0 ? t : (t - tk) / (1.0 + t * tk);
  const double r2 = r * r;
  const double atan_r =
      r + r * r2 * (-1.0 / 3.0 + r2 * (1.0 / 5.0 + r2 * (-1.0 / 7.0 + r2 * (1.0 / 9.0))));
  if (k == 0.0) return atan_r;
  const int i = static_cast<int>(k);
  return (i > 0 ? table[i] : -table[-i]) + atan_r;
}

}  // namespace l1andi
