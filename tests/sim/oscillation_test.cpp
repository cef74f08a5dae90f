// The sustained-oscillation test on synthetic logs whose answer is known in closed form:
// sinusoids of given amplitude, frequency and envelope, noise, and the event window.
#include "l1andi/sim/oscillation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

namespace {

using l1andi::sim::CommandSegment;
using l1andi::sim::LogSample;
using l1andi::sim::OscillationCriteria;
using l1andi::sim::sustained_oscillation;
constexpr double kPi = std::numbers::pi;
constexpr double kRad = kPi / 180.0;

// A 20-s log at 100 Hz (the simulator's default logging) whose q error is f(t) deg/s.
std::vector<LogSample> log_of(const std::function<double(double)>& q_error_deg_s,
                              double duration_s = 20.0) {
  std::vector<LogSample> log;
  for (int k = 0; k <= static_cast<int>(std::lround(duration_s * 100.0)); ++k) {
    LogSample s;
    s.t_s = 0.01 * k;
    s.omega_cmd_rad_s(1) = 0.02;  // a held command: the error, not the rate, is judged
    s.x(4) = 0.02 + q_error_deg_s(s.t_s) * kRad;
    log.push_back(s);
  }
  return log;
}

// A 5 deg/s, 2 Hz oscillation of constant amplitude: found in q, with the amplitude of the
// sampled sine (within 0.2 %: the 100 Hz samples miss the crest by at most 1 − cos(2π·2·0.005)) and
// 16 mean crossings in the 4-s window, i.e. 2 Hz.
TEST(SustainedOscillation, ConstantAmplitudeSineIsFoundWithItsAmplitudeAndFrequency) {
  const auto o = sustained_oscillation(log_of([](double t) { return 5.0 * std::sin(4 * kPi * t); }));
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->signal, "q");
  EXPECT_EQ(o->unit, "deg/s");
  EXPECT_NEAR(o->amplitude, 5.0, 5.0 * 2.5e-3);
  EXPECT_NEAR(o->frequency_hz, 2.0, 0.13);  // ±1 crossing of 16
  EXPECT_DOUBLE_EQ(o->window_s, 4.0);
}

// A growing oscillation (the loop is unstable but bounded later) is found too.
TEST(SustainedOscillation, GrowingSineIsFound) {
  const auto o = sustained_oscillation(
      log_of([](double t) { return 0.5 * std::exp(0.2 * t) * std::sin(6 * kPi * t); }));
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->signal, "q");
}

// A decaying mode, ζω = 1 1/s: over 2 s its amplitude falls to e⁻² = 0.135 < ½ of the first
// half's: not sustained, even though it is far above the floor at the window's start.
TEST(SustainedOscillation, DecayingSineIsNotSustained) {
  const auto o = sustained_oscillation(
      log_of([](double t) { return 1e7 * std::exp(-t) * std::sin(6 * kPi * t); }));
  EXPECT_FALSE(o.has_value());
  // ζω = 0.2 1/s decays to 0.67 over 2 s: sustained by the ½ rule.
  EXPECT_TRUE(sustained_oscillation(log_of([](double t) {
                return 100.0 * std::exp(-0.2 * t) * std::sin(6 * kPi * t);
              })).has_value());
}

// Below the 1 deg/s floor nothing counts, however regular.
TEST(SustainedOscillation, OscillationBelowTheFloorDoesNotCount) {
  EXPECT_FALSE(
      sustained_oscillation(log_of([](double t) { return 0.9 * std::sin(4 * kPi * t); })));
  EXPECT_TRUE(sustained_oscillation(log_of([](double t) { return 1.1 * std::sin(4 * kPi * t); })));
}

// Gyro-class noise (σ = 0.05 deg/s, the campaign's; peaks near 3σ = 0.15 deg/s) on a steady
// error is no oscillation: the 1 deg/s floor is about 7 times its peaks.
TEST(SustainedOscillation, SensorClassNoiseOnASteadyErrorIsNotAnOscillation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  EXPECT_FALSE(sustained_oscillation(log_of([&](double) { return 3.0 + n(rng); })));
}

// A slow drift (one crossing) is no oscillation.
TEST(SustainedOscillation, SlowDriftIsNotAnOscillation) {
  EXPECT_FALSE(
      sustained_oscillation(log_of([](double t) { return 5.0 * std::sin(2 * kPi * t / 16.0); })));
}

// The window never starts before settle_s after the last event; too short a quiet part is not
// judged at all (a 3-s run with its CG shift at 1.5 s).
TEST(SustainedOscillation, WindowStartsAfterTheEventsAndShortQuietPartsAreNotJudged) {
  const auto sine = [](double t) { return 5.0 * std::sin(4 * kPi * t); };
  OscillationCriteria c;
  c.quiet_from_s = 17.5;  // window [18.5, 20]: 1.5 s < 2 s
  EXPECT_FALSE(sustained_oscillation(log_of(sine), c));
  c.quiet_from_s = 16.5;  // window [17.5, 20]
  const auto o = sustained_oscillation(log_of(sine), c);
  ASSERT_TRUE(o.has_value());
  EXPECT_DOUBLE_EQ(o->window_s, 2.5);
  OscillationCriteria short_run;
  short_run.quiet_from_s = 1.5;
  EXPECT_FALSE(sustained_oscillation(log_of(sine, 3.0), short_run));
}

// A surface oscillating 3 deg at 4 Hz with the rates quiet (actuator ringing) is found on the
// surface, in deg.
TEST(SustainedOscillation, SurfaceRingingIsFoundOnTheSurface) {
  std::vector<LogSample> log = log_of([](double) { return 0.0; });
  for (LogSample& s : log) s.surfaces_rad(1) = (-5.0 + 3.0 * std::sin(8 * kPi * s.t_s)) * kRad;
  const auto o = sustained_oscillation(log);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->signal, "elevator");
  EXPECT_EQ(o->unit, "deg");
  EXPECT_NEAR(o->amplitude, 3.0, 3.0 * 8e-3);  // crest missed by at most 1 − cos(2π·4·0.005)
  EXPECT_NEAR(o->frequency_hz, 4.0, 0.13);
}

// events_end_s: the CG shift with its ramp, a step's edge, a doublet's last edge, a ramp's end.
TEST(SustainedOscillation, EventsEndAtTheLastScheduledChange) {
  using Shape = CommandSegment::Shape;
  EXPECT_DOUBLE_EQ(l1andi::sim::events_end_s({}, 1e30, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(l1andi::sim::events_end_s({}, 12.0, 0.5), 12.5);
  CommandSegment step{Shape::step, 0, 14.0, 0.05, 1.0, 0.5};
  CommandSegment doublet{Shape::doublet, 1, 2.0, 0.05, 2.0, 0.5};
  CommandSegment ramp{Shape::ramp, 2, 3.0, 0.05, 13.0, 0.0};
  EXPECT_DOUBLE_EQ(l1andi::sim::events_end_s({step}, 12.0, 0.0), 14.5);
  EXPECT_DOUBLE_EQ(l1andi::sim::events_end_s({doublet}, 1e30, 0.0), 6.5);
  EXPECT_DOUBLE_EQ(l1andi::sim::events_end_s({doublet, ramp}, 1e30, 0.0), 16.0);
}

// ---------------------------------------------------------------------------------------------
// Command chatter at the controller rate (CommandChatter): the simulator feeds every sample.

// The surface commands of a 20-s run at 1 kHz (sample k at t = k ms), aileron u(t) deg.
std::optional<l1andi::sim::Oscillation> chatter_of(const std::function<double(long)>& aileron_deg,
                                                   double duration_s = 20.0,
                                                   double quiet_from_s = 0.0) {
  OscillationCriteria c;
  c.quiet_from_s = quiet_from_s;
  l1andi::sim::CommandChatter chatter(l1andi::sim::oscillation_window_start(duration_s, c), c);
  for (long k = 0; k <= std::lround(duration_s * 1000.0); ++k) {
    chatter.add(0.001 * static_cast<double>(k),
                l1andi::Vec3(aileron_deg(k) * kRad, -7.5 * kRad, 0.0));
  }
  return chatter.result();
}

// The Γ = 1e12 signature: the command alternates 5 ± 4 deg at every sample. Every sample of the
// final 4 s reverses by 8 deg: amplitude 4 deg, 4001 reversals in 4 s, 500 Hz.
TEST(CommandChatter, AnAlternationAtTheSampleRateIsFound) {
  const auto o = chatter_of([](long k) { return 5.0 + (k % 2 == 0 ? 4.0 : -4.0); });
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->signal, "aileron command");
  EXPECT_EQ(o->unit, "deg");
  EXPECT_NEAR(o->amplitude, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(o->window_s, 4.0);
  EXPECT_NEAR(o->frequency_hz, 4001.0 / 8.0, 1e-9);
  EXPECT_EQ(
      l1andi::sim::describe(*o),
      "sustained oscillation in aileron command: amplitude 4 deg at 500 Hz over the last 4 s");
}

// Sensor-class noise on the command: 0.5 deg standard deviation (above the campaign's largest,
// ANDI's rudder at about 0.44 deg) reverses by 1 deg at about 5 % of the samples (both steps
// of N(0, 2·0.25) beyond 1 deg with opposite signs), far below one half.
TEST(CommandChatter, SensorClassNoiseIsNotChatter) {
  std::mt19937_64 rng(20261212);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<double> u(20001);
  for (double& v : u) v = 3.0 + noise(rng);
  EXPECT_FALSE(chatter_of([&](long k) { return u[static_cast<std::size_t>(k)]; }).has_value());
}

// A limit cycle of 10 deg at 2.5 Hz moves the command by at most 0.16 deg per sample: no chatter
// (the log-based test judges it); nor is an alternation of 0.9 deg steps, below the 1-deg floor.
TEST(CommandChatter, SlowOscillationsAndSmallStepsAreNotChatter) {
  EXPECT_FALSE(
      chatter_of([](long k) { return 10.0 * std::sin(2 * kPi * 2.5 * 0.001 * k); }).has_value());
  EXPECT_FALSE(chatter_of([](long k) { return k % 2 == 0 ? 0.45 : -0.45; }).has_value());
}

// Chatter that stops before the final window, or a run whose quiet part is shorter than 2 s, is
// not judged (the window of sustained_oscillation).
TEST(CommandChatter, OnlyTheQuietFinalWindowIsJudged) {
  EXPECT_FALSE(
      chatter_of([](long k) { return k < 15000 ? (k % 2 == 0 ? 4.0 : -4.0) : 0.0; }).has_value());
  EXPECT_FALSE(chatter_of([](long k) { return k % 2 == 0 ? 4.0 : -4.0; }, 20.0, 17.5).has_value());
  EXPECT_TRUE(chatter_of([](long k) { return k % 2 == 0 ? 4.0 : -4.0; }, 20.0, 16.0).has_value());
}

}  // namespace
