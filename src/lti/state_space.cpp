#include "l1andi/lti/state_space.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <limits>
#include <sstream>

#include "l1andi/core/error.hpp"

namespace l1andi::lti {

StateSpace::StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)) {
  const Eigen::Index n = A_.rows();
  if (A_.cols() != n) {
    throw Error("A", "matrix A must be square, got " + shape_string(A_.rows(), A_.cols()));
  }
  if (B_.rows() != n) {
    throw Error("B", "matrix B has " + std::to_string(B_.rows()) + " rows, expected " +
                         std::to_string(n) + " (the number of states, rows of A)");
  }
  if (C_.cols() != n) {
    throw Error("C", "matrix C has " + std::to_string(C_.cols()) + " columns, expected " +
                         std::to_string(n) + " (the number of states, rows of A)");
  }
  require_shape(D_, C_.rows(), B_.cols(), "D", "outputs = rows of C, inputs = columns of B");
  require_finite(A_, "A");
  require_finite(B_, "B");
  require_finite(C_, "C");
  require_finite(D_, "D");
}

StateSpace::StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C)
    : StateSpace(A, B, C, Eigen::MatrixXd::Zero(C.rows(), B.cols())) {}

StateSpace StateSpace::gain(Eigen::MatrixXd D) {
  const Eigen::Index p = D.rows(), m = D.cols();
  return StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, m), Eigen::MatrixXd(p, 0),
                    std::move(D));
}

Eigen::MatrixXcd StateSpace::evaluate(std::complex<double> s) const {
  Eigen::MatrixXcd H = D_.cast<std::complex<double>>();
  if (states() == 0) return H;
  Eigen::MatrixXcd M = -A_.cast<std::complex<double>>();
  M.diagonal().array() += s;
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  // A (numerically) singular sI − A: a pivot at rounding level relative to the matrix (a
  // determinant test would underflow for badly scaled A). The response is unbounded at this s.
  const double scale = M.cwiseAbs().maxCoeff();
  if (!(lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 1e-14 * (scale > 0 ? scale : 1.0))) {
    throw Error("A", "sI - A is singular at s = (" + std::to_string(s.real()) + ", " +
                         std::to_string(s.imag()) + "): s is an eigenvalue of A");
  }
  H += C_.cast<std::complex<double>>() * lu.solve(B_.cast<std::complex<double>>());
  return H;
}

Eigen::MatrixXcd StateSpace::frequency_response(double omega_rad_s) const {
  return evaluate(std::complex<double>(0.0, omega_rad_s));
}

StateSpace series(const StateSpace& first, const StateSpace& second) {
  if (second.inputs() != first.outputs()) {
    throw Error("series: the second system has " + std::to_string(second.inputs()) +
                " inputs but the first has " + std::to_string(first.outputs()) + " outputs");
  }
  const Eigen::Index n1 = first.states(), n2 = second.states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = first.A();
  A.bottomLeftCorner(n2, n1) = second.B() * first.C();
  A.bottomRightCorner(n2, n2) = second.A();
  Eigen::MatrixXd B(n1 + n2, first.inputs());
  B << first.B(), second.B() * first.D();
  Eigen::MatrixXd C(second.outputs(), n1 + n2);
  C << second.D() * first.C(), second.C();
  return StateSpace(std::move(A), std::move(B), std::move(C), second.D() * first.D());
}

StateSpace parallel(const StateSpace& a, const StateSpace& b) {
  if (a.inputs() != b.inputs() || a.outputs() != b.outputs()) {
    throw Error("parallel: systems must have equal input and output counts, got " +
                shape_string(a.outputs(), a.inputs()) + " and " +
                shape_string(b.outputs(), b.inputs()));
  }
  const Eigen::Index n1 = a.states(), n2 = b.states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = a.A();
  A.bottomRightCorner(n2, n2) = b.A();
  Eigen::MatrixXd B(n1 + n2, a.inputs());
  B << a.B(), b.B();
  Eigen::MatrixXd C(a.outputs(), n1 + n2);
  C << a.C(), b.C();
  return StateSpace(std::move(A), std::move(B), std::move(C), a.D() + b.D());
}

StateSpace append(const StateSpace& a, const StateSpace& b) {
  const Eigen::Index n1 = a.states(), n2 = b.states();
  const Eigen::Index m1 = a.inputs(), m2 = b.inputs(), p1 = a.outputs(), p2 = b.outputs();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = a.A();
  A.bottomRightCorner(n2, n2) = b.A();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n1 + n2, m1 + m2);
  B.topLeftCorner(n1, m1) = a.B();
  B.bottomRightCorner(n2, m2) = b.B();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p1 + p2, n1 + n2);
  C.topLeftCorner(p1, n1) = a.C();
  C.bottomRightCorner(p2, n2) = b.C();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(p1 + p2, m1 + m2);
  D.topLeftCorner(p1, m1) = a.D();
  D.bottomRightCorner(p2, m2) = b.D();
  return StateSpace(std::move(A), std::move(B), std::move(C), std::move(D));
}

StateSpace scaled(const StateSpace& sys, double k) {
  return StateSpace(sys.A(), sys.B(), k * sys.C(), k * sys.D());
}

double require_hurwitz(const Eigen::MatrixXd& A, const std::string& what) {
  const double a = spectral_abscissa(A);
  if (!(a < 0.0)) {
    std::ostringstream os;
    os << what << ": A has an eigenvalue with real part >= 0 (max Re(lambda) = " << a << ")";
    throw Error("A", os.str());
  }
  return a;
}

double spectral_abscissa(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return -std::numeric_limits<double>::infinity();
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) {
    throw Error("A", "eigenvalue computation of A did not converge");
  }
  return es.eigenvalues().real().maxCoeff();
}

}  // namespace l1andi::lti
