#pragma once
// Continuous-time LTI systems  ẋ = A x + B u,  y = C x + D u  (time in seconds).
// H(s) = D + C (sI − A)⁻¹ B.  A system may have zero states (pure feedthrough).

#include <Eigen/Core>
#include <complex>
#include <string>

namespace l1andi::lti {

class StateSpace {
 public:
  /// Validates dimensions (A n×n, B n×m, C p×n, D p×m) and finiteness; throws l1andi::Error
  /// naming the matrix ("A", "B", "C" or "D") otherwise.
  StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D);
  /// As above with D = 0.
  StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C);
  /// Pure gain y = D u (no states).
  static StateSpace gain(Eigen::MatrixXd D);

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }
  Eigen::Index states() const { return A_.rows(); }
  Eigen::Index inputs() const { return B_.cols(); }
  Eigen::Index outputs() const { return C_.rows(); }

  /// H(jω), ω in rad/s. Throws if jω is an eigenvalue of A (singular resolvent).
  Eigen::MatrixXcd frequency_response(double omega_rad_s) const;
  /// H(s) at any complex s.
  Eigen::MatrixXcd evaluate(std::complex<double> s) const;

 private:
  Eigen::MatrixXd A_, B_, C_, D_;
};

/// y = second(first(u)): the output of `first` drives `second`. H = H_second · H_first.
StateSpace series(const StateSpace& first, const StateSpace& second);
/// y = a(u) + b(u): same inputs, outputs added. H = H_a + H_b.
StateSpace parallel(const StateSpace& a, const StateSpace& b);
/// Block-diagonal append: inputs [u_a; u_b] → outputs [y_a; y_b].
StateSpace append(const StateSpace& a, const StateSpace& b);
/// y = k·H(u) for a scalar k.
StateSpace scaled(const StateSpace& sys, double k);

/// Largest real part of the eigenvalues of A (the spectral abscissa), −∞ for n = 0.
double spectral_abscissa(const Eigen::MatrixXd& A);

/// Returns the spectral abscissa of A; throws l1andi::Error("A", "<what>: A has an eigenvalue
/// with real part >= 0 (max Re(lambda) = …)") unless it is negative (A Hurwitz).
double require_hurwitz(const Eigen::MatrixXd& A, const std::string& what);

}  // namespace l1andi::lti
