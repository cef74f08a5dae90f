// analysis::bound35, the one computation of bound (35), on hand-computed cases: its two results
// (Θ from the uncertainty bounds of Assumption 4, Θ from the controller's projection boxes) and
// analyse_l1_design's bound35 / bound35_paper, which are taken from it. The inputs are dyadic, so
// every Θ below is exact in binary and compared for equality; a bound is exact where Θ/(λmin(P)Γ)
// is a perfect square.
#include <gtest/gtest.h>

#include <cmath>

#include "l1andi/analysis/l1_design.hpp"

namespace l1andi::analysis {
namespace {

// λmin(P) = 1/4, λmax(P) = 1, λmin(Q) = 2 (λmax(P)/λmin(Q) = 1/2), Γ = 42.
Bound35Inputs base() {
  Bound35Inputs in;
  in.lambda_min_P = 0.25;
  in.lambda_max_P = 1.0;
  in.lambda_min_Q = 2.0;
  in.Gamma = 42.0;
  return in;
}

TEST(Bound35, FromTheUncertaintyBoundsIsThetaMimoAndThePaperForm) {
  Bound35Inputs in = base();
  // m = 3, λmin = 1/2, θ_b = 1/4, σ_b = 1/2, d_θ = 2, d_σ = 1: θ_b d_θ + σ_b d_σ = 1.
  in.uncertainty = {3.0, 0.5, 0.25, 0.5, 2.0, 1.0};
  const Bound35 b = bound35(in);
  // Θ_mimo = 3[(1/2)² + 4/16 + 4/4] + 4·3·(1/2)·1 = 4.5 + 6 = 10.5.
  ASSERT_TRUE(b.Theta_mimo.has_value());
  EXPECT_EQ(*b.Theta_mimo, 10.5);
  // Θ_paper (22) = 4(1 + 1/16 + 1/4 + (1/2)·1) = 7.25.
  EXPECT_EQ(*b.Theta_paper, 7.25);
  // (35): √(10.5/(0.25·42)) = 1; √(7.25/10.5).
  EXPECT_EQ(*b.from_uncertainty_bounds_rad_s, 1.0);
  EXPECT_DOUBLE_EQ(*b.from_uncertainty_bounds_paper_rad_s, std::sqrt(7.25 / 10.5));
  // No boxes given: no projection-box results.
  EXPECT_FALSE(b.Theta_projection_boxes.has_value());
  EXPECT_FALSE(b.from_projection_boxes_rad_s.has_value());
}

TEST(Bound35, FromTheProjectionBoxesIsTheSumOfSquaredWidthsPlusTheSigmaRateTerm) {
  Bound35Inputs in = base();
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  // Widths 1/2, 1 and 2 on 3 channels: Θ₀ = 3(1/4 + 1 + 4) = 15.75.
  in.boxes = {{0.5 * one, one, 0.1}, {-0.5 * one, 0.5 * one, 0.1}, {-one, one, 0.1}, 0.0};
  in.Gamma = 63.0;  // Θ₀/(λmin(P)Γ) = 15.75/15.75
  Bound35 b = bound35(in);
  EXPECT_EQ(*b.Theta_projection_boxes, 15.75);
  EXPECT_EQ(*b.Theta_projection_boxes_d_term, 0.0);
  EXPECT_EQ(*b.from_projection_boxes_rad_s, 1.0);
  EXPECT_FALSE(b.Theta_mimo.has_value());
  EXPECT_FALSE(b.from_uncertainty_bounds_rad_s.has_value());

  // d_σ = 1/4: 4·(1/2)·(|σ̄| summed = 3)·(1/4) = 1.5; √((15.75 + 1.5)/15.75).
  in.boxes->d_sigma = 0.25;
  b = bound35(in);
  EXPECT_EQ(*b.Theta_projection_boxes_d_term, 1.5);
  EXPECT_DOUBLE_EQ(*b.from_projection_boxes_rad_s, std::sqrt(17.25 / 15.75));

  // Without a rate the d term is 0 even where λmax(P)/λmin(Q) is not finite.
  in.boxes->d_sigma = 0.0;
  in.lambda_min_Q = 0.0;
  EXPECT_EQ(*bound35(in).from_projection_boxes_rad_s, 1.0);
}

TEST(Bound35, FactoredFormDividesBySqrtGammaAfterTheRoot) {
  Bound35Inputs in = base();
  in.uncertainty = {3.0, 0.5, 0.25, 0.5, 2.0, 1.0};
  in.factored_gamma = true;
  // √(10.5/0.25)/√42 = √42/√42 = 1.
  EXPECT_EQ(*bound35(in).from_uncertainty_bounds_rad_s, 1.0);
  // The tuner's former rounding, on an input where the two forms differ in the last bit.
  in.uncertainty = {3.0, 0.3, 0.1, 0.7, 0.3, 0.9};
  in.Gamma = 400.0;
  const Bound35 f = bound35(in);
  EXPECT_EQ(*f.from_uncertainty_bounds_rad_s,
            std::sqrt(*f.Theta_mimo / in.lambda_min_P) / std::sqrt(in.Gamma));
  in.factored_gamma = false;
  const Bound35 w = bound35(in);
  EXPECT_EQ(*w.from_uncertainty_bounds_rad_s,
            std::sqrt(*w.Theta_mimo / (in.lambda_min_P * in.Gamma)));
  EXPECT_NE(*f.from_uncertainty_bounds_rad_s, *w.from_uncertainty_bounds_rad_s);  // one ulp
  EXPECT_NEAR(*f.from_uncertainty_bounds_rad_s, *w.from_uncertainty_bounds_rad_s, 1e-16);
}

TEST(Bound35, BothSourcesAtOnceGiveTheirOwnResults) {
  Bound35Inputs in = base();
  in.uncertainty = {3.0, 0.5, 0.25, 0.5, 2.0, 1.0};
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  in.boxes = {{0.5 * one, one, 0.1}, {-0.5 * one, 0.5 * one, 0.1}, {-one, one, 0.1}, 0.0};
  const Bound35 b = bound35(in);
  EXPECT_EQ(*b.from_uncertainty_bounds_rad_s, 1.0);                           // Θ_mimo = 10.5
  EXPECT_DOUBLE_EQ(*b.from_projection_boxes_rad_s, std::sqrt(15.75 / 10.5));  // Θ₀ = 15.75
}

// analyse_l1_design takes its bound35 and bound35_paper from bound35() with the Lyapunov
// solution's λmin(P), λmax(P): for diagonal A_m = −diag(ω) and Q = diag(q), P = diag(q/(2ω)).
TEST(Bound35, AnalyseL1DesignReproducesTheClosedForm) {
  L1DesignInputs in;
  in.A_m = Eigen::Vector3d(-1.0, -2.0, -4.0).asDiagonal();
  in.G = Eigen::Matrix3d::Identity();
  in.K_D = 20.0;
  in.lambda_min = 0.5;
  in.Gamma = 3.0;
  in.Q = Eigen::Vector3d(1.0, 8.0, 4.0).asDiagonal();  // P = diag(1/2, 2, 1/2), λmin(Q) = 1
  in.theta_b = 0.25;
  in.sigma_b = 0.5;
  in.d_theta = 2.0;
  in.d_sigma = 1.0;
  const L1DesignAnalysis a = analyse_l1_design(in);
  // λmax(P)/λmin(Q) = 2: Θ_mimo = 3(1/4 + 1/4 + 1) + 4·3·2·1 = 28.5,
  // Θ_paper = 4(1 + 1/16 + 1/4 + 2) = 13.25; λmin(P)Γ = 1.5. The Lyapunov solver's P is exact to
  // rounding: a few ulps.
  constexpr double kTol = 1e-13;
  EXPECT_NEAR(a.Theta_mimo, 28.5, kTol * 28.5);
  EXPECT_NEAR(a.Theta_paper, 13.25, kTol * 13.25);
  EXPECT_NEAR(a.bound35, std::sqrt(28.5 / 1.5), kTol);
  EXPECT_NEAR(a.bound35_paper, std::sqrt(13.25 / 1.5), kTol);
  // And exactly what bound35() gives for the solver's eigenvalues.
  Bound35Inputs b;
  b.lambda_min_P = a.lyapunov.lambda_min;
  b.lambda_max_P = a.lyapunov.lambda_max;
  b.lambda_min_Q = a.lambda_min_Q;
  b.Gamma = in.Gamma;
  b.uncertainty = {3.0, in.lambda_min, in.theta_b, in.sigma_b, in.d_theta, in.d_sigma};
  const Bound35 r = bound35(b);
  EXPECT_EQ(a.bound35, *r.from_uncertainty_bounds_rad_s);
  EXPECT_EQ(a.bound35_paper, *r.from_uncertainty_bounds_paper_rad_s);
  EXPECT_EQ(a.Theta_mimo, *r.Theta_mimo);
}

}  // namespace
}  // namespace l1andi::analysis
