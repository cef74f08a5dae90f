#pragma once
// Small fixed-size types shared by the physics modules.
#include <Eigen/Core>

namespace l1andi {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Standard gravity of the ISA, m/s² (exact by definition). Airframe models may use their own g
/// (RCAM uses 9.81 m/s²) for the gravity force; the atmosphere always uses this one.
inline constexpr double kStandardGravity = 9.80665;

/// Cross-product matrix [a]× with [a]× b = a × b.
inline Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}
}  // namespace l1andi
