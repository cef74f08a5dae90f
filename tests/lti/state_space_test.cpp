// StateSpace: validation, frequency response against closed forms, and the interconnections
// (series, parallel, append, scaled) against the algebra of their transfer matrices.
#include "l1andi/lti/state_space.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "support/testing.hpp"

namespace l1andi::lti {
namespace {

using l1andi::testing::expect_error_subject;

using cd = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Evaluation points: on the imaginary axis, in the right half plane and in the left half plane
// (away from the poles of the test systems, which are all at Re s ≤ −0.5 with |Im s| ≤ 3).
const std::vector<cd> kPoints{cd(0.0, 0.0), cd(0.0, 0.7), cd(0.0, 25.0), cd(0.3, 1.0),
                              cd(2.0, -3.0), cd(-0.2, 4.0)};

// The parts below have modest sizes (n ≤ 3) and poles at distance ≥ 0.5 from every point of
// kPoints, so κ(sI − A) is O(10) and each evaluation (PartialPivLU, backward stable) carries a
// relative error of a few n·ε·κ ≈ 1e-14. A composite of two parts carries the errors of both
// parts plus its own, so 1e-12 relative to the natural scale of the expected value (|H2||H1|
// for a product, |Ha| + |Hb| for a sum: cancellation in the sum is not the method's error) is a
// margin of ~100 over the expected rounding while still catching any wrong block (an error in
// a block is O(1) relative).
constexpr double kCompositeTol = 1e-12;

// Stable SISO/MIMO parts with feedthrough (poles: −1, −0.5±2j, −3; −2, −0.8±3j).
StateSpace part_a() {  // 2 outputs, 1 input, 3 states
  Eigen::MatrixXd A(3, 3), B(3, 1), C(2, 3), D(2, 1);
  A << -1.0, 0.4, 0.0,  //
      0.0, -0.5, 2.0,   //
      0.0, -2.0, -0.5;
  B << 1.0, -0.5, 2.0;
  C << 1.0, 0.0, -1.0,  //
      0.3, 2.0, 0.5;
  D << 0.25, -1.5;
  return StateSpace(A, B, C, D);
}

StateSpace part_b() {  // 3 outputs, 2 inputs, 2 states
  Eigen::MatrixXd A(2, 2), B(2, 2), C(3, 2), D(3, 2);
  A << -2.0, 1.0,  //
      0.0, -3.0;
  B << 1.0, 0.5,  //
      -1.0, 2.0;
  C << 1.0, 1.0,  //
      0.0, -2.0,  //
      0.7, 0.1;
  D << 0.5, 0.0,  //
      -1.0, 2.0,  //
      0.0, 0.3;
  return StateSpace(A, B, C, D);
}

StateSpace part_c() {  // 2 outputs, 1 input, 2 states: same input/output counts as part_a
  Eigen::MatrixXd A(2, 2), B(2, 1), C(2, 2), D(2, 1);
  A << -0.8, 3.0,  //
      -3.0, -0.8;
  B << 0.0, 1.0;
  C << 2.0, -1.0,  //
      0.5, 0.5;
  D << -0.75, 0.0;
  return StateSpace(A, B, C, D);
}

double rel_diff(const Eigen::MatrixXcd& got, const Eigen::MatrixXcd& want, double scale) {
  return (got - want).norm() / scale;
}

// ---- Validation ---------------------------------------------------------------------------

TEST(StateSpaceValidation, NonSquareAIsRejectedNamingA) {
  expect_error_subject(
      [] { StateSpace(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1),
                      Eigen::MatrixXd::Zero(1, 3)); },
      "A");
}

TEST(StateSpaceValidation, WrongRowCountOfBIsRejectedNamingB) {
  expect_error_subject(
      [] { StateSpace(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(3, 1),
                      Eigen::MatrixXd::Zero(1, 2)); },
      "B");
}

TEST(StateSpaceValidation, WrongColumnCountOfCIsRejectedNamingC) {
  expect_error_subject(
      [] { StateSpace(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1),
                      Eigen::MatrixXd::Zero(1, 3)); },
      "C");
}

TEST(StateSpaceValidation, WrongShapeOfDIsRejectedNamingD) {
  // D must be outputs × inputs = 1×1; both a wrong row count and a wrong column count fail.
  for (auto [r, c] : {std::pair{2, 1}, std::pair{1, 2}, std::pair{0, 0}}) {
    expect_error_subject(
        [r = r, c = c] {
          StateSpace(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1),
                     Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(r, c));
        },
        "D");
  }
}

TEST(StateSpaceValidation, NonFiniteEntryIsRejectedNamingTheMatrix) {
  for (double bad : {kNaN, kInf, -kInf}) {
    const std::vector<std::string> names{"A", "B", "C", "D"};
    for (std::size_t k = 0; k < names.size(); ++k) {
      Eigen::MatrixXd M[4] = {-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                              Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1)};
      M[k](M[k].rows() - 1, M[k].cols() - 1) = bad;
      SCOPED_TRACE(names[k] + " holding " + std::to_string(bad));
      expect_error_subject([&] { StateSpace(M[0], M[1], M[2], M[3]); }, names[k]);
    }
  }
}

TEST(StateSpaceValidation, ThreeMatrixConstructorHasZeroFeedthroughOfTheRightShape) {
  const StateSpace sys(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 3),
                       Eigen::MatrixXd::Ones(4, 2));
  EXPECT_EQ(sys.D().rows(), 4);
  EXPECT_EQ(sys.D().cols(), 3);
  EXPECT_EQ(sys.D().cwiseAbs().maxCoeff(), 0.0);
}

// ---- Frequency response against closed forms ---------------------------------------------

TEST(StateSpaceResponse, FirstOrderMatchesClosedForm) {
  // H(s) = b c/(s + a) + d. One LU of a 1×1 "matrix" and a few operations: a few ulps.
  const double a = 2.5, b = 3.0, c = -0.4, d = 0.1;
  const StateSpace sys(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, b),
                       Eigen::MatrixXd::Constant(1, 1, c), Eigen::MatrixXd::Constant(1, 1, d));
  for (double w : {0.0, 0.01, 1.0, 2.5, 100.0, 1e6}) {
    const cd want = b * c / (cd(0.0, w) + a) + d;
    const cd got = sys.frequency_response(w)(0, 0);
    EXPECT_LE(std::abs(got - want), 8 * kEps * (std::abs(b * c / a) + std::abs(d))) << "w = " << w;
  }
}

TEST(StateSpaceResponse, SecondOrderMatchesClosedForm) {
  // H(s) = ωn²/(s² + 2ζωn s + ωn²) in companion form. κ(jωI − A) ≤ ~(1 + ωn²)/min|jω − λ|
  // is O(100) here, so 1e-13 relative is a margin of ~10 over n·ε·κ.
  const double zeta = 0.2, wn = 3.0;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  B << 0.0, wn * wn;
  C << 1.0, 0.0;
  const StateSpace sys(A, B, C);
  for (double w : {0.0, 0.5, 2.8, 3.0, 10.0, 1e3}) {
    const cd s(0.0, w);
    const cd want = wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
    const cd got = sys.frequency_response(w)(0, 0);
    EXPECT_LE(std::abs(got - want), 1e-13 * std::abs(want)) << "w = " << w;
  }
}

TEST(StateSpaceResponse, EvaluateOffTheAxisMatchesClosedForm) {
  // Same system as above at complex s, including the left half plane.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0.0, 1.0, -4.0, -1.0;  // s² + s + 4
  B << 0.0, 1.0;
  C << 3.0, 1.0;  // numerator s + 3
  D << 0.5;
  const StateSpace sys(A, B, C, D);
  for (const cd& s : kPoints) {
    const cd want = (s + 3.0) / (s * s + s + 4.0) + 0.5;
    EXPECT_LE(std::abs(sys.evaluate(s)(0, 0) - want), 1e-13 * std::abs(want)) << s;
  }
}

TEST(StateSpaceResponse, PureGainIsItsFeedthroughAtEveryFrequency) {
  Eigen::MatrixXd D(2, 3);
  D << 1.0, -2.0, 0.5, 0.0, 3.0, -1.0;
  const StateSpace g = StateSpace::gain(D);
  EXPECT_EQ(g.states(), 0);
  EXPECT_EQ(g.inputs(), 3);
  EXPECT_EQ(g.outputs(), 2);
  for (const cd& s : kPoints) {
    // No arithmetic at all: the cast of D, exactly.
    EXPECT_EQ((g.evaluate(s) - D.cast<cd>()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(StateSpaceResponse, EvaluateAtARealEigenvalueThrows) {
  const StateSpace sys(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                       Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2));
  expect_error_subject([&] { (void)sys.evaluate(cd(-2.0, 0.0)); }, "A");
}

TEST(StateSpaceResponse, FrequencyResponseAtAnImaginaryEigenvalueThrows) {
  // A = [[0, 2], [−2, 0]] has eigenvalues ±2j; 2jI − A is exactly singular in floating point
  // (all entries are powers of two), so the LU has an exactly zero pivot.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 2.0, -2.0, 0.0;
  const StateSpace sys(A, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2));
  expect_error_subject([&] { (void)sys.frequency_response(2.0); }, "A");
  expect_error_subject([&] { (void)sys.frequency_response(-2.0); }, "A");
}

// ---- Interconnections ---------------------------------------------------------------------

TEST(StateSpaceInterconnection, SeriesResponseIsProductOfParts) {
  const StateSpace a = part_a(), b = part_b();  // a: 1→2, b: 2→3
  const StateSpace s = series(a, b);
  EXPECT_EQ(s.states(), 5);
  EXPECT_EQ(s.inputs(), 1);
  EXPECT_EQ(s.outputs(), 3);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p), Hb = b.evaluate(p);
    EXPECT_LE(rel_diff(s.evaluate(p), Hb * Ha, Hb.norm() * Ha.norm()), kCompositeTol) << p;
  }
}

TEST(StateSpaceInterconnection, SeriesWithPureGainOnEitherSideMultipliesByTheGain) {
  const StateSpace a = part_a();  // 1→2
  Eigen::MatrixXd K(3, 2);
  K << 1.0, 2.0, -0.5, 0.0, 4.0, -3.0;
  Eigen::MatrixXd L(1, 1);
  L << -2.5;
  const StateSpace after = series(a, StateSpace::gain(K));   // K·Ha
  const StateSpace before = series(StateSpace::gain(L), a);  // Ha·L
  EXPECT_EQ(after.states(), 3);
  EXPECT_EQ(before.states(), 3);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p);
    const Eigen::MatrixXcd Kc = K.cast<cd>(), Lc = L.cast<cd>();
    EXPECT_LE(rel_diff(after.evaluate(p), Kc * Ha, K.norm() * Ha.norm()), kCompositeTol) << p;
    EXPECT_LE(rel_diff(before.evaluate(p), Ha * Lc, L.norm() * Ha.norm()), kCompositeTol) << p;
  }
}

TEST(StateSpaceInterconnection, SeriesOfTwoGainsIsTheirProduct) {
  Eigen::MatrixXd K1(2, 1), K2(1, 2);
  K1 << 3.0, -1.0;
  K2 << 0.5, 2.0;
  const StateSpace s = series(StateSpace::gain(K1), StateSpace::gain(K2));
  EXPECT_EQ(s.states(), 0);
  // 3·0.5 + (−1)·2 = −0.5, exact in binary.
  EXPECT_EQ(s.evaluate(cd(1.0, 1.0))(0, 0), cd(-0.5, 0.0));
}

TEST(StateSpaceInterconnection, SeriesWithMismatchedSizesThrows) {
  // part_a has 2 outputs; part_c has 1 input.
  EXPECT_THROW((void)series(part_a(), part_c()), Error);
}

TEST(StateSpaceInterconnection, ParallelResponseIsSumOfParts) {
  const StateSpace a = part_a(), c = part_c();  // both 1→2
  const StateSpace s = parallel(a, c);
  EXPECT_EQ(s.states(), 5);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p), Hc = c.evaluate(p);
    EXPECT_LE(rel_diff(s.evaluate(p), Ha + Hc, Ha.norm() + Hc.norm()), kCompositeTol) << p;
  }
}

TEST(StateSpaceInterconnection, ParallelWithPureGainAddsTheGain) {
  const StateSpace a = part_a();
  Eigen::MatrixXd K(2, 1);
  K << -0.25, 1.5;  // cancels the feedthrough of part_a exactly
  const StateSpace s = parallel(a, StateSpace::gain(K));
  EXPECT_EQ(s.D().cwiseAbs().maxCoeff(), 0.0);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p);
    EXPECT_LE(rel_diff(s.evaluate(p), Ha + K.cast<cd>(), Ha.norm() + K.norm()), kCompositeTol)
        << p;
  }
}

TEST(StateSpaceInterconnection, ParallelWithMismatchedSizesThrows) {
  EXPECT_THROW((void)parallel(part_a(), part_b()), Error);
}

TEST(StateSpaceInterconnection, AppendResponseIsBlockDiagonalOfParts) {
  const StateSpace a = part_a(), b = part_b();  // 1→2 and 2→3
  const StateSpace s = append(a, b);
  ASSERT_EQ(s.inputs(), 3);
  ASSERT_EQ(s.outputs(), 5);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p), Hb = b.evaluate(p);
    Eigen::MatrixXcd want = Eigen::MatrixXcd::Zero(5, 3);
    want.topLeftCorner(2, 1) = Ha;
    want.bottomRightCorner(3, 2) = Hb;
    const Eigen::MatrixXcd got = s.evaluate(p);
    EXPECT_LE(rel_diff(got, want, Ha.norm() + Hb.norm()), kCompositeTol) << p;
    // The off-diagonal blocks are structurally zero: B and C are block diagonal, so exactly 0.
    EXPECT_EQ(got.topRightCorner(2, 2).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(got.bottomLeftCorner(3, 1).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(StateSpaceInterconnection, AppendWithPureGainKeepsTheGainBlock) {
  const StateSpace a = part_c();  // 1→2
  Eigen::MatrixXd K(1, 2);
  K << 2.0, -7.0;
  const StateSpace s = append(StateSpace::gain(K), a);
  ASSERT_EQ(s.inputs(), 3);
  ASSERT_EQ(s.outputs(), 3);
  EXPECT_EQ(s.states(), 2);
  for (const cd& p : kPoints) {
    const Eigen::MatrixXcd Ha = a.evaluate(p);
    Eigen::MatrixXcd want = Eigen::MatrixXcd::Zero(3, 3);
    want.topLeftCorner(1, 2) = K.cast<cd>();
    want.bottomRightCorner(2, 1) = Ha;
    EXPECT_LE(rel_diff(s.evaluate(p), want, Ha.norm() + K.norm()), kCompositeTol) << p;
  }
}

TEST(StateSpaceInterconnection, ScaledResponseIsScalarMultiple) {
  const StateSpace b = part_b();
  for (double k : {-3.0, 0.0, 0.125, 7.5}) {
    const StateSpace s = scaled(b, k);
    for (const cd& p : kPoints) {
      const Eigen::MatrixXcd Hb = b.evaluate(p);
      EXPECT_LE(rel_diff(s.evaluate(p), k * Hb, std::abs(k) * Hb.norm() + kEps), kCompositeTol)
          << "k = " << k << ", s = " << p;
    }
  }
}

// ---- Spectral abscissa --------------------------------------------------------------------

TEST(SpectralAbscissa, CompanionOfKnownPolynomialGivesLargestRealPart) {
  // (s + 1)(s² + 2s + 5) = s³ + 3s² + 7s + 5: roots −1 and −1 ± 2j, abscissa −1. The QR
  // iteration finds well-separated simple roots of this small companion matrix to ~10 ε·‖A‖.
  Eigen::MatrixXd A(3, 3);
  A << 0.0, 1.0, 0.0,  //
      0.0, 0.0, 1.0,   //
      -5.0, -7.0, -3.0;
  EXPECT_NEAR(spectral_abscissa(A), -1.0, 1e-13);
}

TEST(SpectralAbscissa, TriangularMatrixGivesLargestDiagonalEntry) {
  // Eigenvalues of a triangular matrix are its diagonal; the Schur form is the matrix itself.
  Eigen::MatrixXd A(3, 3);
  A << -3.0, 5.0, -1.0,  //
      0.0, 1.5, 2.0,     //
      0.0, 0.0, -0.2;
  EXPECT_NEAR(spectral_abscissa(A), 1.5, 8 * kEps * 5.0);
}

TEST(SpectralAbscissa, EmptyMatrixIsMinusInfinity) {
  EXPECT_EQ(spectral_abscissa(Eigen::MatrixXd(0, 0)), -kInf);
}

}  // namespace
}  // namespace l1andi::lti
