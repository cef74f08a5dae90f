#pragma once
// Running a design's scenarios: trim once, then fly a scenario for a controller and measure it.
// Shared by `l1andi simulate`, the campaign runner and the tuner's simulated objective.

#include <functional>
#include <memory>
#include <optional>

#include "l1andi/airframe/trim.hpp"
#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/sim/closed_loop.hpp"
#include "l1andi/sim/closed_loop_modes.hpp"
#include "l1andi/sim/metrics.hpp"

namespace l1andi::app {

/// A design made flyable: its airframe, the true mass properties (with /cg/offset_m), the
/// controller's nominal ones, the actuators and the trim at the design's flight condition.
struct PreparedDesign {
  std::shared_ptr<const airframe::AirframeModel> model;
  airframe::MassProperties mass, nominal;
  airframe::ActuatorSet actuators;
  airframe::TrimResult trim;
};

/// Throws design::InputError(file, "/flight_condition", …) when the trim does not converge (the
/// status, message and binding limit): a design that cannot be flown is bad input.
PreparedDesign prepare(const design::Design& d);

/// The closed loop of one controller kind: the design's gains, for L1/MRAC the linear model of
/// the nominal airframe at trim.
sim::ClosedLoopSetup closed_loop_setup(const design::Design& d, const PreparedDesign& p,
                                       control::ControllerKind kind);

/// analysis::bound35 from the controller's projection boxes: P of RateController(p) (its
/// eigenvalues), λmin(Q), Γ, the λ̂, θ̂, σ̂ boxes and a rate bound d_sigma of σ (rad/s²).
analysis::Bound35 controller_bound35(const control::RateControllerParams& p, double d_sigma = 0.0);

/// Bound (35) on ‖x̂ − x‖∞, rad/s, for the controller's projection boxes (controller_bound35's
/// from_projection_boxes_rad_s with d_σ = 0):
///   √(Θ/(λmin(P) Γ)),  Θ = Σ_k (box width)² over λ̂, θ̂, σ̂ (docs/method.md §5, Θ_m, d_θ = d_σ = 0).
/// Its assumptions: the true λ, θ, σ lie in the boxes and are piecewise constant (a step, like an
/// instantaneous CG shift, keeps V ≤ Θ/Γ because Θ already takes the largest estimation error
/// the boxes allow); a time-varying lumped disturbance adds the d terms, which this omits.
double bound35_rad_s(const control::RateControllerParams& p);

struct ScenarioRun {
  control::ControllerKind kind = control::ControllerKind::l1andi;
  sim::SimResult result;
  sim::RunMetrics metrics;
  std::optional<double> bound35_deg_s;  ///< adaptive kinds only
  sim::ClosedLoopModes modes;           ///< linearised at trim (closed_loop_modes.hpp)
  double seconds = 0.0;                 ///< wall time of the run
};

/// Marks a run `unstable` when its linearised closed loop (run.modes) has a mode with Re s ≥ 0,
/// naming the least stable mode in the reason (a diverged run keeps its status).
void mark_linear_instability(ScenarioRun& run);

/// Flies one scenario for one controller. `progress` (may be empty) gets the simulated time;
/// `linearise` adds the closed-loop modes at trim (≈ 70 controller periods of work).
/// A run that diverges, saturates or is unstable is a result (its status), not an exception;
/// with `linearise`, an unstable linearised loop makes the run `unstable`.
ScenarioRun run_scenario(const design::Design& d, const PreparedDesign& p,
                         const design::ScenarioSpec& s, control::ControllerKind kind,
                         const std::function<void(double)>& progress = {},
                         bool linearise = true);

}  // namespace l1andi::app
