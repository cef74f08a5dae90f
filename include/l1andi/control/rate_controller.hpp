#pragma once
// Rate controllers of the paper and its baselines behind one interface (docs/method.md §2-3).
//
// Plant seen by the rate loop (paper (6)-(10)): ẋ = f(x) + G(x)(λ u + θ‖x‖∞ + σ), x = ω = [p, q, r]
// (rad/s), u = [δa, δe, δr] (rad), λ diagonal in [λmin, 1].
//
//   controller | baseline                               | adaptive part
//   NDI        | u = G⁻¹(v_des − f), λ̂ = I  (8)          | none
//   L1-ANDI    | u_NDI = (Gλ̂)⁻¹(v_des − f)  (12)         | predictor + laws + filter: u_L1
//   ANDI       | u_NDI as L1-ANDI                       | same laws, no filter:
//              |                                        |   u_ad = −λ̂⁻¹(θ̂‖x‖∞ + σ̂)
//   L1         | u_bl = B_p⁻¹((A_m − A_p)x − A_m x_cmd) | L1 with G = B_p
//   MRAC       | u_bl as L1                             | same laws, no filter (u_ad)
// with v_des = A_m(x − x_cmd) (14), A_m = −diag(ω_p, ω_q, ω_r) (72), f and G = G1 the nominal
// model (67) supplied by the caller at the current state (the controller knows nothing of the
// airframe), and for L1/MRAC the linear model (A_p, B_p) at trim plus the trim surfaces u_trim.
//
// Adaptive part (docs/method.md §2; e = x̂ − x, y = Gᵀ P e, A_mᵀP + PA_m = −Q, ∘ elementwise):
//   x̂̇  = A_m x̂ − A_m x_cmd + G(λ̂ u_a + θ̂‖x‖∞ + σ̂)          (17), u_a = u_L1 or u_ad
//   λ̂̇  = Γ Proj(λ̂, −y ∘ u_a),  θ̂̇ = Γ Proj(θ̂, −y‖x‖∞),  σ̂̇ = Γ Proj(σ̂, −y)   (19)
//   u̇_L1 = −K_D(λ̂ u_L1 + θ̂‖x‖∞ + σ̂)                           (15), D(s) = 1/s
// Discretisation at the controller rate: explicit Euler with the sample time dt, in the order
// estimates (from the error at the start of the sample), filter, predictor; the predictor starts
// at the first measurement (x̂(0) = x(0), docs/method.md §1). Forward-Euler adaptation is stable for
// dt < a/(Γ g² p φ²) only, per channel (docs/method.md §2); `adaptation_step_limit` reports it.
// Continuous mode (`initial_state`, `output`, `state_derivative`): the same laws as ODEs for the
// caller to integrate with the plant (the projection is then the smooth (18) without a clamp).
// Non-finite inputs or estimates (a blow-up) never reach a factorisation: the inversion then
// returns NaN, so the command is non-finite — the marker the simulator ends as `diverged`.

#include <Eigen/Core>
#include <string>

#include "l1andi/control/projection.hpp"

namespace l1andi::control {

enum class ControllerKind { ndi, l1andi, andi, l1, mrac };
const char* to_string(ControllerKind k);
/// "ndi", "l1andi", "andi", "l1", "mrac"; throws l1andi::Error("controller", …) otherwise.
ControllerKind controller_kind(const std::string& name);

struct RateControllerParams {
  ControllerKind kind = ControllerKind::l1andi;
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d(5.0, 5.0, 3.0);  ///< ω_p, ω_q, ω_r of A_m (72)
  double K_D = 20.0;                                             ///< filter gain, 1/s
  double Gamma = 400.0;                                          ///< adaptation gain
  Eigen::Matrix3d Q = Eigen::Vector3d(2.0, 5.0, 10.0).asDiagonal();  ///< Lyapunov weight
  Box lambda_box{Eigen::Vector3d::Constant(0.2), Eigen::Vector3d::Constant(1.2), 0.1};
  Box theta_box{Eigen::Vector3d::Constant(-5.0), Eigen::Vector3d::Constant(5.0), 0.1};
  Box sigma_box{Eigen::Vector3d::Constant(-5.0), Eigen::Vector3d::Constant(5.0), 0.1};
  // Linear baseline (L1, MRAC): rate dynamics at trim and the trim surfaces.
  Eigen::Matrix3d A_p = Eigen::Matrix3d::Zero(), B_p = Eigen::Matrix3d::Identity();
  Eigen::Vector3d u_trim_rad = Eigen::Vector3d::Zero();

  /// Throws l1andi::Error naming the parameter (non-positive gains, Q not SPD, boxes not
  /// containing their nominal values λ = 1, θ = σ = 0, a non-finite or singular linear model
  /// A_p, B_p, u_trim for L1/MRAC).
  void validate() const;
};

/// What the controller receives each sample.
struct RateInput {
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();      ///< measured body rates x
  Eigen::Vector3d omega_cmd_rad_s = Eigen::Vector3d::Zero();  ///< x_cmd
  Eigen::Vector3d f1 = Eigen::Vector3d::Zero();               ///< nominal f of (67), rad/s²
  Eigen::Matrix3d G1 = Eigen::Matrix3d::Identity();  ///< nominal G of (67), rad/s² per rad
};

/// Read-only internal signals, for logging and metrics.
struct RateSignals {
  Eigen::Vector3d predictor = Eigen::Vector3d::Zero();  ///< x̂
  Eigen::Vector3d lambda_hat = Eigen::Vector3d::Ones(), theta_hat = Eigen::Vector3d::Zero(),
                  sigma_hat = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_baseline = Eigen::Vector3d::Zero();  ///< u_NDI or u_bl (absolute surfaces)
  Eigen::Vector3d u_adaptive = Eigen::Vector3d::Zero();  ///< u_L1 or u_ad
  Eigen::Vector3d u = Eigen::Vector3d::Zero();           ///< the command sent
  double prediction_error_inf = 0.0;                     ///< ‖x̂ − x‖∞ at this sample
  bool inversion_guarded = false;  ///< Gλ̂ (or B_p) was near-singular: the command was limited
};

/// The controller's dynamic states, in this order: x̂ (3), λ̂ (3), θ̂ (3), σ̂ (3), u_L1 (3).
/// (u_L1 is the filter state; it stays 0 for the unfiltered ANDI/MRAC and for NDI.)
using RateState = Eigen::Matrix<double, 15, 1>;
inline constexpr int kRateStates = 15;

class RateController {
 public:
  explicit RateController(RateControllerParams params);

  /// Sampled mode. One sample: returns the surface commands (rad). dt > 0 is the time since the
  /// last sample. The first call sets x̂ = x (docs/method.md §1).
  Eigen::Vector3d update(const RateInput& in, double dt);
  const RateSignals& signals() const { return signals_; }
  const RateControllerParams& params() const { return p_; }
  const Eigen::Matrix3d& A_m() const { return A_m_; }
  const Eigen::Matrix3d& P() const { return P_; }
  void reset();

  // Continuous mode: the caller integrates the states with the plant.
  /// Nominal states with x̂ = x0 (λ̂ = 1, θ̂ = σ̂ = 0, u_L1 = 0).
  RateState initial_state(const Eigen::Vector3d& x0) const;
  /// The surface command u(state, input) (rad); fills `signals` when given.
  Eigen::Vector3d output(const RateInput& in, const RateState& s,
                         RateSignals* signals = nullptr) const;
  /// The time derivative of the states, (17), (19) with the continuous projection, (15).
  RateState state_derivative(const RateInput& in, const RateState& s) const;
  /// The sampled mode's states, and setting them (the linearisation of the sampled loop
  /// perturbs them); set_state marks the controller started.
  RateState state() const;
  void set_state(const RateState& z);
  /// The baseline command with λ̂ = 1 (NDI (8) or the linear baseline): the reference
  /// system's u_NDI,ref of (36)-(41).
  Eigen::Vector3d nominal_baseline(const RateInput& in) const;

 private:
  bool adaptive() const { return p_.kind != ControllerKind::ndi; }
  bool filtered() const {
    return p_.kind == ControllerKind::l1andi || p_.kind == ControllerKind::l1;
  }
  bool linear_baseline() const {
    return p_.kind == ControllerKind::l1 || p_.kind == ControllerKind::mrac;
  }
  const Eigen::Matrix3d& input_matrix(const RateInput& in) const {
    return linear_baseline() ? p_.B_p : in.G1;
  }
  Eigen::Vector3d adaptive_command(const Eigen::Vector3d& lambda_hat,
                                   const Eigen::Vector3d& eta_rest,
                                   const Eigen::Vector3d& u_l1) const;
  Eigen::Vector3d baseline(const RateInput& in, const Eigen::Vector3d& lambda_hat,
                           bool& guarded) const;

  RateControllerParams p_;
  Eigen::Matrix3d A_m_, P_;
  RateSignals signals_;
  Eigen::Vector3d u_l1_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

/// Forward-Euler stability limit of the adaptation (docs/method.md §2): min over channels of
/// a/(Γ g² p φ²), with a = ω_i, g = |G_ii|, p = P_ii, φ the regressor size (‖x‖∞ or 1). Seconds.
double adaptation_step_limit(const RateControllerParams& p, const Eigen::Matrix3d& G,
                             double regressor);

}  // namespace l1andi::control
