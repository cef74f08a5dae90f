// Outer loop, integral NDI on [α, β, φ] (paper (63)-(70), docs/method.md §6).
#include "l1andi/control/outer_loop.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "support/testing.hpp"

namespace l1andi::control {
namespace {

using l1andi::testing::expect_error_subject;

// docs/method.md §6 gives det S1 = −(cos α + sin α cos φ tan θ + sin φ tan β tan θ); the matrix of
// outer_S1 must have that determinant (a cofactor expansion done independently of the code).
TEST(OuterLoop, S1DeterminantMatchesTheNotesFormula) {
  for (double a : {0.0, 0.05, 0.3}) {
    for (double b : {-0.1, 0.0, 0.2}) {
      for (double phi : {-0.7, 0.0, 0.4}) {
        for (double th : {-0.2, 0.06, 0.5}) {
          const double det = outer_S1(a, b, phi, th).determinant();
          const double notes = -(std::cos(a) + std::sin(a) * std::cos(phi) * std::tan(th) +
                                 std::sin(phi) * std::tan(b) * std::tan(th));
          EXPECT_NEAR(det, notes, 1e-14);
        }
      }
    }
  }
}

// Kinematic check of S1 at wings level, zero sideslip: α̇ = q − p·0 … with β = φ = 0 the rows
// read α̇ = q, β̇ = p sin α − r cos α, φ̇ = p + tan θ (r) (standard kinematics).
TEST(OuterLoop, S1AtWingsLevelIsTheStandardKinematics) {
  const double a = 0.05, th = 0.05;
  const Eigen::Matrix3d S = outer_S1(a, 0.0, 0.0, th);
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  const Eigen::Vector3d x2dot = S * w;
  EXPECT_NEAR(x2dot(0), w(1), 1e-15);
  EXPECT_NEAR(x2dot(1), w(0) * std::sin(a) - w(2) * std::cos(a), 1e-15);
  EXPECT_NEAR(x2dot(2), w(0) + std::tan(th) * w(2), 1e-15);
}

// With an ideal inner loop (ω = ω_cmd) and the exact f2, the closed loop is ë + 2ξωė + ω²e = 0
// per channel. Simulated with Euler at dt = 1e-4 s against the analytic second-order response
// for a step of the α command (ξ = 0.8, ω = 1.5): error O(dt) ≈ 1e-4 relative.
TEST(OuterLoop, IdealInnerLoopGivesSecondOrderErrorDynamics) {
  OuterLoopParams p;
  p.rate_limit_rad_s.setConstant(10.0);
  OuterLoop loop(p);
  const double dt = 1e-4, w = 1.5, z = 0.8, step = 0.02;
  Eigen::Vector3d x2 = Eigen::Vector3d::Zero();
  const Eigen::Vector3d f2(0.01, -0.02, 0.0);  // some drift that the inversion must cancel
  double worst = 0.0;
  for (int k = 0; k < 60000; ++k) {
    const double t = k * dt;
    OuterLoopInput in;
    in.x2 = x2;
    in.x2_cmd = Eigen::Vector3d(step, 0.0, 0.0);
    in.theta_rad = 0.04;
    in.f2 = f2;
    const Eigen::Vector3d omega = loop.update(in, dt);
    x2 += dt * (outer_S1(x2(0), x2(1), x2(2), in.theta_rad) * omega + f2);
    // e(t) for e(0) = −step, ė(0) = −2ξω e(0) (the law's first derivative), ∫e(0) = 0:
    // e'' + 2ξω e' + ω² e = 0 with those initial values.
    const double wd = w * std::sqrt(1.0 - z * z);
    const double e0 = -step, de0 = 2.0 * z * w * step;
    const double e =
        std::exp(-z * w * t) * (e0 * std::cos(wd * t) + (de0 + z * w * e0) / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs((x2(0) - step) - e) / step);
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_NEAR(x2(1), 0.0, 1e-6);
}

// Near a zero of det S1 the inversion is guarded: finite commands, `guarded` reported.
TEST(OuterLoop, NearSingularS1IsGuardedNotNan) {
  OuterLoop loop(OuterLoopParams{});
  OuterLoopInput in;
  // det S1 = −(cos α + sin α cos φ tan θ + sin φ tan β tan θ) = 0 at α = π/2, φ = π/2, β = 0.
  in.x2 = Eigen::Vector3d(M_PI / 2, 0.0, M_PI / 2);
  in.x2_cmd = Eigen::Vector3d(0.1, 0.1, 0.1);
  in.theta_rad = 0.3;
  const Eigen::Vector3d cmd = loop.update(in, 1e-3);
  EXPECT_TRUE(cmd.allFinite());
  EXPECT_TRUE(loop.signals().guarded);
  EXPECT_NEAR(loop.signals().det_S1, 0.0, 1e-12);
}

TEST(OuterLoop, NonFiniteInputsGiveANanCommandWithoutTheSvd) {
  // A blown-up attitude (S1 of NaN angles) or f2 never reaches the SVD: the command is NaN (the
  // simulator's marker for `diverged`), and the integral keeps its value.
  for (int c = 0; c < 2; ++c) {
    OuterLoop loop(OuterLoopParams{});
    OuterLoopInput in;
    in.x2_cmd = Eigen::Vector3d(0.01, 0.0, 0.02);
    loop.update(in, 1e-3);  // one finite sample: a nonzero integral
    const Eigen::Vector3d integral = loop.signals().integral;
    ASSERT_NE(integral, Eigen::Vector3d::Zero());
    if (c == 0) in.x2(0) = std::numeric_limits<double>::quiet_NaN();
    if (c == 1) in.f2(2) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(loop.update(in, 1e-3).allFinite()) << c;
    EXPECT_TRUE(loop.signals().guarded) << c;
    EXPECT_EQ(loop.signals().integral, integral) << c;
  }
}

TEST(OuterLoop, RateCommandIsLimitedAndTheIntegralFrozen) {
  OuterLoopParams p;
  p.rate_limit_rad_s.setConstant(0.05);
  OuterLoop loop(p);
  OuterLoopInput in;
  in.x2_cmd = Eigen::Vector3d(0.0, 0.0, 1.0);  // a 57° bank error: saturates
  const Eigen::Vector3d cmd = loop.update(in, 1e-3);
  EXPECT_LE(cmd.cwiseAbs().maxCoeff(), 0.05 + 1e-15);
  EXPECT_TRUE(loop.signals().saturated);
  EXPECT_EQ(loop.signals().integral, Eigen::Vector3d::Zero());
}

TEST(OuterLoop, ValidationNamesTheParameter) {
  OuterLoopParams p;
  p.zeta(1) = 0.0;
  expect_error_subject([&] { OuterLoop l(p); }, "zeta");
  p = OuterLoopParams{};
  p.omega_rad_s(0) = -1.0;
  expect_error_subject([&] { OuterLoop l(p); }, "omega_rad_s");
  OuterLoop ok{OuterLoopParams{}};
  expect_error_subject([&] { (void)ok.update(OuterLoopInput{}, 0.0); }, "dt");
}

}  // namespace
}  // namespace l1andi::control
