#pragma once
// Continuous Lyapunov equation  Aᵀ P + P A = −Q  (Q symmetric).
//
// Algorithm: Bartels–Stewart on the complex Schur form A = U T Uᴴ (Bartels & Stewart, CACM 15(9),
// 1972; complex variant as in Golub & Van Loan, "Matrix Computations", §7.6.3). With Y = Uᴴ P U and
// Q̃ = Uᴴ Q U the equation becomes Tᴴ Y + Y T = −Q̃ with Tᴴ lower triangular, solved entry by entry:
//   Y_ij (conj T_ii + T_jj) = −Q̃_ij − Σ_{k<i} conj(T_ki) Y_kj − Σ_{k<j} Y_ik T_kj.
// The solution is unique iff λ_i + conj(λ_j) ≠ 0 for all eigenvalue pairs of A (true for Hurwitz
// A). The dual (controllability) form A P + P Aᵀ = −Q is the same equation for Aᵀ.

#include <Eigen/Core>

namespace l1andi::lti {

/// One complex Schur factorisation of A, reused for many right-hand sides and shifts. The shift
/// solves (A + βI)ᵀ P + P (A + βI) = −Q, which weighted (exponentially scaled) Gramians need.
class LyapunovSolver {
 public:
  /// Throws l1andi::Error("A", …) if A is not square, not finite, or the Schur form fails.
  explicit LyapunovSolver(const Eigen::MatrixXd& A);

  /// Solves (A + βI)ᵀ P + P (A + βI) = −Q. Throws if Q has the wrong shape or is not finite, or if
  /// the equation is singular (λ_i + conj λ_j + 2β ≈ 0). The result is symmetrised.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& Q, double shift = 0.0) const;

  Eigen::Index size() const { return T_.rows(); }

 private:
  Eigen::MatrixXcd U_, T_;
  double scale_ = 0.0;  // ‖A‖ for the singularity test
};

/// The solution with the checks an engineer signs off on.
struct LyapunovSolution {
  Eigen::MatrixXd P;
  /// ‖AᵀP + PA + Q‖_F / ‖Q‖_F (0 if Q = 0).
  double relative_residual = 0.0;
  /// The residual a backward-stable solve can guarantee for this problem:
  /// 64 n ε (2‖A‖_F‖P‖_F + ‖Q‖_F)/‖Q‖_F.
  double residual_tolerance = 0.0;
  /// relative_residual ≤ residual_tolerance.
  bool accurate = false;
  /// Cholesky of P succeeded and λmin(P) > 0.
  bool positive_definite = false;
  double lambda_min = 0.0;  ///< smallest eigenvalue of P
  double lambda_max = 0.0;  ///< largest eigenvalue of P
};

/// Solves AᵀP + PA = −Q and checks residual and definiteness. Throws l1andi::Error naming "A" or
/// "Q" for bad shapes, non-finite entries, a non-symmetric Q, or a singular equation.
LyapunovSolution solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace l1andi::lti
