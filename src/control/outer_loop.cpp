#include "l1andi/control/outer_loop.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "l1andi/core/error.hpp"

namespace l1andi::control {

Eigen::Matrix3d outer_S1(double a, double b, double phi, double theta) {
  Eigen::Matrix3d S;
  S << -std::tan(b) * std::cos(a), 1.0, -std::tan(b) * std::sin(a),  //
      std::sin(a), 0.0, -std::cos(a),                                //
      1.0, std::tan(theta) * std::sin(phi), std::tan(theta) * std::cos(phi);
  return S;
}

Eigen::Matrix3d outer_S2(double a, double b) {
  Eigen::Matrix3d S;
  S << -std::sin(a) / std::cos(b), 0.0, std::cos(a) / std::cos(b),          //
      -std::cos(a) * std::sin(b), std::cos(b), -std::sin(a) * std::sin(b),  //
      0.0, 0.0, 0.0;
  return S;
}

void OuterLoopParams::validate() const {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(omega_rad_s(k)) && omega_rad_s(k) > 0.0)) {
      throw Error("omega_rad_s", "outer-loop frequencies must be finite and > 0");
    }
    if (!(std::isfinite(zeta(k)) && zeta(k) > 0.0))
      throw Error("zeta", "damping ratios must be > 0");
    if (!(rate_limit_rad_s(k) > 0.0)) throw Error("rate_limit_rad_s", "rate limits must be > 0");
  }
}

OuterLoop::OuterLoop(OuterLoopParams params) : p_(std::move(params)) { p_.validate(); }

Eigen::Vector3d OuterLoop::update(const OuterLoopInput& in, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("dt", "controller sample time must be > 0");
  OuterLoopSignals& s = signals_;
  s.error = in.x2 - in.x2_cmd;
  const Eigen::Array3d w = p_.omega_rad_s.array(), z = p_.zeta.array();
  s.x2_dot_des =
      (in.x2_cmd_dot.array() - 2.0 * z * w * s.error.array() - w * w * s.integral.array()).matrix();
  const double a = in.x2(0), b = in.x2(1), phi = in.x2(2);
  const Eigen::Matrix3d S1 = outer_S1(a, b, phi, in.theta_rad);
  s.det_S1 = -(std::cos(a) + std::sin(a) * std::cos(phi) * std::tan(in.theta_rad) +
               std::sin(phi) * std::tan(b) * std::tan(in.theta_rad));
  const Eigen::Vector3d rhs = s.x2_dot_des - in.f2;
  if (!(std::isfinite(S1.norm()) && rhs.allFinite())) {
    // A non-finite input never reaches the SVD (as control::guarded_solve): the command is NaN,
    // the marker the simulator ends as `diverged`; the integral is left as it was.
    s.guarded = true;
    s.saturated = false;
    s.omega_cmd = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    return s.omega_cmd;
  }
  // Dynamic-size SVD: GCC 12 reports a false -Wmaybe-uninitialized on the fixed-size one.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(S1),
                                        Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector3d sv = svd.singularValues();
  s.guarded = !(sv(2) > 1e-3 * sv(0));
  if (s.guarded) svd.setThreshold(1e-3);
  Eigen::Vector3d cmd = svd.solve(rhs);
  const Eigen::Vector3d limited = cmd.cwiseMax(-p_.rate_limit_rad_s).cwiseMin(p_.rate_limit_rad_s);
  s.saturated = (limited - cmd).cwiseAbs().maxCoeff() > 0.0;
  s.omega_cmd = limited;
  // Integral of the error (68), frozen while the command saturates (anti-windup).
  if (!s.saturated) s.integral += dt * s.error;
  return s.omega_cmd;
}

}  // namespace l1andi::control
