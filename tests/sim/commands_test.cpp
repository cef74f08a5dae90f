// Command profiles (steps, doublets, ramps) of include/l1andi/sim/commands.hpp: shape values at
// the defining instants, areas of the smoothed doublet, summation per channel, misuse errors.
#include "l1andi/sim/commands.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/testing.hpp"

namespace l1andi::sim {
namespace {

using Shape = CommandSegment::Shape;

// The profiles are piecewise linear with breakpoints at sums of the inputs; values away from
// the breakpoints are affine in the inputs, so they are exact to a few ulps of the amplitude.
constexpr double kValueTol = 1e-12;

CommandSegment segment(Shape shape, int channel, double start_s, double amplitude,
                       double duration_s, double edge_s) {
  CommandSegment s;
  s.shape = shape;
  s.channel = channel;
  s.start_s = start_s;
  s.amplitude = amplitude;
  s.duration_s = duration_s;
  s.edge_s = edge_s;
  return s;
}

// Channel `ch` of the command at t.
double at(const std::vector<CommandSegment>& segs, double t, int ch = 0) {
  return command_at(segs, t)(ch);
}

// Composite trapezoid of channel 0 over [a, b] with n cells.
double integrate(const std::vector<CommandSegment>& segs, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = 0.5 * (at(segs, a) + at(segs, b));
  for (int k = 1; k < n; ++k) sum += at(segs, a + k * h);
  return sum * h;
}

// Trapezoid error bound for a continuous piecewise-linear integrand: cells without a kink are
// exact; a cell holding a kink with slope jump J errs by at most J·h²/8. A smoothed doublet of
// amplitude A and edge e has six kinks with |J| ≤ 2A/e (the middle edge has slope 2A/e).
double trapezoid_bound(double amplitude, double edge, double h) {
  return 6.0 * (2.0 * std::abs(amplitude) / edge) * h * h / 8.0 + 1e-12;
}

// ---- steps ---------------------------------------------------------------------------------

TEST(CommandStep, SharpStepIsZeroBeforeStartAndAmplitudeFromStartOn) {
  const std::vector<CommandSegment> segs{segment(Shape::step, 0, 2.0, 0.3, 1.0, 0.0)};
  EXPECT_EQ(at(segs, 0.0), 0.0);
  EXPECT_EQ(at(segs, 1.999), 0.0);
  EXPECT_EQ(at(segs, 2.0), 0.3);
  EXPECT_EQ(at(segs, 50.0), 0.3);  // held: duration_s plays no part in a step
}

TEST(CommandStep, SmoothedStepIsHalfTheAmplitudeAtMidEdge) {
  const double start = 1.0, a = -0.2, edge = 0.4;
  const std::vector<CommandSegment> segs{segment(Shape::step, 0, start, a, 1.0, edge)};
  EXPECT_NEAR(at(segs, start), 0.0, kValueTol);
  EXPECT_NEAR(at(segs, start + 0.25 * edge), 0.25 * a, kValueTol);  // linear edge
  EXPECT_NEAR(at(segs, start + 0.5 * edge), 0.5 * a, kValueTol);
  EXPECT_NEAR(at(segs, start + edge), a, kValueTol);
  EXPECT_NEAR(at(segs, start + 10.0), a, kValueTol);
}

// ---- doublets ------------------------------------------------------------------------------

TEST(CommandDoublet, SharpDoubletIsPlusAThenMinusAThenZero) {
  const double start = 1.0, a = 0.1, d = 0.5;
  const std::vector<CommandSegment> segs{segment(Shape::doublet, 0, start, a, d, 0.0)};
  EXPECT_EQ(at(segs, start - 1e-6), 0.0);
  EXPECT_NEAR(at(segs, start), a, kValueTol);
  EXPECT_NEAR(at(segs, start + 0.5 * d), a, kValueTol);
  EXPECT_NEAR(at(segs, start + d - 1e-6), a, kValueTol);
  EXPECT_NEAR(at(segs, start + d + 1e-6), -a, kValueTol);
  EXPECT_NEAR(at(segs, start + 1.5 * d), -a, kValueTol);
  EXPECT_NEAR(at(segs, start + 2.0 * d - 1e-6), -a, kValueTol);
  EXPECT_NEAR(at(segs, start + 2.0 * d + 1e-6), 0.0, kValueTol);
  EXPECT_NEAR(at(segs, start + 20.0), 0.0, kValueTol);
}

TEST(CommandDoublet, SmoothedDoubletHasZeroNetArea) {
  const double start = 1.0, a = 2.0, d = 0.5, edge = 0.1;
  const std::vector<CommandSegment> segs{segment(Shape::doublet, 0, start, a, d, edge)};
  const double lo = start - 1.0, hi = start + 2.0 * d + 1.0;
  const int n = 200000;  // h = 1e-5 s
  const double h = (hi - lo) / n;
  EXPECT_NEAR(integrate(segs, lo, hi, n), 0.0, trapezoid_bound(a, edge, h));
}

// With every edge centred on its switching time, the outer edges keep the ideal area, and the
// middle edge (from +A to −A over `edge`, crossing 0 at start + d) takes A·edge/4 from each half:
// each half's area is A·(d − edge/4), the doublet's net area 0.
TEST(CommandDoublet, SmoothedDoubletHalvesEachHaveAreaAmplitudeTimesDurationLessAQuarterEdge) {
  const double start = 1.0, a = 2.0, d = 0.5, edge = 0.1;
  const std::vector<CommandSegment> segs{segment(Shape::doublet, 0, start, a, d, edge)};
  // The halves meet where the centred middle edge crosses zero, at start + d. The integrals
  // run from a margin of one edge outside the doublet so that centred outer edges are covered.
  const double mid = start + d;
  const int n = 100000;  // h ≈ 1e-5 s
  const double lo = start - 1.0, hi = start + 2.0 * d + 1.0;
  const double h = (mid - lo) / n;
  EXPECT_NEAR(integrate(segs, lo, mid, n), a * (d - edge / 4.0), trapezoid_bound(a, edge, h));
  EXPECT_NEAR(integrate(segs, mid, hi, n), -a * (d - edge / 4.0), trapezoid_bound(a, edge, h));
}

// ---- ramps ---------------------------------------------------------------------------------

TEST(CommandRamp, RampRisesLinearlyToAmplitudeThenHolds) {
  const double start = 0.5, a = 0.4, d = 2.0;
  const std::vector<CommandSegment> segs{segment(Shape::ramp, 0, start, a, d, 0.0)};
  EXPECT_EQ(at(segs, 0.0), 0.0);
  EXPECT_NEAR(at(segs, start), 0.0, kValueTol);
  EXPECT_NEAR(at(segs, start + 0.25 * d), 0.25 * a, kValueTol);
  EXPECT_NEAR(at(segs, start + 0.5 * d), 0.5 * a, kValueTol);
  EXPECT_NEAR(at(segs, start + d), a, kValueTol);
  EXPECT_NEAR(at(segs, start + 10.0 * d), a, kValueTol);
}

TEST(CommandRamp, ZeroDurationRampIsASharpStep) {
  const std::vector<CommandSegment> segs{segment(Shape::ramp, 0, 1.0, 0.4, 0.0, 0.0)};
  EXPECT_EQ(at(segs, 0.999), 0.0);
  EXPECT_EQ(at(segs, 1.0), 0.4);
  EXPECT_EQ(at(segs, 5.0), 0.4);
}

// ---- sums ----------------------------------------------------------------------------------

TEST(CommandSum, NoSegmentsGiveZeroOnEveryChannel) {
  EXPECT_EQ(command_at({}, 3.0), Eigen::Vector3d::Zero());
}

TEST(CommandSum, SegmentsOnTheSameChannelAdd) {
  const CommandSegment step = segment(Shape::step, 1, 1.0, 0.1, 1.0, 0.0);
  const CommandSegment ramp = segment(Shape::ramp, 1, 2.0, -0.3, 1.0, 0.0);
  const CommandSegment doublet = segment(Shape::doublet, 1, 0.5, 0.05, 0.25, 0.0);
  const std::vector<CommandSegment> all{step, ramp, doublet};
  for (const double t : {0.0, 0.6, 0.9, 1.2, 2.5, 4.0}) {
    const double expected = at({step}, t, 1) + at({ramp}, t, 1) + at({doublet}, t, 1);
    EXPECT_NEAR(at(all, t, 1), expected, kValueTol) << "t = " << t;
  }
  EXPECT_NEAR(at(all, 2.5, 1), 0.1 - 0.15, kValueTol);  // step held + half the ramp
}

TEST(CommandSum, SegmentsOnDifferentChannelsStayOnTheirOwnChannel) {
  const std::vector<CommandSegment> segs{segment(Shape::step, 0, 1.0, 0.1, 1.0, 0.0),
                                         segment(Shape::ramp, 2, 0.0, 0.2, 2.0, 0.0)};
  const Eigen::Vector3d c = command_at(segs, 1.5);
  EXPECT_NEAR(c(0), 0.1, kValueTol);
  EXPECT_EQ(c(1), 0.0);
  EXPECT_NEAR(c(2), 0.15, kValueTol);
}

// ---- misuse --------------------------------------------------------------------------------

TEST(CommandErrors, ChannelOutsideZeroToTwoThrows) {
  for (const int ch : {3, -1}) {
    SCOPED_TRACE(ch);
    const std::vector<CommandSegment> segs{segment(Shape::step, ch, 0.0, 0.1, 1.0, 0.0)};
    testing::expect_error_subject([&] { command_at(segs, 0.0); }, "commands");
  }
}

TEST(CommandErrors, NegativeDurationThrows) {
  for (const Shape shape : {Shape::step, Shape::doublet, Shape::ramp}) {
    SCOPED_TRACE(static_cast<int>(shape));
    const std::vector<CommandSegment> segs{segment(shape, 0, 0.0, 0.1, -1.0, 0.0)};
    testing::expect_error_subject([&] { command_at(segs, 0.0); }, "commands");
  }
}

TEST(CommandErrors, NegativeEdgeThrows) {
  for (const Shape shape : {Shape::step, Shape::doublet}) {
    SCOPED_TRACE(static_cast<int>(shape));
    const std::vector<CommandSegment> segs{segment(shape, 0, 0.0, 0.1, 1.0, -0.1)};
    testing::expect_error_subject([&] { command_at(segs, 0.0); }, "commands");
  }
}

}  // namespace
}  // namespace l1andi::sim
