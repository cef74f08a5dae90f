#pragma once
// Outer loop: integral NDI on x2 = [α, β, φ] (paper (63)-(70), docs/method.md §6).
//
//   ẋ2 = S1 ω + f2,   f2 = (1/(m V_a)) S2 F',   F' = F_aero + F_thrust + m g_b   (63)-(64)
//   S1 = [−tanβ cosα, 1, −tanβ sinα; sinα, 0, −cosα; 1, tanθ sinφ, tanθ cosφ]
//   S2 = [−sinα/cosβ, 0, cosα/cosβ; −cosα sinβ, cosβ, −sinα sinβ; 0, 0, 0]
// With e = x2 − x2_cmd the law
//   ẋ2,des = ẋ2,cmd − 2ξω e − ω² ∫e dt,   ω_cmd = S1⁻¹ (ẋ2,des − f2)          (68)-(70)
// gives ë + 2ξω ė + ω² e = 0 per channel when the inner loop is ideal (ω = ω_cmd).
// det S1 = −(cosα + sinα cosφ tanθ + sinφ tanβ tanθ): near its zeros the inversion is replaced
// by a truncated-SVD solve and reported (`guarded`), never NaN. The rate command is limited to
// ±rate_limit_rad_s per axis. The integral is Euler-integrated at the controller sample time.
// Non-finite inputs (S1 or ẋ2,des − f2) never reach the SVD: the command is then NaN (the
// non-finite marker the simulator ends as `diverged`).

#include <Eigen/Core>

namespace l1andi::control {

Eigen::Matrix3d outer_S1(double alpha, double beta, double phi, double theta);
Eigen::Matrix3d outer_S2(double alpha, double beta);

struct OuterLoopParams {
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d(1.5, 1.5, 1.5);  ///< ω of (α, β, φ)
  Eigen::Vector3d zeta = Eigen::Vector3d(0.8, 0.8, 0.8);         ///< ξ
  Eigen::Vector3d rate_limit_rad_s = Eigen::Vector3d::Constant(0.5);
  /// Throws l1andi::Error naming the parameter ("omega_rad_s", "zeta", "rate_limit_rad_s").
  void validate() const;
};

struct OuterLoopInput {
  Eigen::Vector3d x2 = Eigen::Vector3d::Zero();          ///< [α, β, φ], rad
  Eigen::Vector3d x2_cmd = Eigen::Vector3d::Zero();      ///< commands, rad
  Eigen::Vector3d x2_cmd_dot = Eigen::Vector3d::Zero();  ///< their rates, rad/s
  double theta_rad = 0.0;                                ///< pitch angle (enters S1)
  Eigen::Vector3d f2 = Eigen::Vector3d::Zero();          ///< (1/(m V_a)) S2 F', rad/s
};

struct OuterLoopSignals {
  Eigen::Vector3d error = Eigen::Vector3d::Zero(), integral = Eigen::Vector3d::Zero();
  Eigen::Vector3d x2_dot_des = Eigen::Vector3d::Zero(), omega_cmd = Eigen::Vector3d::Zero();
  double det_S1 = 0.0;
  bool guarded = false;    ///< S1 near-singular: truncated solve
  bool saturated = false;  ///< the rate command hit its limit
};

class OuterLoop {
 public:
  explicit OuterLoop(OuterLoopParams params);
  /// One sample: returns ω_cmd (rad/s). dt > 0.
  Eigen::Vector3d update(const OuterLoopInput& in, double dt);
  const OuterLoopSignals& signals() const { return signals_; }
  void reset() { signals_ = OuterLoopSignals{}; }
  /// The integral state ∫e dt (rad·s), for the linearisation of the closed loop.
  void set_integral(const Eigen::Vector3d& integral) { signals_.integral = integral; }

 private:
  OuterLoopParams p_;
  OuterLoopSignals signals_;
};

}  // namespace l1andi::control
