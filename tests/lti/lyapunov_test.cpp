// Lyapunov equation AᵀP + PA = −Q: closed forms, residuals scaled by the problem, symmetry,
// definiteness, an independent Kronecker-form solve, ill-conditioned cases, the shift argument
// and the error cases.
#include "l1andi/lti/lyapunov.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "support/testing.hpp"

namespace l1andi::lti {
namespace {

using l1andi::testing::expect_error_subject;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Residual constant c in  ‖AᵀP + PA + Q‖_F ≤ c·n·ε·‖A‖_F‖P‖_F.  Bartels–Stewart is backward
// stable in this sense (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., §16.2):
// the Schur form, the triangular solve, the two back-transformations U Y Uᴴ and the evaluation
// of the residual itself each contribute O(n·ε·‖A‖‖P‖) (‖Q‖ ≤ 2‖A‖‖P‖ from the equation covers
// the rounding of "+ Q"). Five such contributions with unit constants give c = 5; c = 10 doubles
// that. Measured ratios ‖R‖_F/(n ε ‖A‖_F‖P‖_F) on the cases below are 0.005…1.05, so c = 10 is a
// margin of ~10, while any solver error (a wrong sign, a wrong transpose, a missed term of the
// recursion) leaves an O(1) relative residual.
constexpr double kResidualConstant = 10.0;

double residual_bound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P,
                      const Eigen::MatrixXd& Q) {
  const double n = static_cast<double>(A.rows());
  return kResidualConstant * n * kEps * A.norm() * P.norm() / Q.norm();
}

double relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P,
                         const Eigen::MatrixXd& Q) {
  return (A.transpose() * P + P * A + Q).norm() / Q.norm();
}

// Uniform on [−1, 1) from the raw 32-bit output of mt19937, so the matrices are the same on
// every standard library (std::uniform_real_distribution's algorithm is implementation-defined).
class Uniform {
 public:
  explicit Uniform(std::uint32_t seed) : gen_(seed) {}
  double operator()() { return (static_cast<double>(gen_()) + 0.5) / 2147483648.0 - 1.0; }
  Eigen::MatrixXd matrix(Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd M(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) M(i, j) = (*this)();
    return M;
  }

 private:
  std::mt19937 gen_;
};

double spectral_radius(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

// A = M − (ρ(M) + δ)I: every eigenvalue has real part ≤ −δ (δ = 0.5), so Hurwitz with the
// eigenvalue sums λ_i + conj λ_j bounded away from zero.
Eigen::MatrixXd random_hurwitz(Uniform& u, Eigen::Index n) {
  const Eigen::MatrixXd M = u.matrix(n, n);
  return M - (spectral_radius(M) + 0.5) * Eigen::MatrixXd::Identity(n, n);
}

// Q = R Rᵀ + 0.1 I: symmetric positive definite, λmin(Q) ≥ 0.1.
Eigen::MatrixXd random_spd(Uniform& u, Eigen::Index n) {
  const Eigen::MatrixXd R = u.matrix(n, n);
  Eigen::MatrixXd Q = R * R.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  return 0.5 * (Q + Q.transpose());
}

// The Kronecker form of AᵀP + PA with column-major vec: vec(AᵀP) = (I ⊗ Aᵀ) vec P and
// vec(PA) = (Aᵀ ⊗ I) vec P.
Eigen::MatrixXd kronecker_operator(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += I(i, j) * A.transpose();  // I ⊗ Aᵀ
      K.block(i * n, j * n, n, n) += A(j, i) * I;              // Aᵀ ⊗ I
    }
  }
  return K;
}

// ---- (a), (b) Closed forms ----------------------------------------------------------------

TEST(LyapunovClosedForm, ScalarIsQOverMinusTwoA) {
  // 2ap = −q. The solver does one division by conj(a) + a (exact) and one by U = ±1: ≤ 1 ulp.
  for (double a : {-1e-3, -0.5, -3.0, -7e4}) {
    for (double q : {1e-6, 1.0, 42.0}) {
      const LyapunovSolution s =
          solve_lyapunov(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, q));
      const double want = q / (-2.0 * a);
      EXPECT_NEAR(s.P(0, 0), want, 2 * kEps * want) << "a = " << a << ", q = " << q;
      EXPECT_TRUE(s.positive_definite);
      EXPECT_TRUE(s.accurate);
    }
  }
}

TEST(LyapunovClosedForm, DiagonalAGivesEntrywiseQuotients) {
  // A = diag(a): (a_i + a_j) P_ij = −Q_ij. The Schur form of a diagonal matrix is itself with
  // U a signed permutation, so each entry is one quotient: a few ulps of the largest entry.
  const Eigen::Vector4d a(-0.5, -1.0, -4.0, -10.0);
  const Eigen::MatrixXd A = a.asDiagonal();
  Eigen::MatrixXd Q(4, 4);
  Q << 4.0, 1.0, -0.5, 0.2,  //
      1.0, 3.0, 0.4, 0.0,    //
      -0.5, 0.4, 2.0, -0.3,  //
      0.2, 0.0, -0.3, 1.0;
  Eigen::MatrixXd want(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) want(i, j) = -Q(i, j) / (a(i) + a(j));
  const LyapunovSolution s = solve_lyapunov(A, Q);
  EXPECT_LE((s.P - want).cwiseAbs().maxCoeff(), 8 * kEps * want.cwiseAbs().maxCoeff());
}

// ---- (c) Random Hurwitz matrices ------------------------------------------------------------

class RandomHurwitz : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    const int n = GetParam();
    Uniform u(1000u + static_cast<std::uint32_t>(n));  // one fixed seed per size
    A = random_hurwitz(u, n);
    Q = random_spd(u, n);
  }
  Eigen::MatrixXd A, Q;
};

TEST_P(RandomHurwitz, ResidualIsWithinBackwardStableBound) {
  const LyapunovSolution s = solve_lyapunov(A, Q);
  const double r = relative_residual(A, s.P, Q);
  EXPECT_LE(r, residual_bound(A, s.P, Q));
  // The solver's own report must agree with the independent evaluation up to the rounding of
  // the residual evaluation itself (same O(n ε ‖A‖‖P‖/‖Q‖) size).
  EXPECT_NEAR(s.relative_residual, r, residual_bound(A, s.P, Q));
  EXPECT_TRUE(s.accurate);
}

TEST_P(RandomHurwitz, SolutionIsExactlySymmetric) {
  // The result is symmetrised as ½(P + Pᵀ); floating-point addition commutes, so exactly.
  const LyapunovSolution s = solve_lyapunov(A, Q);
  EXPECT_EQ((s.P - s.P.transpose()).cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(RandomHurwitz, SolutionIsPositiveDefiniteForSpdQ) {
  // P = ∫ e^{Aᵀt} Q e^{At} dt and ‖e^{At}x‖ ≥ e^{−‖A‖₂t}‖x‖ give the independent bound
  // λmin(P) ≥ λmin(Q)/(2‖A‖₂). The computed eigenvalue carries an error ≤ c n ε ‖P‖, far below
  // this bound (which is ≥ 0.1/(2·‖A‖₂) ≈ 0.005 here).
  const LyapunovSolution s = solve_lyapunov(A, Q);
  const double lmin_Q =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues()(0);
  const double normA2 = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
  EXPECT_TRUE(s.positive_definite);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(s.P).info(), Eigen::Success);
  EXPECT_GE(s.lambda_min, lmin_Q / (2.0 * normA2) * (1.0 - 1e-10));
  EXPECT_LE(s.lambda_min, s.lambda_max);
}

// The n²×n² Kronecker solve is run for n ≤ 8 only (a 64×64 dense LU).
class RandomHurwitzSmall : public RandomHurwitz {};

TEST_P(RandomHurwitzSmall, AgreesWithKroneckerSolve) {
  const int n = GetParam();
  const Eigen::MatrixXd K = kronecker_operator(A);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), Q.size());
  const Eigen::VectorXd p = K.fullPivLu().solve(-q);
  const Eigen::MatrixXd P_kron = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  const Eigen::MatrixXd P = solve_lyapunov(A, Q).P;
  // Both solves are backward stable (residual O(n² ε ‖K‖‖p‖) for the LU of the n²×n² system),
  // so each forward error is ≤ κ₂(K)·(that backward error); 16·n²·ε·κ₂(K) covers both with a
  // constant of a few for each. Measured: ≤ 0.27·n²·ε·κ₂(K) for n = 2…8.
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(K).singularValues();
  const double kappa = sv(0) / sv(sv.size() - 1);
  EXPECT_LE((P - P_kron).norm() / P_kron.norm(), 16.0 * n * n * kEps * kappa)
      << "kappa(K) = " << kappa;
}

TEST_P(RandomHurwitz, OneFactorisationSolvesManyRightHandSides) {
  // One LyapunovSolver, three right-hand sides Q, Q2 and Q + 2Q2.
  const int n = GetParam();
  Uniform u(77u + static_cast<std::uint32_t>(n));
  const Eigen::MatrixXd Q2 = random_spd(u, n);
  const LyapunovSolver solver(A);
  EXPECT_EQ(solver.size(), n);
  const Eigen::MatrixXd P1 = solver.solve(Q), P2 = solver.solve(Q2);
  const Eigen::MatrixXd P12 = solver.solve(Q + 2.0 * Q2);
  // Linearity: the residual of P1 + 2P2 for Q + 2Q2 is R1 + 2R2, so it is bounded by
  // c n ε ‖A‖(‖P1‖ + 2‖P2‖) ≤ √2 · c n ε ‖A‖‖P1 + 2P2‖ (P1, P2 are positive semidefinite, so
  // ‖X + Y‖_F² ≥ ‖X‖_F² + ‖Y‖_F² ≥ (‖X‖_F + ‖Y‖_F)²/2).
  const Eigen::MatrixXd Qc = Q + 2.0 * Q2;
  EXPECT_LE(relative_residual(A, P1 + 2.0 * P2, Qc),
            std::sqrt(2.0) * residual_bound(A, P1 + 2.0 * P2, Qc));
  EXPECT_LE(relative_residual(A, P12, Qc), residual_bound(A, P12, Qc));
}

INSTANTIATE_TEST_SUITE_P(Sizes2To12, RandomHurwitz, ::testing::Range(2, 13));
INSTANTIATE_TEST_SUITE_P(Sizes2To8, RandomHurwitzSmall, ::testing::Range(2, 9));

// ---- (d) Ill-conditioned cases --------------------------------------------------------------

TEST(LyapunovIllConditioned, EigenvaluesSpreadOverSixDecadesKeepSmallResidual) {
  // A = V diag(−10^{−3…3}) V⁻¹ with V = orthogonal·(I + 0.3·random): non-normal, κ(V) = O(10).
  const int n = 10;
  Uniform u(4242u);
  const Eigen::MatrixXd Qr = Eigen::HouseholderQR<Eigen::MatrixXd>(u.matrix(n, n)).householderQ();
  const Eigen::MatrixXd V = Qr * (Eigen::MatrixXd::Identity(n, n) + 0.3 * u.matrix(n, n));
  Eigen::VectorXd lam(n);
  for (int k = 0; k < n; ++k) lam(k) = -std::pow(10.0, -3.0 + 6.0 * k / (n - 1));
  const Eigen::MatrixXd A = V * lam.asDiagonal() * V.inverse();
  const Eigen::MatrixXd Q = random_spd(u, n);
  const LyapunovSolution s = solve_lyapunov(A, Q);
  EXPECT_LE(relative_residual(A, s.P, Q), residual_bound(A, s.P, Q));
  // ‖P‖ ≈ ‖Q‖/(2·1e-3)·κ(V)² is large; the equation is still solved to its conditioning.
  EXPECT_TRUE(s.positive_definite);
}

TEST(LyapunovIllConditioned, StronglyNonNormalTriangularKeepsSmallResidual) {
  // Upper triangular, eigenvalues −1…−8 on the diagonal, off-diagonal entries up to 100:
  // ‖A‖/|λ| ~ 1e2 and the departure from normality makes ‖P‖ huge (~1e10·‖Q‖).
  const int n = 8;
  Uniform u(9001u);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = -(i + 1.0);
    for (int j = i + 1; j < n; ++j) A(i, j) = 100.0 * u();
  }
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  const LyapunovSolution s = solve_lyapunov(A, Q);
  EXPECT_GT(s.P.norm(), 1e4 * Q.norm()) << "the case is meant to be ill-conditioned";
  EXPECT_LE(relative_residual(A, s.P, Q), residual_bound(A, s.P, Q));
}

// ---- (e) The shift ------------------------------------------------------------------------------

TEST(LyapunovShift, ShiftedDiagonalMatchesClosedForm) {
  // (A + βI)ᵀP + P(A + βI) = −Q with A = diag(a): P_ij = −Q_ij/(a_i + a_j + 2β).
  const Eigen::Vector3d a(-1.0, -2.5, -6.0);
  const double beta = 0.75;
  Eigen::MatrixXd Q(3, 3);
  Q << 2.0, 0.5, -1.0, 0.5, 1.0, 0.25, -1.0, 0.25, 3.0;
  const Eigen::MatrixXd P = LyapunovSolver(a.asDiagonal()).solve(Q, beta);
  Eigen::MatrixXd want(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) want(i, j) = -Q(i, j) / (a(i) + a(j) + 2.0 * beta);
  EXPECT_LE((P - want).cwiseAbs().maxCoeff(), 8 * kEps * want.cwiseAbs().maxCoeff());
}

TEST(LyapunovShift, ShiftEqualsSolvingForShiftedMatrix) {
  const int n = 6;
  Uniform u(314u);
  const Eigen::MatrixXd A = random_hurwitz(u, n);
  const Eigen::MatrixXd Q = random_spd(u, n);
  // Re λ(A) ∈ [−2ρ − ½, −½] with ρ ≈ 1.4: β = 0.2 keeps A + βI Hurwitz, β = 5 makes it
  // anti-stable; every λ_i + conj λ_j + 2β stays away from zero, so each equation is regular.
  for (double beta : {-0.3, 0.0, 0.2, 5.0}) {
    const Eigen::MatrixXd As = A + beta * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd P_shift = LyapunovSolver(A).solve(Q, beta);
    const Eigen::MatrixXd P_direct = LyapunovSolver(As).solve(Q);
    // Both are backward-stable solves of the same equation; their difference is bounded by
    // the conditioning κ₂ of the Kronecker operator of A + βI times their backward errors.
    const Eigen::VectorXd sv =
        Eigen::JacobiSVD<Eigen::MatrixXd>(kronecker_operator(As)).singularValues();
    const double kappa = sv(0) / sv(sv.size() - 1);
    EXPECT_LE((P_shift - P_direct).norm() / P_direct.norm(), 16.0 * n * n * kEps * kappa)
        << "beta = " << beta;
    EXPECT_LE(relative_residual(As, P_shift, Q), residual_bound(As, P_shift, Q))
        << "beta = " << beta;
  }
}

TEST(LyapunovShift, ShiftMakingTheEquationSingularThrows) {
  // λ = −1 and β = 1: λ + conj λ + 2β = 0 exactly.
  const LyapunovSolver solver(Eigen::Vector2d(-1.0, -3.0).asDiagonal().toDenseMatrix());
  expect_error_subject([&] { (void)solver.solve(Eigen::MatrixXd::Identity(2, 2), 1.0); }, "A");
}

// ---- (f) Errors ---------------------------------------------------------------------------------

TEST(LyapunovErrors, EigenvaluesLambdaAndMinusLambdaThrow) {
  // diag(1, −1): λ_1 + λ_2 = 0 exactly.
  expect_error_subject(
      [] { (void)solve_lyapunov(Eigen::Vector2d(1.0, -1.0).asDiagonal().toDenseMatrix(),
                                Eigen::MatrixXd::Identity(2, 2)); },
      "A");
}

TEST(LyapunovErrors, NonDiagonalMatrixWithOppositeEigenvaluesThrows) {
  // [[0, 1], [1, 0]] has eigenvalues ±1; the computed Schur form gives λ_1 + λ_2 at rounding
  // level, below the solver's 64·n·ε·‖A‖ singularity threshold.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, 1.0, 0.0;
  expect_error_subject([&] { (void)solve_lyapunov(A, Eigen::MatrixXd::Identity(2, 2)); }, "A");
}

TEST(LyapunovErrors, ZeroEigenvalueThrows) {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, -2.0;  // eigenvalues 0 and −2
  expect_error_subject([&] { (void)solve_lyapunov(A, Eigen::MatrixXd::Identity(2, 2)); }, "A");
}

TEST(LyapunovErrors, NonSymmetricQThrowsNamingQ) {
  Eigen::MatrixXd Q(2, 2);
  Q << 1.0, 0.5, 0.4, 1.0;
  expect_error_subject([&] { (void)solve_lyapunov(-Eigen::MatrixXd::Identity(2, 2), Q); }, "Q");
}

TEST(LyapunovErrors, WrongShapeOfQThrowsNamingQ) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  expect_error_subject([&] { (void)solve_lyapunov(A, Eigen::MatrixXd::Identity(3, 3)); }, "Q");
  expect_error_subject([&] { (void)LyapunovSolver(A).solve(Eigen::MatrixXd::Identity(2, 3)); },
                       "Q");
}

TEST(LyapunovErrors, NonSquareAThrowsNamingA) {
  expect_error_subject([] { (void)LyapunovSolver(Eigen::MatrixXd::Zero(2, 3)); }, "A");
}

TEST(LyapunovErrors, NonFiniteQThrowsNamingQ) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  Q(1, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_error_subject([&] { (void)solve_lyapunov(-Eigen::MatrixXd::Identity(2, 2), Q); }, "Q");
}

}  // namespace
}  // namespace l1andi::lti
