// The table of core/sincos.hpp: sin(k/64) and cos(k/64) for k = −512 … 512 from libm.
#include "l1andi/core/sincos.hpp"

#include <array>

namespace l1andi::detail {

const SinCosEntry* sincos_table() {
  static const std::array<SinCosEntry, 2 * kSinCosHalfEntries + 1> table = [] {
    std::array<SinCosEntry, 2 * kSinCosHalfEntries + 1> t{};
    for (int k = -kSinCosHalfEntries; k <= kSinCosHalfEntries; ++k) {
      const double a = static_cast<double>(k) / kSinCosStepsPerRad;  // exact
      t[static_cast<std::size_t>(k + kSinCosHalfEntries)] = {std::sin(a), std::cos(a)};
    }
    return t;
  }();
  return table.data();
}

}  // namespace l1andi::detail
