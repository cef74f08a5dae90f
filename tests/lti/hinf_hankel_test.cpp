// H∞ norm (frequency sweep) and Hankel singular values: closed forms, and the norm inequalities
//   σ_1 ≤ ‖H‖∞ ≤ ‖h‖₁ ≤ 2 Σσ_i ≤ 2n σ_1      (SISO, strictly proper; Glover, Curtain & Partington,
//                                               SIAM J. Control Optim. 26(4), 1988)
// checked on the certified side of every computed quantity.
#include "l1andi/lti/hinf_norm.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "l1andi/lti/l1_norm.hpp"
#include "support/testing.hpp"

namespace l1andi::lti {
namespace {

using l1andi::testing::expect_error_subject;
using l1andi::testing::second_order;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

StateSpace first_order(double a, double b = 1.0, double c = 1.0) {
  return StateSpace(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, b),
                    Eigen::MatrixXd::Constant(1, 1, c));
}

// ---- H∞ closed forms ------------------------------------------------------------------------

TEST(HinfNorm, FirstOrderPeaksAtZeroFrequencyWithOneOverA) {
  for (double a : {0.02, 1.0, 3.0, 250.0}) {
    const HinfResult r = hinf_norm(first_order(a));
    // ω = 0 is a grid point; |1/(0 + a)| from a 1×1 LU is 1/a to one rounding.
    EXPECT_NEAR(r.value, 1.0 / a, 2 * kEps / a) << "a = " << a;
    // |H(jω)|² = 1/(a² + ω²) is flat at 0: frequencies below √ε·a give the same value in double,
    // so the reported peak frequency may move off 0 by at most about that much.
    EXPECT_LE(r.peak_frequency_rad_s, 1e-7 * a) << "a = " << a;
    EXPECT_GT(r.evaluations, 0);
  }
}

class SecondOrderPeak : public ::testing::TestWithParam<double> {};

TEST_P(SecondOrderPeak, ValueIsOneOverTwoZetaRootOneMinusZetaSquared) {
  const double zeta = GetParam(), wn = 3.0;
  const double want = 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
  const HinfResult r = hinf_norm(second_order(zeta, wn));
  // At a smooth maximum the value error is second order in the frequency error, so the
  // golden-section search (bracket shrunk to 1e-13 relative) gets the value to rounding level:
  // a few n ε κ(jωI − A) with κ ~ 1/ζ ≤ 50 here (measured ≤ 4.3e-16). 1e-12 is a wide margin. The sweep is a
  // lower bound of the supremum, so it may not exceed the truth beyond that rounding either.
  EXPECT_NEAR(r.value, want, 1e-12 * want) << "zeta = " << zeta;
  EXPECT_LE(r.value, want * (1.0 + 1e-13)) << "zeta = " << zeta;
}

TEST_P(SecondOrderPeak, PeakFrequencyIsOmegaNRootOneMinusTwoZetaSquared) {
  const double zeta = GetParam(), wn = 3.0;
  const double want = wn * std::sqrt(1.0 - 2.0 * zeta * zeta);
  const HinfResult r = hinf_norm(second_order(zeta, wn));
  // Near the peak |H| ≈ |H|max (1 − k δ²), δ = relative frequency error, with
  // k = (1 − 2ζ²)²/(2ζ²(1 − ζ²)) ≥ 0.05 for ζ ≤ 0.65. Values within a few ε of the maximum are
  // indistinguishable, so the location is determined only to δ ~ √(4ε/k) ≤ 1.4e-7; 1e-6 is a
  // margin of 7 at ζ = 0.65 (measured errors ≤ 7e-9) and far below the 60-per-decade grid
  // spacing (~4 %), so a peak taken from the grid without refinement fails.
  EXPECT_NEAR(r.peak_frequency_rad_s, want, 1e-6 * want) << "zeta = " << zeta;
}

// ζ < 1/√2 ≈ 0.707: a resonant peak exists.
INSTANTIATE_TEST_SUITE_P(Damping, SecondOrderPeak, ::testing::Values(0.02, 0.1, 0.3, 0.5, 0.65));

TEST(HinfNorm, PureFeedthroughIsLargestSingularValueOfD) {
  // Rank one: D = u vᵀ with u = (1, 2, 0), v = (1, 2) → σ_max = |u||v| = √5·√5 = 5.
  Eigen::MatrixXd D(3, 2);
  D << 1.0, 2.0, 2.0, 4.0, 0.0, 0.0;
  const HinfResult r = hinf_norm(StateSpace::gain(D));
  EXPECT_NEAR(r.value, 5.0, 8 * kEps * 5.0);  // Jacobi SVD of a 3×2: a few ulps
  EXPECT_EQ(r.peak_frequency_rad_s, kInf);
}

TEST(HinfNorm, FeedthroughWinsAtInfiniteFrequency) {
  // H(s) = 2 − 1/(s + 1) = (2s + 1)/(s + 1): |H(jω)|² = (4ω² + 1)/(ω² + 1) rises from 1 at ω = 0
  // to its supremum 2 as ω → ∞, attained only by D.
  const StateSpace sys(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1),
                       Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 2.0));
  const HinfResult r = hinf_norm(sys);
  EXPECT_NEAR(r.value, 2.0, 4 * kEps * 2.0);  // |D| with D = 2 through a 1×1 SVD
  EXPECT_EQ(r.peak_frequency_rad_s, kInf);
}

TEST(HinfNorm, MimoRowSumPeakIsBelowCertifiedL1Norm) {
  // |H_ij(jω)| ≤ ∫|h_ij| for every ω, so max_i sup_ω Σ_j |H_ij(jω)| ≤ ‖H‖_L1 ≤ l1.upper; the
  // allowance 1e-12 covers the rounding of the frequency response (n ε κ ~ 1e-14).
  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3), D(2, 2);
  A << -1.0, 2.0, 0.0, -2.0, -1.0, 0.5, 0.0, 0.0, -4.0;
  B << 1.0, 0.0, 0.5, -1.0, 0.0, 2.0;
  C << 1.0, -1.0, 0.0, 0.0, 0.5, 1.0;
  D << 0.1, 0.0, 0.0, -0.2;
  const StateSpace sys(A, B, C, D);
  const HinfResult h = hinf_norm(sys);
  const L1NormResult l1 = l1_norm(sys);
  EXPECT_LE(h.row_sum_peak, l1.upper * (1.0 + 1e-12));
  EXPECT_LE(h.entry_peak, h.row_sum_peak * (1.0 + 1e-15));  // an entry is part of its row sum
  EXPECT_LE(h.value, h.row_sum_peak * std::sqrt(2.0) * (1.0 + 1e-12));  // σmax ≤ √m·max row sum
}

TEST(HinfNorm, UnstableSystemThrowsNamingA) {
  expect_error_subject([] { (void)hinf_norm(first_order(-0.1)); }, "A");  // pole at +0.1
}

TEST(HinfNorm, MarginallyStableSystemThrowsNamingA) {
  expect_error_subject([] { (void)hinf_norm(first_order(0.0)); }, "A");  // integrator 1/s
}

// ---- Hankel singular values -------------------------------------------------------------------

TEST(HankelSingularValues, FirstOrderIsBCOverTwoA) {
  // W_c = b²/(2a), W_o = c²/(2a): σ = |bc|/(2a). Two scalar Lyapunov solves and a square root.
  for (auto [a, b, c] : {std::tuple{1.0, 1.0, 1.0}, std::tuple{0.25, 2.0, -3.0},
                         std::tuple{40.0, 0.5, 0.1}}) {
    const Eigen::VectorXd s = hankel_singular_values(first_order(a, b, c));
    ASSERT_EQ(s.size(), 1);
    const double want = std::abs(b * c) / (2.0 * a);
    EXPECT_NEAR(s(0), want, 8 * kEps * want) << "a = " << a;
  }
}

TEST(HankelSingularValues, BalancedDiagonalSystemGivesBSquaredOverTwoA) {
  // A = −diag(1, 4), B = C = diag(2, 3): W_c = W_o = diag(b_i²/(2a_i)) = diag(2, 9/8), balanced,
  // σ = (2, 1.125) sorted descending.
  Eigen::MatrixXd A = Eigen::Vector2d(-1.0, -4.0).asDiagonal();
  Eigen::MatrixXd B = Eigen::Vector2d(2.0, 3.0).asDiagonal();
  const Eigen::VectorXd s = hankel_singular_values(StateSpace(A, B, B));
  ASSERT_EQ(s.size(), 2);
  EXPECT_NEAR(s(0), 2.0, 16 * kEps * 2.0);
  EXPECT_NEAR(s(1), 1.125, 16 * kEps * 2.0);
}

TEST(HankelSingularValues, SumOfTwoFirstOrderModesMatchesHandComputation) {
  // H(s) = 1/(s + 1) + 1/(s + 2): A = −diag(1, 2), B = (1, 1)ᵀ, C = (1, 1).
  // W_c = W_o = W = [[1/2, 1/3], [1/3, 1/4]], so σ_i = λ_i(W) (W is SPD):
  // tr W = 3/4, det W = 1/72 → λ = (9 ± √73)/24.
  const StateSpace sys(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                       Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2));
  const Eigen::VectorXd s = hankel_singular_values(sys);
  ASSERT_EQ(s.size(), 2);
  const double s1 = (9.0 + std::sqrt(73.0)) / 24.0, s2 = (9.0 - std::sqrt(73.0)) / 24.0;
  // σ² = λ(Sᵀ W_o S) carries an absolute error ~ c ε σ_1², so σ_i carries a relative error
  // ~ c ε (σ_1/σ_i)²/2; with c = 64 that is ≤ 1e-11 for σ_2 (σ_1/σ_2 ≈ 38).
  EXPECT_NEAR(s(0), s1, 64 * kEps * s1);
  EXPECT_NEAR(s(1), s2, 64 * kEps * s1 * s1 / s2);
}

TEST(HankelSingularValues, UnstableSystemThrowsNamingA) {
  expect_error_subject([] { (void)hankel_singular_values(first_order(-1.0)); }, "A");
}

// ---- Norm inequalities on random SISO systems ---------------------------------------------------

// Uniform on [−1, 1) from the raw 32-bit output of mt19937 (portable across standard libraries).
double uniform(std::mt19937& g) { return (static_cast<double>(g()) + 0.5) / 2147483648.0 - 1.0; }

struct SisoCase {
  int order = 0;
  std::uint32_t seed = 0;
  Eigen::VectorXd hankel;
  HinfResult hinf;
  L1NormResult l1;
};

// 24 systems: orders 1..8, three fixed seeds each (case k has order k/3 + 1). A = M − (ρ(M) +
// 0.3)I (Hurwitz, with lightly damped complex modes), B and C uniform, D = 0 (the inequalities
// are for the impulse response h = C e^{At} B). Each case is computed once per process, on first
// use (ctest runs every test in its own process, so only the cases used are computed).
constexpr int kSisoCases = 24;

SisoCase make_siso_case(int index) {
  SisoCase c;
  c.order = index / 3 + 1;
  c.seed = 500u + static_cast<std::uint32_t>(index);
  const int n = c.order;
  std::mt19937 g(c.seed);
  Eigen::MatrixXd M(n, n), B(n, 1), C(1, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) M(i, j) = uniform(g);
  for (int i = 0; i < n; ++i) B(i, 0) = uniform(g);
  for (int i = 0; i < n; ++i) C(0, i) = uniform(g);
  const double rho =
      Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
  const StateSpace sys(M - (rho + 0.3) * Eigen::MatrixXd::Identity(n, n), B, C);
  c.hankel = hankel_singular_values(sys);
  c.hinf = hinf_norm(sys);
  c.l1 = l1_norm(sys);
  return c;
}

const SisoCase& siso_case(int index) {
  static std::map<int, SisoCase> cache;
  auto it = cache.find(index);
  if (it == cache.end()) it = cache.emplace(index, make_siso_case(index)).first;
  return it->second;
}

class SisoInequalities : public ::testing::TestWithParam<int> {
 protected:
  const SisoCase& sys() const { return siso_case(GetParam()); }
};

// Tolerances: the L1 enclosure is certified including rounding; the H∞ sweep values and the
// Hankel values are ordinary floating-point results with relative errors ~ n ε κ ≲ 1e-13 for
// these well-conditioned systems. 1e-12 (sweep) and 1e-10 (Hankel, whose small σ_i have larger
// relative errors but enter the sums only additively) cover that rounding; a violated inequality
// would show as an O(1) relative excess.

TEST_P(SisoInequalities, HinfIsBelowCertifiedUpperL1Norm) {
  const SisoCase& c = sys();
  EXPECT_LE(c.hinf.value, c.l1.upper * (1.0 + 1e-12)) << "order " << c.order << " seed " << c.seed;
}

TEST_P(SisoInequalities, CertifiedLowerL1NormIsBelowTwiceHankelSum) {
  const SisoCase& c = sys();
  EXPECT_LE(c.l1.lower, 2.0 * c.hankel.sum() * (1.0 + 1e-10))
      << "order " << c.order << " seed " << c.seed;
}

TEST_P(SisoInequalities, TwiceHankelSumIsBelowTwoNTimesLargest) {
  // Holds for the computed values themselves (sorted descending); nε covers the summation.
  const SisoCase& c = sys();
  ASSERT_EQ(c.hankel.size(), c.order);
  const double n = c.order;
  EXPECT_LE(2.0 * c.hankel.sum(), 2.0 * n * c.hankel(0) * (1.0 + n * kEps));
  for (Eigen::Index i = 1; i < c.hankel.size(); ++i) EXPECT_LE(c.hankel(i), c.hankel(i - 1));
}

TEST_P(SisoInequalities, LargestHankelValueIsBelowCertifiedUpperL1Norm) {
  const SisoCase& c = sys();
  EXPECT_LE(c.hankel(0), c.l1.upper * (1.0 + 1e-10)) << "order " << c.order << " seed " << c.seed;
}

TEST_P(SisoInequalities, LargestHankelValueIsBelowSweptHinf) {
  // σ_1 ≤ ‖H‖∞. The sweep is only a lower bound of ‖H‖∞, so this also checks that the sweep
  // does not miss the peak by more than the 1e-10 allowance.
  const SisoCase& c = sys();
  EXPECT_LE(c.hankel(0), c.hinf.value * (1.0 + 1e-10)) << "order " << c.order << " seed " << c.seed;
}

INSTANTIATE_TEST_SUITE_P(Orders1To8, SisoInequalities, ::testing::Range(0, kSisoCases));

}  // namespace
}  // namespace l1andi::lti
