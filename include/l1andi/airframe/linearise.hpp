#pragma once
// Linearisation of the plant at an operating point, and the controller's nominal rate model.
//
//   δẋ = A δx + B δu,  x: the 12 rigid-body states (rigid_body.hpp), u = [δa, δe, δr, δth_1 …].
//   Rate loop (L1 and MRAC baselines, docs/method.md §3): A_p = ∂ω̇/∂ω, B_p = ∂ω̇/∂δ (3×3
//   blocks of A and B, the true plant with its CG offset).
//   Paper (67): ω̇ = f1(x) + G1(x) δ for the controller's nominal model (Δr = 0, nominal inertia):
//   the CG effects reach the controller only as the disturbance (docs/method.md §6).
// Derivatives by central differences with per-variable steps h_i = 1e-6 max(1, |x_i|):
// truncation O(h²) and rounding O(ε/h) both near 1e-10 relative for these smooth models; at an
// edge of the atmosphere's altitude band the altitude column is a one-sided difference inside it.

#include <Eigen/Core>

#include "l1andi/airframe/airframe_model.hpp"
#include "l1andi/airframe/trim.hpp"

namespace l1andi::airframe {

struct Linearisation {
  Eigen::MatrixXd A;  ///< 12 × 12
  Eigen::MatrixXd B;  ///< 12 × (3 + engines)
  Mat3 A_p = Mat3::Zero(), B_p = Mat3::Zero();
  Mat3 G1 = Mat3::Zero();
  Vec3 f1 = Vec3::Zero();
};

/// Nominal rate dynamics of (67): G1 = ∂ω̇/∂δ and f1 = ω̇ − G1 δ for the mass properties
/// `nominal` with Δr forced to 0 (the controller knows the mass and inertia, not the CG shift).
/// A non-finite nominal inertia is never factorised: f1, G1 are then NaN (the non-finite marker
/// that the controller passes on and the simulator ends as `diverged`).
struct RateDynamics {
  Vec3 f1 = Vec3::Zero();
  Mat3 G1 = Mat3::Zero();
};
RateDynamics nominal_rate_dynamics(const AirframeModel& model, const MassProperties& nominal,
                                   const StateVector& x, const Controls& u);
/// The same, given the model's forces and moments `fm` at (x, u) and the air data `air` at x
/// (a simulation that evaluates them anyway for the plant passes them in).
RateDynamics nominal_rate_dynamics(const AirframeModel& model, const MassProperties& nominal,
                                   const StateVector& x, const Controls& u,
                                   const ForcesMoments& fm, const AirData& air);

/// A, B, A_p, B_p of the true plant (mass with its CG offset) and G1, f1 of the nominal model.
Linearisation linearise(const AirframeModel& model, const MassProperties& mass,
                        const MassProperties& nominal, const OperatingPoint& op);

}  // namespace l1andi::airframe
