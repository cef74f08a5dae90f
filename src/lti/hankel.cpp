#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "l1andi/core/error.hpp"
#include "l1andi/lti/hinf_norm.hpp"
#include "l1andi/lti/lyapunov.hpp"

namespace l1andi::lti {

Eigen::VectorXd hankel_singular_values(const StateSpace& sys) {
  const Eigen::Index n = sys.states();
  if (n == 0) return Eigen::VectorXd(0);
  require_hurwitz(sys.A(), "Hankel singular values are undefined");
  // A W_c + W_c Aᵀ = −BBᵀ is the Lyapunov equation of Aᵀ.
  const Eigen::MatrixXd Wc =
      LyapunovSolver(sys.A().transpose()).solve(sys.B() * sys.B().transpose());
  const Eigen::MatrixXd Wo = LyapunovSolver(sys.A()).solve(sys.C().transpose() * sys.C());
  // σ² = eig(W_c W_o) = eig(Sᵀ W_o S) with W_c = S Sᵀ (symmetric square root, clamped at 0).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ec(Wc);
  const Eigen::MatrixXd S =
      ec.eigenvectors() * ec.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eh(S.transpose() * Wo * S, Eigen::EigenvaluesOnly);
  Eigen::VectorXd s = eh.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  std::sort(s.data(), s.data() + s.size(), std::greater<double>());
  return s;
}

}  // namespace l1andi::lti
