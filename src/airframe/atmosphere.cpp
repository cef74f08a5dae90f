// International Standard Atmosphere, troposphere (ISO 2533 / ICAO Doc 7488), geopotential
// altitude h in m:
//   T = T0 − L h,   p = p0 (T/T0)^{g0/(R L)},   ρ = p/(R T),   a = √(γ R T).
// The pressure law is the integral of the hydrostatic equation dp/dh = −ρ g0 with the linear
// temperature profile, so p and ρ satisfy it exactly (the test checks this by differences).
#include "l1andi/airframe/atmosphere.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "l1andi/core/types.hpp"

namespace l1andi::airframe {
namespace {

// ISA constants (ISO 2533), each exact by definition.
constexpr double kSeaLevelTemperature_K = 288.15;
constexpr double kSeaLevelPressure_Pa = 101325.0;
constexpr double kLapseRate_K_m = 0.0065;
constexpr double kGasConstant_J_kgK = 287.05287;  // specific gas constant of dry air
constexpr double kHeatCapacityRatio = 1.4;
// Exponent of the pressure law, g0/(R L) = 5.25588 (dimensionless).
constexpr double kPressureExponent = kStandardGravity / (kGasConstant_J_kgK * kLapseRate_K_m);

}  // namespace

AirData isa_troposphere(double altitude_m) {
  // NaN fails both comparisons, so test "inside" and reject everything else (NaN, ±Inf included).
  if (!(altitude_m >= kIsaMinAltitude_m && altitude_m <= kIsaMaxAltitude_m)) {
    std::ostringstream os;
    os << std::setprecision(15) << "altitude_m = " << altitude_m
       << " m is outside the ISA troposphere range [" << kIsaMinAltitude_m << ", "
       << kIsaMaxAltitude_m << "] m" << (std::isfinite(altitude_m) ? "" : " (not finite)");
    throw Error("altitude_m", os.str());
  }
  // Memoised per thread on the exact altitude (a pure function): the controller's nominal model
  // and the first Runge-Kutta stage of a sample ask for the same altitude.
  struct Memo {
    AirData air;
    bool valid = false;
  };
  thread_local Memo memo;
  if (memo.valid && memo.air.altitude_m == altitude_m) return memo.air;
  memo.valid = false;
  AirData& air = memo.air;
  air.altitude_m = altitude_m;
  air.temperature_K = kSeaLevelTemperature_K - kLapseRate_K_m * altitude_m;
  // θ^n as exp(n ln θ): the same value as std::pow to within about 1 ulp here (ln θ ∈ [−0.29,
  // 0.02] is small, so n ln θ carries no amplified rounding), at a third of pow's cost (the
  // plant derivative evaluates it at every Runge-Kutta stage). θ = 1 gives exactly p0.
  const double theta = air.temperature_K / kSeaLevelTemperature_K;
  air.pressure_Pa = kSeaLevelPressure_Pa * std::exp(kPressureExponent * std::log(theta));
  air.density_kg_m3 = air.pressure_Pa / (kGasConstant_J_kgK * air.temperature_K);
  air.speed_of_sound_m_s = std::sqrt(kHeatCapacityRatio * kGasConstant_J_kgK * air.temperature_K);
  memo.valid = true;
  return air;
}

}  // namespace l1andi::airframe
