// International Standard Atmosphere, troposphere (ISO 2533 / ICAO Doc 7488), geopotential
// altitude h in m:
//   T = T0 − L h,   p = p0 (T/T0)^{g0/(R L)},   ρ = p/(R T),   a = √(γ R T).
// The pressure law is the integral of the hydrostatic equation dp/dh = −ρ g0 with the linear
// temperature profile, so p and ρ satisfy it exactly (the test checks this by differences).
#include "l1andi/airframe/atmosphere.hpp"

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "l1andi/core/round.hpp"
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

// ── Pressure by table and series ───────────────────────────────────────────────────────────
// p(h) = p0 (T/T0)^n costs an exp and a log (about 150 instructions), and the plant derivative
// needs it at every Runge-Kutta stage. Instead, with the grid h_k = 64 k m (k = −8 … 172 covers
// [−500, 11 000] m), the nearest node h_k and Δh = h − h_k (exact: |Δh| ≤ 32 m, Sterbenz):
//   p(h) = p(h_k) (T/T_k)^n = p(h_k) (1 − x)^n,   x = L Δh / T_k,   |x| ≤ 0.0065·32/216.6 < 9.7e-4,
// and (1 − x)^n = Σ_j C(n, j) (−x)^j. The first omitted term, j = 7, is below
// |C(n, 7)| x⁷ < 1e-3 · 8e-22 (n = 5.256): far below an ulp, so six terms give the series to
// rounding. The node values p(h_k) come from long double powl (within an ulp of the exact
// value once rounded), so p(h) is within about 1.5 ulp of p0 (T/T0)^n of the exact T, closer
// than exp(n ln θ) of the rounded T was (test: airframe/atmosphere_test against long double).
// A pure function of h: campaigns stay bitwise reproducible.
constexpr double kNodeSpacing_m = 64.0;
constexpr int kFirstNode = -8, kLastNode = 172;  // h_k ∈ [−512, 11 008] m
// Every altitude of the range rounds to a node of the table:
static_assert((kFirstNode - 0.5) * kNodeSpacing_m <= kIsaMinAltitude_m);
static_assert((kLastNode + 0.5) * kNodeSpacing_m >= kIsaMaxAltitude_m);

// (−1)^j C(n, j) for j = 1 … 6.
constexpr std::array<double, 6> binomial_series(double n) {
  std::array<double, 6> c{};
  double term = 1.0;
  for (int j = 1; j <= 6; ++j) {
    term *= -(n - (j - 1)) / j;
    c[static_cast<std::size_t>(j - 1)] = term;
  }
  return c;
}
constexpr std::array<double, 6> kSeries = binomial_series(kPressureExponent);

struct PressureNode {
  double temperature_K;  // T_k
  double pressure_Pa;    // p(h_k)
};
const std::array<PressureNode, kLastNode - kFirstNode + 1>& pressure_nodes() {
  static const auto nodes = [] {
    std::array<PressureNode, kLastNode - kFirstNode + 1> t{};
    for (int k = kFirstNode; k <= kLastNode; ++k) {
      const long double h = k * static_cast<long double>(kNodeSpacing_m);
      const long double T = static_cast<long double>(kSeaLevelTemperature_K) -
                            static_cast<long double>(kLapseRate_K_m) * h;
      const long double p =
          kSeaLevelPressure_Pa * std::pow(T / static_cast<long double>(kSeaLevelTemperature_K),
                                          static_cast<long double>(kPressureExponent));
      t[static_cast<std::size_t>(k - kFirstNode)] = {static_cast<double>(T),
                                                     static_cast<double>(p)};
    }
    return t;
  }();
  return nodes;
}

double pressure_Pa(double altitude_m) {
  const double k = round_to_integer(altitude_m * (1.0 / kNodeSpacing_m));
  const double dh = altitude_m - k * kNodeSpacing_m;  // exact
  const PressureNode& node =
      pressure_nodes()[static_cast<std::size_t>(static_cast<int>(k) - kFirstNode)];
  const double x = kLapseRate_K_m * dh / node.temperature_K;
  const double tail =
      x *
      (kSeries[0] +
       x * (kSeries[1] + x * (kSeries[2] + x * (kSeries[3] + x * (kSeries[4] + x * kSeries[5])))));
  return node.pressure_Pa + node.pressure_Pa * tail;  // p(h_k) (1 + tail); x = 0 gives p(h_k)
}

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
  air.pressure_Pa = pressure_Pa(altitude_m);
  air.density_kg_m3 = air.pressure_Pa / (kGasConstant_J_kgK * air.temperature_K);
  air.speed_of_sound_m_s = std::sqrt(kHeatCapacityRatio * kGasConstant_J_kgK * air.temperature_K);
  memo.valid = true;
  return air;
}

}  // namespace l1andi::airframe
