#pragma once
// Helpers shared by the airframe test suites.
#include <cmath>

#include "l1andi/airframe/rcam.hpp"

namespace l1andi::testing {

/// Half a unit of the last printed digit of a table value with `decimals` decimals.
inline double half_unit(int decimals) { return 0.5 * std::pow(10.0, -decimals); }

inline airframe::RcamModel model_with(airframe::MomentTransfer transfer) {
  airframe::RcamOptions options;
  options.transfer = transfer;
  return airframe::RcamModel(options);
}

inline const char* transfer_name(airframe::MomentTransfer t) {
  return t == airframe::MomentTransfer::public_form ? "public" : "consistent";
}

}  // namespace l1andi::testing
