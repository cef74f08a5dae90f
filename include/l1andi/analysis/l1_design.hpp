#pragma once
// Guaranteed-performance quantities of an L1 adaptive design from raw quantities
// (paper eqs (16), (22), (35), (42)-(45); docs/method.md §4-5).
//
// Rate loop with m channels: reference dynamics A_m (Hurwitz), input matrix G (invertible),
// filter C(s) = λ K_D/(s + λ K_D)·I (D(s) = 1/s, eq (15)), adaptation gain Γ, Lyapunov weight Q.
// The worst control effectiveness λ_w = λmin gives the slowest filter and is used throughout
// (docs/method.md §5; ‖H1‖ and ‖C/λ‖ = 1/λ are worst there for the structures of the paper).
//
//   H1(s)  = (sI − A_m)⁻¹ G (I − C(s))                           (44)
//   (16)     ‖H1‖_L1 θ_b < 1
//   Θ_paper = 4(1 + θ_b² + σ_b² + (λmax(P)/λmin(Q))(θ_b d_θ + σ_b d_σ))          (22)
//   Θ_mimo  = m[(1 − λmin)² + 4θ_b² + 4σ_b²] + 4m(λmax(P)/λmin(Q))(θ_b d_θ + σ_b d_σ)  (§5)
//   (35)     ‖x̂ − x‖∞ ≤ √(Θ/(λmin(P) Γ)),   A_mᵀ P + P A_m = −Q
//   (43)     γ1 = ‖C‖/(1 − ‖H1‖θ_b) √(Θ/λmin(P)),
//            γ2 = ‖C/λ‖ θ_b γ1 + ‖C Φ⁻¹/λ‖ √(Θ/λmin(P)),   Φ⁻¹(s) = G⁻¹(sI − A_m)
//   (42)     ‖x_ref − x‖∞ ≤ γ1/√Γ,  ‖u_ref − u‖∞ ≤ γ2/√Γ  (γ2 bounds u_L1 only)
//
// Choices (docs/method.md §8): the condition is judged on the certified upper bound of
// ‖H1‖_L1 (conservative); γ1, γ2 use the best estimates of the norms, whose enclosures are
// reported alongside and are narrower than 1e-9 relative by default.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "l1andi/control/projection.hpp"
#include "l1andi/lti/l1_norm.hpp"
#include "l1andi/lti/lyapunov.hpp"
#include "l1andi/lti/state_space.hpp"

namespace l1andi::analysis {

struct L1DesignInputs {
  Eigen::MatrixXd A_m;                  ///< m×m Hurwitz reference dynamics [1/s]
  Eigen::MatrixXd G;                    ///< m×m invertible input matrix
  double K_D = 0.0;                     ///< filter gain [1/s], > 0
  double lambda_min = 1.0;              ///< lower bound of the control effectiveness, in (0, 1]
  double Gamma = 0.0;                   ///< adaptation gain, > 0
  Eigen::MatrixXd Q;                    ///< m×m symmetric positive definite Lyapunov weight
  double theta_b = 0.0, sigma_b = 0.0;  ///< bounds of ‖θ‖∞, ‖σ‖∞ (Assumption 4), ≥ 0
  double d_theta = 0.0, d_sigma = 0.0;  ///< bounds of ‖θ̇‖∞, ‖σ̇‖∞, ≥ 0
};

/// Value and certified enclosure of one L1 norm.
struct NormEnclosure {
  double value = 0.0, lower = 0.0, upper = 0.0;
  static NormEnclosure of(const lti::L1NormResult& r) { return {r.value, r.lower, r.upper}; }
};

/// The γ's and bounds of (42)-(43) for one Θ; absent when (16) fails.
struct PerformanceBounds {
  std::optional<double> gamma1, gamma2, bound42_x, bound42_u;
};

/// ‖H1‖ and ‖CΦ⁻¹/λ‖ on a grid of effectiveness values λ ∈ [λmin, 1] (uniform, 9 points). The
/// design fixes λ_w = λmin for the reported quantities; ‖CΦ⁻¹/λ‖ is not monotone in λ (for
/// diagonal A_m, G per channel (K_D + |ω_i/λ − K_D|)/|g_i|, increasing in λ where ω_i < λK_D), so
/// the scan shows whether λmin is the worst case (docs/method.md §5: the worst over [λmin, 1]).
struct LambdaScan {
  std::vector<double> lambda, h1_l1_norm, c_phi_inv_over_lambda_l1_norm;
  double h1_worst = 0.0, c_phi_inv_over_lambda_worst = 0.0;
  double h1_worst_lambda = 0.0, c_phi_inv_over_lambda_worst_lambda = 0.0;
};

struct L1DesignAnalysis {
  Eigen::Index channels = 0;
  double lambda_worst = 0.0;           ///< λ_w = λmin
  double filter_bandwidth_rad_s = 0;   ///< λ_w K_D
  NormEnclosure h1;                    ///< ‖H1‖_L1
  double condition_value = 0.0;        ///< ‖H1‖_L1 θ_b (best estimate)
  double condition_value_upper = 0.0;  ///< certified upper bound of ‖H1‖_L1 θ_b
  bool condition_met = false;          ///< condition_value_upper < 1
  lti::LyapunovSolution lyapunov;      ///< P of A_mᵀP + PA_m = −Q with its checks
  double lambda_min_Q = 0.0;
  double Theta_paper = 0.0, Theta_mimo = 0.0;
  /// bound35(): from_uncertainty_bounds_rad_s (Θ_mimo) and from_uncertainty_bounds_paper_rad_s.
  double bound35 = 0.0, bound35_paper = 0.0;
  NormEnclosure c, c_over_lambda, c_phi_inv_over_lambda;
  PerformanceBounds mimo, paper;  ///< with Θ_mimo and with Θ_paper
  LambdaScan lambda_scan;         ///< the λ-dependent norms over [λmin, 1]
};

/// Bound (35) on the prediction error e = x̂ − x (20), the one place it is computed.
///
/// Derivation (the Lyapunov argument of (33)-(34); docs/method.md §5). With the estimation errors
/// λ̃ = λ̂ − λ, θ̃ = θ̂ − θ, σ̃ = σ̂ − σ and P of A_mᵀP + PA_m = −Q,
///   V = eᵀPe + (λ̃ᵀλ̃ + θ̃ᵀθ̃ + σ̃ᵀσ̃)/Γ.
/// Along the predictor (17) and the laws (19), the projection (18) keeping every estimate in its
/// box and the true parameters in the inner boxes, with λ constant and each other parameter k
/// bounded by b_k (so |·̃_k| ≤ 2b_k) and varying at most at d_k,
///   V̇ ≤ −eᵀQe + (2/Γ)|θ̃ᵀθ̇ + σ̃ᵀσ̇| ≤ −eᵀQe + (4/Γ) Σ_k b_k d_k.
/// Each estimation error is at most its box width, so (λ̃ᵀλ̃ + θ̃ᵀθ̃ + σ̃ᵀσ̃) ≤ Θ₀ = Σ (box width)²,
/// and V(0) ≤ Θ₀/Γ since e(0) = 0 (25). With Θ = Θ₀ + 4(λmax(P)/λmin(Q)) Σ_k b_k d_k, V > Θ/Γ
/// forces eᵀPe > (Θ − Θ₀)/Γ, hence eᵀQe ≥ (λmin(Q)/λmax(P)) eᵀPe > (4/Γ) Σ_k b_k d_k and V̇ < 0:
/// V ≤ Θ/Γ for all t, and λmin(P)‖e‖₂² ≤ eᵀPe ≤ V gives
///   ‖x̂ − x‖∞ ≤ ‖e‖₂ ≤ √(Θ / (λmin(P) Γ)).                                                  (35)
///
/// Two different Θ enter (35), hence two differently named results:
///  - from the uncertainty bounds of Assumption 4 (design time: analyse_l1_design, the tuner):
///    boxes [λmin, 1]ᵐ, [−θ_b, θ_b]ᵐ, [−σ_b, σ_b]ᵐ give
///      Θ_mimo = m[(1 − λmin)² + 4θ_b² + 4σ_b²] + 4m(λmax(P)/λmin(Q))(θ_b d_θ + σ_b d_σ),
///    and the paper's scalar form (22) is Θ_paper = 4(1 + θ_b² + σ_b² + (λmax(P)/λmin(Q))(θ_b d_θ
///    + σ_b d_σ)); the verdicts use Θ_mimo (report keys "bound35" and "bound35_paper");
///  - from the flown controller's projection boxes (run time: app::bound35_rad_s, the per-run
///    metric "bound35"): Θ₀ = Σ ‖upper − lower‖² over the λ̂, θ̂, σ̂ boxes, plus, for σ varying at
///    most at d_σ (λ, θ constant), the term 4(λmax(P)/λmin(Q)) Σ_i |σ̄_i| d_σ with σ̄ the upper
///    ends of the σ box; d_σ = 0 (piecewise-constant parameters) unless a measured rate is given
///    (job: "bound35_with_measured_d").
/// λmin(P), λmax(P) and λmin(Q) are inputs: each caller has P in its own form (the Lyapunov
/// solver's, the diagonal closed form P = diag(q_i/(2ω_i)), the controller's).
struct Bound35Inputs {
  double lambda_min_P = 0.0;  ///< λmin(P) > 0
  double lambda_max_P = 0.0;  ///< λmax(P), for the d terms
  double lambda_min_Q = 0.0;  ///< λmin(Q) > 0, for the d terms
  double Gamma = 0.0;         ///< adaptation gain Γ > 0
  /// How √(Θ/(λmin(P)Γ)) is rounded: false, as written (analyse_l1_design, the simulation);
  /// true, as √(Θ/λmin(P))/√Γ (the tuner's figures, whose √(Θ/λmin(P)) is also (43)'s). Equal in
  /// exact arithmetic, one ulp apart for some inputs: kept so that no printed number changes.
  bool factored_gamma = false;
  /// Assumption 4's bounds on m channels.
  struct UncertaintyBounds {
    double channels = 3.0;  ///< m
    double lambda_min = 1.0, theta_b = 0.0, sigma_b = 0.0, d_theta = 0.0, d_sigma = 0.0;
  };
  std::optional<UncertaintyBounds> uncertainty;  ///< no uncertainty-bound results when absent
  /// The controller's projection boxes of λ̂, θ̂, σ̂ and a rate bound of σ.
  struct ProjectionBoxes {
    control::Box lambda, theta, sigma;
    double d_sigma = 0.0;  ///< 0: piecewise-constant parameters
  };
  std::optional<ProjectionBoxes> boxes;  ///< no projection-box results when absent
};

struct Bound35 {
  // From the uncertainty bounds (with Bound35Inputs::uncertainty).
  std::optional<double> Theta_mimo, Theta_paper;
  std::optional<double> from_uncertainty_bounds_rad_s;        ///< √(Θ_mimo/(λmin(P)Γ))
  std::optional<double> from_uncertainty_bounds_paper_rad_s;  ///< √(Θ_paper/(λmin(P)Γ))
  // From the projection boxes (with Bound35Inputs::boxes).
  std::optional<double> Theta_projection_boxes;         ///< Θ₀ = Σ (box width)²
  std::optional<double> Theta_projection_boxes_d_term;  ///< 4(λmax(P)/λmin(Q)) Σ|σ̄_i| d_σ
  std::optional<double> from_projection_boxes_rad_s;    ///< √((Θ₀ + d term)/(λmin(P)Γ))
};

/// The quantities above (no validation: NaN or ±∞ propagate, a caller's inputs are checked where
/// they are made).
Bound35 bound35(const Bound35Inputs& in);

/// Validates the inputs (throws l1andi::Error whose subject is the field name: "A_m", "G",
/// "K_D", "lambda_min", "Gamma", "Q", "theta_b", …) and evaluates all quantities above.
L1DesignAnalysis analyse_l1_design(const L1DesignInputs& in, double relative_tolerance = 1e-9);

/// C(s) = a/(s + a) I_m as a state space (a = λ K_D).
lti::StateSpace low_pass_filter(Eigen::Index m, double a);
/// H1(s) = (sI − A_m)⁻¹ G (I − C(s)) = (sI − A_m)⁻¹ (I − C(s)) G (scalar filter); n = 2m.
lti::StateSpace h1_system(const Eigen::MatrixXd& A_m, const Eigen::MatrixXd& G, double a);
/// C(s)Φ⁻¹(s) = a G⁻¹[I − (aI + A_m)/(s + a)] (biproper, feedthrough a G⁻¹; docs/method.md §4).
lti::StateSpace c_phi_inv_system(const Eigen::MatrixXd& A_m, const Eigen::MatrixXd& G, double a);

}  // namespace l1andi::analysis
