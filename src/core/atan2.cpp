// The table of core/atan2.hpp: atan(k/64) for k = 0 … 512 from libm.
#include "l1andi/core/atan2.hpp"

#include <array>

namespace l1andi::detail {

const double* atan_table() {
  static const std::array<double, kAtanEntries + 1> table = [] {
    std::array<double, kAtanEntries + 1> t{};
    for (int k = 0; k <= kAtanEntries; ++k) {
      t[static_cast<std::size_t>(k)] = std::atan(static_cast<double>(k) / kAtanStepsPerUnit);
    }
    return t;
  }();
  return table.data();
}

}  // namespace l1andi::detail
