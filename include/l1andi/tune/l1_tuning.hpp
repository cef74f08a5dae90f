#pragma once
// Gain synthesis for the L1-ANDI rate loop: searches K_D, Γ, diag Q (and ω_p, ω_q, ω_r
// when freed) for the best guaranteed performance under the L1-norm condition (16), at every
// point of the envelope.
//
// Objective (bound): γ1/√Γ of (42)-(43) at the worst envelope point, Θ_mimo (docs/method.md §5):
//   γ1/√Γ = ‖C‖/(1 − ‖H1‖θ_b) · √(Θ/(λmin(P) Γ)),   ‖C‖_L1 = 1 for C = a/(s + a)
// (positive impulse response a e^{−at} of unit integral), A_mᵀP + PA_m = −Q, λ_w = λmin.
// Only ‖H1‖ depends on the envelope point (through G), so the worst point is the one with the
// largest ‖H1‖, the same point that binds (16).
//
// Constraints, each a named entry "value ≤ limit" (or ≥, for lower limits):
//   condition(16)@POINT   ‖H1‖_L1,upper θ_b ≤ 1 − margin at λmin (certified upper bound; H1 (44))
//   adaptation_step[i]    T_s ≤ fraction · a_i/(Γ g_i² P_ii φ²)   (Euler limit, docs/method.md §2;
//                         g_i = max over the envelope of |G_ii|; the minimum over i is
//                         control::adaptation_step_limit)
//   filter_bandwidth      λmin K_D ≤ fraction · (slowest surface actuator bandwidth)
//   time_delay_margin     τ ≥ τ_min (when tau_min_s is given): the delay margin of the L1 loop
//                         broken at the plant input, nominal case, λ = 1 (the worst λ: the
//                         largest crossover), L(s) = λK_D/s (docs/method.md §2) × slowest surface
//                         actuator ω_a/(s + ω_a): τ = φ_m/ω_c (time_delay_margin_s below; with
//                         ω_a → ∞ it is docs/method.md §2's π/(2λK_D)). A bound on K_D alone.
//   closed_loop_damping@nominal   ζ ≥ ζ_min (when zeta_min is given): the least damping ratio of
//                         the sampled closed loop (plant + actuators + the 15 controller states)
//                         linearised at the nominal trim, sim::closed_loop_modes, supplied by the
//                         caller as ClosedLoopModel::damping (the tune module knows no simulator).
//                         Only the nominal trim: at the CG corners the trim is not an equilibrium
//                         of the closed loop (σ̂ must first adapt to the CG moment), so a
//                         linearisation there is not one of the loop at rest.
//
// Objectives: bound (γ1/√Γ, above); sim: J = Σ over the design's scenarios ∫‖ω − ω_cmd‖² dt
// (rad²/s, ClosedLoopModel::sim_cost, with finite penalties for diverged or saturated runs);
// mixed: w·b/b* + (1 − w)·J/J*, with b = γ1/√Γ, w = mixed_weight and b*, J* the values at the
// bound-optimal point (dimensionless, 1 there). sim and mixed are searched in a second, local
// stage (LN_COBYLA, sim_max_evaluations) from the bound-optimal point of the first stage, with
// every constraint kept and Γ held (Γ and the scale of Q are one knob, below; the simulation is
// invariant along that ridge too, the adaptive law being Γ·Gᵀ P e).
//
// Structure worth knowing (derived, and visible in the results): the bound decreases in K_D
// (through ‖H1‖) and in Γ·P (through λmin(P)Γ), so at the optimum filter_bandwidth and the
// adaptation step of the stiffest channel are active. Γ and the scale of Q enter the bound,
// the constraints and the adaptive law itself (Γ G P e) only through the product Γ·P, and
// λmax(P)/λmin(Q) is scale-free: (Γ, Q) → (Γ/s, sQ) changes nothing, so Γ and Q are not
// identifiable separately. After the search the result is moved along that ridge to the Γ
// closest to the design's own (within the ranges), so both back ends report the same Γ; compare
// Γ·λmin(P) between runs. (The bound is also flat in the P_r/P_p ratios over an interval where
// λmax(P)/λmin(Q) stays at its minimum 1/(2 min ω_i), so Q is not unique either.)

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/core/types.hpp"
#include "l1andi/tune/optimiser.hpp"

namespace l1andi::tune {

/// A search interval of a positive parameter (searched in log space); min = max fixes it.
struct Range {
  double min = 0.0, max = 0.0;
  bool fixed() const { return min == max; }
};

struct UncertaintyBounds {
  double theta_b = 0.0, sigma_b = 0.0;  ///< bounds of ‖θ‖∞ and ‖σ‖∞ (Assumption 4)
  double d_theta = 0.0, d_sigma = 0.0;  ///< bounds of ‖θ̇‖∞, ‖σ̇‖∞
};

/// The rate-loop parameters the tuner searches.
struct Gains {
  double K_D = 20.0;
  double Gamma = 400.0;
  Eigen::Vector3d q = Eigen::Vector3d(2.0, 5.0, 10.0);  ///< diag Q
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d(5.0, 5.0, 3.0);
};

/// One point of the envelope: the controller's input matrix G = G1 (67) at its trim.
struct EnvelopePoint {
  std::string name;
  Vec3 cg_offset_m = Vec3::Zero();
  Mat3 G = Mat3::Identity();
};

enum class Objective { bound, sim, mixed };
const char* to_string(Objective o);

/// The smallest λmin the L1 analysis takes (the design schema's limit of /tuning/lambda_min):
/// below it the certified L1 norm of H1, whose filter pole is λmin K_D, fails or takes unbounded
/// time, and an effectiveness below 0.1 % is a lost surface rather than an uncertainty.
inline constexpr double kMinLambdaMin = 1e-3;

struct TuningSpec {
  Range K_D{1.0, 500.0}, Gamma{1.0, 1e5};
  std::array<Range, 3> q{Range{0.1, 1000.0}, Range{0.1, 1000.0}, Range{0.1, 1000.0}};
  std::optional<std::array<Range, 3>> omega_rad_s;  ///< absent: ω fixed at the start value
  double lambda_min = 0.2;  ///< λ_w of (16) and (43), in [kMinLambdaMin, 1]
  UncertaintyBounds uncertainty;
  double condition_margin = 0.1;           ///< (16) with ‖H1‖θ_b ≤ 1 − margin
  double filter_bandwidth_fraction = 0.5;  ///< of the actuator bandwidth
  double actuator_bandwidth_rad_s = 60.0;  ///< slowest surface actuator
  double adaptation_step_fraction = 0.5;   ///< T_s ≤ fraction × Euler limit
  double adaptation_regressor = 1.0;       ///< φ of docs/method.md §2 (‖x‖∞ bound, at least 1)
  double sample_time_s = 1e-3;             ///< controller sample time T_s
  Objective objective = Objective::bound;
  Backend backend = Backend::nlopt;
  unsigned long seed = 1;
  int max_evaluations = 3000;
  /// Closed-loop least damping ζ ≥ zeta_min at the nominal trim, over the modes at or above
  /// zeta_min_frequency_rad_s (0: every non-neutral mode). Absent: with a ClosedLoopModel the
  /// loop must still be stable, the built-in constraint closed_loop_stable (ζ ≥ 0): no tuning
  /// result is ever an unstable loop.
  std::optional<double> zeta_min;
  double zeta_min_frequency_rad_s = 0.0;
  std::optional<double> tau_min_s;  ///< time-delay margin τ(λ = 1) ≥ tau_min_s (absent: none)
  std::vector<std::string> sim_scenarios;  ///< names, for the sim and mixed objectives
  double mixed_weight = 0.5;               ///< w of the bound in `mixed`, in [0, 1]
  int sim_max_evaluations = 40;            ///< budget of the sim/mixed stage (simulations)
  /// Relative tolerance of the certified L1 norms inside the search; the returned point is
  /// re-certified at final_tolerance. Upper bounds at a looser tolerance are still rigorous (only
  /// wider), so the search judges (16) conservatively.
  double inner_tolerance = 1e-7;
  double final_tolerance = 1e-9;

  /// Throws l1andi::Error whose subject is the field name (K_D, Gamma, Q_diag, omega_rad_s,
  /// lambda_min, condition_margin, …).
  void validate() const;
};

/// Least damping of the linearised closed loop (sim::ClosedLoopModes, over the modes at or above
/// the spec's zeta_min_frequency_rad_s).
struct DampingFigure {
  double damping = 1.0;  ///< ζ (negative: an unstable mode)
  double frequency_rad_s = 0.0;
  bool stable = true;
};

/// The simulated objective: Σ over the scenarios of ∫‖ω − ω_cmd‖² dt, rad²/s.
struct SimCost {
  double value = 0.0;
  std::vector<double> per_scenario;  ///< in the order of TuningSpec::sim_scenarios
  std::vector<std::string> status;   ///< "ok", "diverged", "saturated", or "failed"
};

/// What only a simulator can tell the tuner, supplied by the caller (app::tuning_closed_loop):
/// each function gets the gains and must not throw (a failure is a value: ζ = −1, or a penalty).
struct ClosedLoopModel {
  std::string damping_point = "nominal";
  std::function<DampingFigure(const Gains&)> damping;
  std::function<SimCost(const Gains&)> sim_cost;
};

/// Time-delay margin (s) of L(s) = a/s · ω_a/(s + ω_a) (a = λK_D, the nominal L1 loop broken at the
/// plant input, docs/method.md §2, lag actuator): crossover ω_c² = (√(ω_a⁴ + 4a²ω_a²) − ω_a²)/2,
/// phase margin φ_m = π/2 − atan(ω_c/ω_a), τ = φ_m/ω_c; ω_a = ∞ gives π/(2a).
double time_delay_margin_s(double a, double actuator_bandwidth_rad_s);

/// One constraint at one point: value ≤ limit (upper) or value ≥ limit (lower, for ζ ≥ ζ_min).
struct ConstraintValue {
  std::string name;
  double value = 0.0, limit = 0.0;
  bool lower_limit = false;
  /// Scaled violation, ≤ 0 when met: value/limit − 1 (upper) or 1 − value/limit (lower); for a
  /// zero limit (closed_loop_stable: ζ ≥ 0) the unscaled value − limit (upper) or limit − value.
  double normalised() const {
    if (limit == 0.0) return lower_limit ? -value : value;
    return lower_limit ? 1.0 - value / limit : value / limit - 1.0;
  }
};

/// Everything the tuner knows about one set of gains.
struct TuningFigures {
  Gains gains;
  double objective = 0.0;       ///< γ1/√Γ at the worst point; +inf when (16) fails there
  double h1_worst = 0.0;        ///< largest ‖H1‖_L1 (best estimate) over the envelope
  double h1_worst_upper = 0.0;  ///< its certified upper bound
  std::string worst_point;
  double condition_value = 0.0;        ///< h1_worst θ_b
  double condition_value_upper = 0.0;  ///< h1_worst_upper θ_b
  double Theta = 0.0, lambda_min_P = 0.0, bound35 = 0.0, gamma1 = 0.0;
  std::optional<DampingFigure> damping;  ///< with a ClosedLoopModel
  double time_delay_margin_s = 0.0;      ///< at λ = 1 (see time_delay_margin_s())
  std::optional<SimCost> sim;            ///< evaluated for the sim and mixed objectives
  std::optional<double> mixed;           ///< w·b/b* + (1 − w)·J/J* (mixed objective only)
  std::vector<ConstraintValue> constraints;
  double max_normalised_violation() const;
};

/// The figures of `gains` over the envelope with L1 norms at `tolerance`; with `model`, the
/// damping (and the constraint when spec.zeta_min is set), and with `with_sim` the sim cost.
TuningFigures evaluate_gains(const TuningSpec& spec, const std::vector<EnvelopePoint>& points,
                             const Gains& gains, double tolerance,
                             const ClosedLoopModel* model = nullptr, bool with_sim = false);

/// Per-channel Euler limit a_i/(Γ g_i² P_ii φ²) of docs/method.md §2 (s), g_i = max_k |G_k,ii|.
Eigen::Vector3d adaptation_step_limits(const Gains& g, const std::vector<EnvelopePoint>& points,
                                       double regressor);

enum class TuneStatus { converged, max_evaluations, infeasible, stopped };
const char* to_string(TuneStatus s);

/// One logged evaluation (every call of the objective, finite-difference probes included).
struct EvaluationRecord {
  int index = 0;
  Gains gains;
  int stage = 1;                    ///< 1: bound; 2: the sim/mixed stage
  double objective = 0.0;           ///< γ1/√Γ (+inf when (16) fails)
  std::optional<double> sim_objective;  ///< J (stage 2)
  std::optional<double> damping;        ///< closed-loop least damping (with a model)
  std::vector<double> constraints;  ///< normalised, in the order of TuneResult::constraint_names
};

struct TuneResult {
  TuneStatus status = TuneStatus::stopped;
  Backend backend = Backend::nlopt;
  std::string message;          ///< the back end's last word; for `infeasible`, what cannot be met
  TuningFigures before, after;  ///< certified at final_tolerance
  /// The objective that was minimised (spec.objective) at the start and at the result: γ1/√Γ,
  /// J, or the mixed value (whose normalisation b*, J* is the bound-optimal point's).
  double objective_before = 0.0, objective_after = 0.0;
  std::optional<TuningFigures> bound_optimal;  ///< the first stage's result (sim and mixed)
  int sim_evaluations = 0;                     ///< of the second stage
  analysis::L1DesignAnalysis analysis_after;    ///< analyse_l1_design at the worst point
  std::vector<std::string> active_constraints;  ///< within 1e-3 of their limit, and bounds hit
  std::string infeasible_constraint;
  double infeasible_violation = 0.0;  ///< value − limit of that constraint (its own unit)
  std::vector<std::string> constraint_names;
  std::vector<EvaluationRecord> history;
  int evaluations = 0;
  double seconds = 0.0;
};

struct TuneCallbacks {
  /// Called after every evaluation with its count and the best feasible objective so far.
  std::function<void(int evaluations, double best_objective)> progress;
};

/// Tunes from `start` (clamped into the ranges). Outcomes are statuses; throws l1andi::Error
/// only for misuse (invalid spec, no envelope points, zeta_min without model->damping, sim or
/// mixed without model->sim_cost or without scenarios).
TuneResult tune(const TuningSpec& spec, const std::vector<EnvelopePoint>& points,
                const Gains& start, const TuneCallbacks& callbacks = {},
                const ClosedLoopModel* model = nullptr);

}  // namespace l1andi::tune
