#pragma once
// Frequency-domain cross-checks of the L1 norm.
//   ‖H‖∞ = sup_ω σ_max(H(jω)).  Every sampled value is a lower bound of the supremum, so the
//   result is a certified lower bound of ‖H‖∞ (and of ‖H‖_L1 for SISO systems), accurate to the
//   golden-section refinement around the best grid points.
// For MIMO systems the row-sum peak max_i sup_ω Σ_j |H_ij(jω)| is a lower bound of ‖H‖_L1, since
// |H_ij(jω)| ≤ ∫|h_ij| for every ω.

#include "l1andi/lti/state_space.hpp"

namespace l1andi::lti {

struct HinfResult {
  double value = 0.0;                 ///< sup σ_max(H(jω)) found (lower bound of ‖H‖∞)
  double peak_frequency_rad_s = 0.0;  ///< ω of the peak (+∞ when the feedthrough D wins)
  double entry_peak = 0.0;            ///< max_ij sup_ω |H_ij(jω)|
  double row_sum_peak = 0.0;          ///< max_i sup_ω Σ_j |H_ij(jω)|  (≤ ‖H‖_L1)
  long evaluations = 0;               ///< frequency points evaluated
};

/// Requires A Hurwitz (throws l1andi::Error("A", …) otherwise): the peak gain of an unstable
/// system is not a norm of its impulse response.
HinfResult hinf_norm(const StateSpace& sys);

/// Hankel singular values σ_i = √λ_i(W_c W_o), sorted descending, from the Gramians
/// A W_c + W_c Aᵀ = −BBᵀ and Aᵀ W_o + W_o A = −CᵀC. Requires A Hurwitz.
Eigen::VectorXd hankel_singular_values(const StateSpace& sys);

}  // namespace l1andi::lti
