#pragma once
// Internal to the job module: how the judged claims and assumption checks write the numbers of
// their one-line evidence texts (3 significant digits: the texts are read, the exact values are in
// the JSON next to them).

#include <numbers>
#include <sstream>
#include <string>

namespace l1andi::job::detail {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

inline std::string evidence_number(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

}  // namespace l1andi::job::detail
