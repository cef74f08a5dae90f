#include "l1andi/lti/lyapunov.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "l1andi/core/error.hpp"

namespace l1andi::lti {

using cd = std::complex<double>;

LyapunovSolver::LyapunovSolver(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) {
    throw Error("A", "matrix A must be square, got " + shape_string(A.rows(), A.cols()));
  }
  require_finite(A, "A");
  const Eigen::Index n = A.rows();
  if (n == 0) return;
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(A.cast<cd>());
  if (schur.info() != Eigen::Success) {
    throw Error("A", "complex Schur decomposition of A did not converge");
  }
  U_ = schur.matrixU();
  T_ = schur.matrixT();
  scale_ = A.cwiseAbs().rowwise().sum().maxCoeff();
}

Eigen::MatrixXd LyapunovSolver::solve(const Eigen::MatrixXd& Q, double shift) const {
  const Eigen::Index n = T_.rows();
  require_shape(Q, n, n, "Q", "same size as A");
  require_finite(Q, "Q");
  if (n == 0) return Eigen::MatrixXd(0, 0);

  const Eigen::MatrixXcd Qt = U_.adjoint() * Q.cast<cd>() * U_;
  Eigen::MatrixXcd Y(n, n);
  // A singular equation: λ_i + conj λ_j + 2β is zero to working precision.
  const double tiny = 64.0 * n * std::numeric_limits<double>::epsilon() *
                      (scale_ + std::abs(shift) + std::numeric_limits<double>::min());
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      cd rhs = -Qt(i, j);
      for (Eigen::Index k = 0; k < i; ++k) rhs -= std::conj(T_(k, i)) * Y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) rhs -= Y(i, k) * T_(k, j);
      const cd denom = std::conj(T_(i, i)) + T_(j, j) + 2.0 * shift;
      if (std::abs(denom) <= tiny) {
        std::ostringstream os;
        os << "Lyapunov equation is singular: eigenvalues " << T_(i, i) << " and " << T_(j, j)
           << " of A (shift " << shift << ") satisfy lambda_i + conj(lambda_j) + 2*shift = 0";
        throw Error("A", os.str());
      }
      Y(i, j) = rhs / denom;
    }
  }
  const Eigen::MatrixXd P = (U_ * Y * U_.adjoint()).real();
  return 0.5 * (P + P.transpose());
}

LyapunovSolution solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  LyapunovSolver solver(A);
  require_shape(Q, A.rows(), A.rows(), "Q", "same size as A");
  require_finite(Q, "Q");
  const double qnorm = Q.norm();
  if ((Q - Q.transpose()).norm() > 1e-12 * qnorm) {
    throw Error("Q", "matrix Q must be symmetric");
  }
  LyapunovSolution s;
  s.P = solver.solve(Q);
  const Eigen::MatrixXd R = A.transpose() * s.P + s.P * A + Q;
  s.relative_residual = qnorm > 0 ? R.norm() / qnorm : R.norm();
  // Bartels–Stewart is backward stable: the residual is O(n ε (‖A‖‖P‖ + ‖Q‖)); 64 covers the
  // Schur form, the two unitary transformations and the triangular solve.
  const double n = static_cast<double>(A.rows());
  s.residual_tolerance = 64.0 * n * std::numeric_limits<double>::epsilon() *
                         (2.0 * A.norm() * s.P.norm() + qnorm) / (qnorm > 0 ? qnorm : 1.0);
  s.accurate = s.relative_residual <= s.residual_tolerance;
  if (A.rows() > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.P, Eigen::EigenvaluesOnly);
    s.lambda_min = eig.eigenvalues().minCoeff();
    s.lambda_max = eig.eigenvalues().maxCoeff();
    s.positive_definite =
        s.lambda_min > 0 && Eigen::LLT<Eigen::MatrixXd>(s.P).info() == Eigen::Success;
  }
  return s;
}

}  // namespace l1andi::lti
