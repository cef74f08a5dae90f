#pragma once
// Linearised closed loop at trim: the eigenvalues of plant + actuators + controller states
// (predictor, estimates, filter) + attitude-loop integrals + throttle integral, so that an
// oscillation seen in simulation can be explained and the tuner can constrain it.
//
// Method: the loop as implemented — one controller sample period T of `simulate` (the sample,
// then the RK4 plant steps, in the configuration's mode: sampled Euler laws or continuous) — is a
// map z_{k+1} = F(z_k) of the full state. Its Jacobian at trim (central differences, steps
// 1e-6·max(1, |z_j|)) has eigenvalues μ; each is reported as the equivalent continuous
// eigenvalue s = ln(μ)/T, with damping ratio ζ = −Re s/|s| and frequency |s|. So the discrete
// effects (Euler adaptation at high Γ, the zero-order hold) are in the figures, not only the
// continuous-time design.
// States: u, v, w, p, q, r, φ, θ, altitude, the actuator positions, the controller's 15 states
// (adaptive kinds only), and the integrals. ψ, north and east are left out: nothing feeds back
// from them. Eigenvalues with |s| < 1e-3 rad/s are `neutral` (the estimates θ̂ and λ̂ do not move
// at trim, where ‖x‖∞ = 0 and u_a = 0; integrators) and are excluded from the least damping.
// Where a perturbation on one side leaves the models' range (the altitude at an edge of the
// atmosphere's band) that column is a one-sided difference on the other side.

#include <complex>
#include <vector>

#include "l1andi/sim/closed_loop.hpp"

namespace l1andi::sim {

struct ClosedLoopMode {
  std::complex<double> s;  ///< equivalent continuous eigenvalue, 1/s
  double damping = 1.0;    ///< ζ = −Re s/|s|
  double frequency_rad_s = 0.0;  ///< |s|
};

struct ClosedLoopModes {
  std::vector<ClosedLoopMode> modes;  ///< non-neutral, least damped first
  int neutral = 0;                    ///< eigenvalues with |s| < 1e-3 rad/s
  int states = 0;
  double min_damping = 1.0;  ///< over `modes` (negative: unstable)
  double min_damping_frequency_rad_s = 0.0;
  double max_real_part = 0.0;  ///< largest Re s over all modes, 1/s
  bool stable = true;          ///< every non-neutral mode has Re s < 0
  /// False when the Jacobian is not finite (a blow-up within one controller period of a 1e-6
  /// perturbation): then no modes, stable = false, min_damping = −1, max_real_part = +∞.
  bool finite = true;
};

inline constexpr double kNeutralModeFrequency = 1e-3;

/// At the setup's trim point with no commands and no CG event (those of `config` are ignored);
/// the mode, sample and plant steps, actuators and throttle law are `config`'s.
ClosedLoopModes closed_loop_modes(const ClosedLoopSetup& setup, const SimConfig& config);

/// The least damping ratio over the modes at or above `min_frequency_rad_s` (1 when none).
double min_damping_above(const ClosedLoopModes& m, double min_frequency_rad_s);

}  // namespace l1andi::sim
