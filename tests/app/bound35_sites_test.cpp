// Bound (35) where the program computes it outside analysis::analyse_l1_design: the tuner's
// figures (Θ from the uncertainty bounds, P in its diagonal closed form) and the simulation's
// bound of the flown controller (Θ from the projection boxes, P of the controller, with and
// without a rate of σ as the job's bound35_with_measured_d), each on a hand-computed diagonal case
// and each equal to analysis::bound35 of the same eigenvalues.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/app/scenario_run.hpp"
#include "l1andi/tune/l1_tuning.hpp"

namespace l1andi::app {
namespace {

// A_m = −diag(1, 2, 4), Q = diag(1, 8, 4): P = diag(q/(2ω)) = diag(1/2, 2, 1/2), λmin(Q) = 1.
const Eigen::Vector3d kOmega(1.0, 2.0, 4.0), kQ(1.0, 8.0, 4.0);

TEST(Bound35Sites, TunerFiguresAreThetaMimoAndBound35OfTheUncertaintyBounds) {
  tune::TuningSpec spec;
  spec.lambda_min = 0.5;
  spec.uncertainty = {0.25, 0.5, 2.0, 1.0};  // θ_b, σ_b, d_θ, d_σ: θ_b d_θ + σ_b d_σ = 1
  tune::Gains g;
  g.Gamma = 3.0;
  g.q = kQ;
  g.omega_rad_s = kOmega;
  const std::vector<tune::EnvelopePoint> points = {{"nominal", Vec3::Zero(), Mat3::Identity()}};
  const tune::TuningFigures f = tune::evaluate_gains(spec, points, g, 1e-9);
  // Θ_mimo = 3(1/4 + 1/4 + 1) + 4·3·(λmax(P)/λmin(Q) = 2)·1 = 28.5, exact in binary;
  // (35) = √(28.5/(1/2 · 3)) = √19.
  EXPECT_EQ(f.lambda_min_P, 0.5);
  EXPECT_EQ(f.Theta, 28.5);
  EXPECT_EQ(f.bound35, std::sqrt(19.0));
  analysis::Bound35Inputs b;
  b.lambda_min_P = 0.5;
  b.lambda_max_P = 2.0;
  b.lambda_min_Q = 1.0;
  b.Gamma = 3.0;
  b.uncertainty = {3.0, 0.5, 0.25, 0.5, 2.0, 1.0};
  EXPECT_EQ(f.bound35, *analysis::bound35(b).from_uncertainty_bounds_rad_s);
}

control::RateControllerParams controller() {
  control::RateControllerParams p;
  p.omega_rad_s = kOmega;
  p.Q = kQ.asDiagonal();
  p.Gamma = 36.0;
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  p.lambda_box = {0.5 * one, 1.5 * one, 0.1};  // width 1
  p.theta_box = {-0.5 * one, 0.5 * one, 0.1};  // width 1
  p.sigma_box = {-one, one, 0.1};              // width 2: Θ₀ = 3(1 + 1 + 4) = 18
  return p;
}

// The controller's P comes from its Lyapunov solver: exact to a few ulps.
constexpr double kTol = 1e-13;

TEST(Bound35Sites, SimulationBoundIsTheProjectionBoxBoundWithoutARateOfSigma) {
  const control::RateControllerParams p = controller();
  // √(Θ₀/(λmin(P)Γ)) = √(18/(1/2 · 36)) = 1.
  EXPECT_NEAR(bound35_rad_s(p), 1.0, kTol);
  const analysis::Bound35 b = controller_bound35(p);
  EXPECT_EQ(*b.Theta_projection_boxes, 18.0);
  EXPECT_EQ(*b.Theta_projection_boxes_d_term, 0.0);
  EXPECT_EQ(bound35_rad_s(p), *b.from_projection_boxes_rad_s);
  EXPECT_FALSE(b.from_uncertainty_bounds_rad_s.has_value());
}

TEST(Bound35Sites, MeasuredRateOfSigmaAddsTheDTerm) {
  // d_σ = 1/4: 4·(λmax(P)/λmin(Q) = 2)·(Σ|σ̄_i| = 3)·(1/4) = 6; √((18 + 6)/18).
  const analysis::Bound35 b = controller_bound35(controller(), 0.25);
  EXPECT_NEAR(*b.Theta_projection_boxes_d_term, 6.0, 6.0 * kTol);
  EXPECT_NEAR(*b.from_projection_boxes_rad_s, std::sqrt(24.0 / 18.0), kTol);
}

}  // namespace
}  // namespace l1andi::app
