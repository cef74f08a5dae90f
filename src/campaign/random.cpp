#include "l1andi/campaign/random.hpp"

#include <Random123/philox.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "l1andi/core/sincos.hpp"

namespace l1andi::campaign {
namespace {

r123::Philox4x32::ctr_type block(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                                 std::uint32_t index) {
  const r123::Philox4x32::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const r123::Philox4x32::ctr_type ctr = {
      {index, purpose, static_cast<std::uint32_t>(run), static_cast<std::uint32_t>(run >> 32)}};
  return r123::Philox4x32()(ctr, key);
}

double to_unit(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t bits = ((static_cast<std::uint64_t>(hi) << 32) | lo) >> 11;
  return static_cast<double>(bits) * 0x1.0p-53;
}

}  // namespace

double uniform_at(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                  std::uint32_t index) {
  const auto r = block(seed, run, purpose, index);
  return to_unit(r[0], r[1]);
}

double normal_at(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                 std::uint32_t index) {
  const auto r = block(seed, run, purpose, index);
  const double u1 = to_unit(r[0], r[1]), u2 = to_unit(r[2], r[3]);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * sincos(2.0 * std::numbers::pi * u2).cos;
}

std::array<double, 2> normal_pair_at(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                                     std::uint32_t index) {
  const auto r = block(seed, run, purpose, index);
  const double u1 = to_unit(r[0], r[1]), u2 = to_unit(r[2], r[3]);
  const double radius = std::sqrt(-2.0 * std::log(1.0 - u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  // The angle is in [0, 2π): core/sincos.hpp's table (within 2 ulp + 2⁻⁵⁸ of exact).
  const SinCos sc = sincos(angle);
  return {radius * sc.cos, radius * sc.sin};
}

namespace detail {
namespace {

double f(double x) { return std::exp(-0.5 * x * x); }

// The layer edges for a base edge r (x[0], x[1] = r, …, x[255]); returns the height the 256th
// layer's top would need, f(x[255]) + v/x[255], which is 1 for the right r, or +∞ when the layers
// reach the top before the 256th (r too small).
double build_layers(double r, ZigguratTable& t) {
  // v = area of the base strip = r f(r) + ∫_r^∞ f = r f(r) + √(π/2) erfc(r/√2).
  t.r = r;
  t.v = r * f(r) + std::sqrt(0.5 * std::numbers::pi) * std::erfc(r / std::numbers::sqrt2);
  t.x[0] = t.v / f(r);
  t.x[1] = r;
  t.fx[0] = 0.0;  // unused (the base strip's test is x < r, then the tail)
  t.fx[1] = f(r);
  for (int k = 1; k < 255; ++k) {
    const double next = t.fx[k] + t.v / t.x[k];
    if (!(next < 1.0)) return std::numeric_limits<double>::infinity();
    t.fx[k + 1] = next;
    t.x[k + 1] = std::sqrt(-2.0 * std::log(next));
  }
  t.x[256] = 0.0;
  t.fx[256] = 1.0;
  return t.fx[255] + t.v / t.x[255];
}

ZigguratTable make_table() {
  // The top of the 256th layer decreases with r: bisect r ∈ [3, 4] to 1 (60 halvings reach the
  // double resolution of r; r ≈ 3.6541528853610088, v ≈ 4.9286732339746e-3).
  ZigguratTable t;
  double lo = 3.0, hi = 4.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (build_layers(mid, t) > 1.0 ? lo : hi) = mid;
  }
  build_layers(hi, t);
  return t;
}

}  // namespace

const ZigguratTable& ziggurat_table() {
  static const ZigguratTable table = make_table();
  return table;
}

}  // namespace detail

namespace {

// A ziggurat word: bits 0-7 the layer i, bit 8 the sign, bits 9-31 the uniform U ∈ [0, 1) of the
// abscissa x = U x[i]; `inside` when x is in the layer's inner rectangle (x < x[i + 1]), where the
// layer lies wholly under f, so ±x is accepted at once.
struct Word {
  int layer;
  double x;
  bool negative, inside;
};
inline Word read_word(std::uint32_t w, const detail::ZigguratTable& t) {
  const int i = static_cast<int>(w & 0xFFu);
  const double x = static_cast<double>(w >> 9) * 0x1.0p-23 * t.x[i];
  return {i, x, (w & 0x100u) != 0, x < t.x[i + 1]};
}

// The rare path of word j (≈ 1 % of words): its x fell outside its layer's inner rectangle.
// Every further block comes from word j's own counter space (attempt a = 1, 2, …); the textbook
// steps: in the base strip the tail beyond r (Marsaglia 1964: x = −ln u₁ / r, y = −ln u₂,
// accepted when 2y > x²), in a layer the wedge test y < f(x) with y uniform in the layer's
// height. After a rejection a new word comes from a fresh block (independent of the rejected
// test's bits) and starts again with the inner-rectangle test.
double ziggurat_slow(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                     std::uint32_t index, int j, std::uint32_t w) {
  const detail::ZigguratTable& t = detail::ziggurat_table();
  constexpr std::uint32_t kMaxAttempts = 16383;  // (2¹⁶ − 1)/4; P(reaching it) < 0.02^8000
  std::uint32_t a = 0;
  const auto next_block = [&] {
    if (++a > kMaxAttempts) throw std::runtime_error("ziggurat: no acceptance in 16383 blocks");
    const std::uint32_t space =
        purpose + ((1u + static_cast<std::uint32_t>(j) + 4u * (a - 1u)) << 16);
    return block(seed, run, space, index);
  };
  Word word = read_word(w, t);
  for (;;) {
    const int i = word.layer;
    const double x = word.x, sign = word.negative ? -1.0 : 1.0;
    const auto b = next_block();
    if (i == 0) {
      const double xt = -std::log(1.0 - to_unit(b[0], b[1])) / t.r;
      const double yt = -std::log(1.0 - to_unit(b[2], b[3]));
      if (2.0 * yt > xt * xt) return sign * (t.r + xt);
    } else {
      const double y = t.fx[i] + to_unit(b[0], b[1]) * (t.fx[i + 1] - t.fx[i]);
      if (y < detail::f(x)) return sign * x;
    }
    word = read_word(next_block()[0], t);
    if (word.inside) return word.negative ? -word.x : word.x;
  }
}

}  // namespace

std::array<double, 4> normal_quad_at(std::uint64_t seed, std::uint64_t run, std::uint32_t purpose,
                                     std::uint32_t index) {
  if (purpose >= (1u << 16)) throw std::invalid_argument("normal_quad_at: purpose >= 2^16");
  const detail::ZigguratTable& t = detail::ziggurat_table();
  const auto b = block(seed, run, purpose, index);
  std::array<double, 4> z{};
  for (int j = 0; j < 4; ++j) {
    const std::uint32_t w = b[static_cast<std::size_t>(j)];
    const Word word = read_word(w, t);
    z[static_cast<std::size_t>(j)] = word.inside ? (word.negative ? -word.x : word.x)  // ≈ 99 %
                                                 : ziggurat_slow(seed, run, purpose, index, j, w);
  }
  return z;
}

}  // namespace l1andi::campaign
