#include "l1andi/campaign/random.hpp"

#include <Random123/philox.h>

#include <cmath>
#include <numbers>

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

}  // namespace l1andi::campaign
