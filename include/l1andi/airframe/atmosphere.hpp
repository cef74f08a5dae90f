#pragma once
// International Standard Atmosphere, troposphere only (0 … 11 000 m geopotential altitude;
// ISO 2533 / ICAO Doc 7488):
//   T = T0 − L h,  p = p0 (T/T0)^{g0/(R L)},  ρ = p/(R T),  a = √(γ R T)
// with T0 = 288.15 K, p0 = 101 325 Pa, L = 0.0065 K/m, g0 = 9.80665 m/s², R = 287.05287 J/(kg K),
// γ = 1.4. Altitudes from −500 m (below sea level airfields) to 11 000 m are accepted.

namespace l1andi::airframe {

struct AirData {
  double altitude_m = 0.0;
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double density_kg_m3 = 0.0;
  double speed_of_sound_m_s = 0.0;
};

inline constexpr double kIsaMinAltitude_m = -500.0;
inline constexpr double kIsaMaxAltitude_m = 11000.0;

/// Throws l1andi::Error("altitude_m", …) outside [−500, 11 000] m or for a non-finite altitude.
AirData isa_troposphere(double altitude_m);

}  // namespace l1andi::airframe
