// Run metrics of include/l1andi/sim/metrics.hpp on hand-built logs whose metrics are known in
// closed form: first-order and underdamped step responses of the rates, sine surfaces, and
// adaptive signals that are larger before the event than after it.
//
// Every log is sampled uniformly at kDt = 1 ms from t = 0; the rates sit at x(3..5) in rad/s
// and the metrics come back in deg, deg/s and s.
#include "l1andi/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "support/testing.hpp"

namespace l1andi::sim {
namespace {

using airframe::state_index::p;
using airframe::state_index::q;
using airframe::state_index::r;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;  // rad per deg
constexpr double kDt = 1e-3;

// A sample with every field set (Eigen fixed-size members start uninitialised) and non-rate
// states that are large, so that reading the wrong indices would show.
LogSample blank_sample(double t_s) {
  LogSample s;
  s.t_s = t_s;
  s.x = airframe::StateVector::Constant(100.0);
  s.x.segment<3>(p).setZero();
  s.omega_cmd_rad_s.setZero();
  s.surfaces_rad.setZero();
  s.surface_cmd_rad.setZero();
  s.signals = control::RateSignals{};
  return s;
}

// A log over [0, t_end_s] at kDt, each sample filled in by `fill`.
SimResult make_run(double t_end_s, const std::function<void(LogSample&)>& fill) {
  SimResult run;
  const long n = std::lround(t_end_s / kDt);
  for (long k = 0; k <= n; ++k) {
    LogSample s = blank_sample(static_cast<double>(k) * kDt);
    fill(s);
    run.log.push_back(s);
  }
  run.end_time_s = run.log.back().t_s;
  return run;
}

// Channel `ch` steps to amplitude A (rad/s) at t_e and its rate follows `response(t − t_e)`
// (in units of A); before t_e command and rate are zero.
SimResult step_run(int ch, double a_rad_s, double t_e, double t_end,
                   const std::function<double(double)>& response) {
  return make_run(t_end, [&](LogSample& s) {
    if (s.t_s < t_e) return;
    s.omega_cmd_rad_s(ch) = a_rad_s;
    s.x(p + ch) = a_rad_s * response(s.t_s - t_e);
  });
}

std::function<double(double)> first_order(double tau) {
  return [tau](double s) { return 1.0 - std::exp(-s / tau); };
}

// Unit step response of ωn²/(s² + 2ζωn s + ωn²), ζ < 1.
std::function<double(double)> underdamped(double zeta, double wn) {
  return [zeta, wn](double s) {
    const double root = std::sqrt(1.0 - zeta * zeta), wd = wn * root;
    return 1.0 - std::exp(-zeta * wn * s) * (std::cos(wd * s) + zeta / root * std::sin(wd * s));
  };
}

// Surface 0 (and, when `all`, the other two as well) = a sin(2πft).
SimResult sine_surface_run(double a_rad, double f_hz, double t_end, bool all = false) {
  return make_run(t_end, [&](LogSample& s) {
    const double d = a_rad * std::sin(2.0 * kPi * f_hz * s.t_s);
    s.surfaces_rad = all ? Eigen::Vector3d::Constant(d) : Eigen::Vector3d(d, 0.0, 0.0);
  });
}

// ---- tracking of a first-order step response ---------------------------------------------

constexpr double kStepA = 10.0 * kDeg;  // 10 deg/s: 5 % of it (0.5 deg/s) exceeds the 0.1 band
constexpr double kTau = 0.2, kEvent = 1.0, kEnd = 4.0;

TEST(MetricsTracking, FirstOrderStepHasNoOvershoot) {
  const RunMetrics m = compute_metrics(step_run(1, kStepA, kEvent, kEnd, first_order(kTau)),
                                       kEvent);
  EXPECT_EQ(m.rate[1].overshoot_pct, 0.0);  // x < A everywhere: no excursion past the command
}

TEST(MetricsTracking, FirstOrderStepSettlesAtTauLnTwentyAfterTheEvent) {
  const RunMetrics m = compute_metrics(step_run(1, kStepA, kEvent, kEnd, first_order(kTau)),
                                       kEvent);
  // |e| = A e^{−s/τ} enters the 5 % band at s* = τ ln(1/0.05). The metric reports the first
  // sample inside the band, so it lies in [s*, s* + dt] (plus rounding of the sample times).
  const double s_star = kTau * std::log(1.0 / 0.05);
  EXPECT_NEAR(m.rate[1].settling_time_s, s_star + 0.5 * kDt, 0.5 * kDt + 1e-9);
}

TEST(MetricsTracking, AbsoluteBandAppliesWhenFivePercentOfTheCommandIsSmaller) {
  // A = 1 deg/s: 5 % is 0.05 deg/s < band 0.1 deg/s, so the band is 0.1 = A/10 and
  // s* = τ ln 10; same sample-grid tolerance as above.
  const RunMetrics m =
      compute_metrics(step_run(0, 1.0 * kDeg, kEvent, kEnd, first_order(kTau)), kEvent, 0.1);
  EXPECT_NEAR(m.rate[0].settling_time_s, kTau * std::log(10.0) + 0.5 * kDt, 0.5 * kDt + 1e-9);
}

TEST(MetricsTracking, FirstOrderStepPeakErrorIsTheAmplitudeAtTheEvent) {
  const RunMetrics m = compute_metrics(step_run(2, kStepA, kEvent, kEnd, first_order(kTau)),
                                       kEvent);
  // At t_e the command is A and the rate still 0: |e| = 10 deg/s, exact up to the rad↔deg
  // round trip (a few ulps).
  EXPECT_NEAR(m.rate[2].peak_abs_error_after_event, 10.0, 1e-12);
}

TEST(MetricsTracking, FirstOrderStepRmsErrorIsTheGeometricSeries) {
  const RunMetrics m = compute_metrics(step_run(0, kStepA, kEvent, kEnd, first_order(kTau)),
                                       kEvent);
  // Samples s_k = k dt, k = 0…N after the event, e_k = A ρ^k with ρ = e^{−dt/τ}:
  //   mean e² = A² (1 − ρ^{2(N+1)}) / ((N+1)(1 − ρ²)),
  // exact for the sampled signal, so only rounding (≈1e-13 relative over 3000 terms) remains.
  const long n_after = std::lround((kEnd - kEvent) / kDt) + 1;
  const double rho2 = std::exp(-2.0 * kDt / kTau), a_deg = 10.0;
  const double mean_sq = a_deg * a_deg * (1.0 - std::pow(rho2, static_cast<double>(n_after))) /
                         (static_cast<double>(n_after) * (1.0 - rho2));
  EXPECT_NEAR(m.rate[0].rms_error_after_event, std::sqrt(mean_sq), 1e-9 * a_deg);
}

TEST(MetricsTracking, RateErrorsBeforeTheEventAreIgnored) {
  // 50 deg/s of error on every channel before t_e, none after.
  const SimResult run = make_run(kEnd, [](LogSample& s) {
    if (s.t_s < kEvent) s.x.segment<3>(p).setConstant(50.0 * kDeg);
  });
  const RunMetrics m = compute_metrics(run, kEvent);
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    EXPECT_EQ(m.rate[j].peak_abs_error_after_event, 0.0);
    EXPECT_EQ(m.rate[j].rms_error_after_event, 0.0);
    EXPECT_EQ(m.rate[j].settling_time_s, 0.0);  // inside the band from t_e on
  }
}

TEST(MetricsTracking, ChannelsReadTheRatesAtStateIndicesThreeToFive) {
  // Constant errors of 1, 2, 3 deg/s on p, q, r (the other states are 100, see blank_sample).
  const SimResult run = make_run(1.0, [](LogSample& s) {
    s.x(p) = 1.0 * kDeg;
    s.x(q) = 2.0 * kDeg;
    s.x(r) = 3.0 * kDeg;
  });
  const RunMetrics m = compute_metrics(run, 0.0);
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    EXPECT_NEAR(m.rate[j].peak_abs_error_after_event, j + 1.0, 1e-12);
    EXPECT_NEAR(m.rate[j].rms_error_after_event, j + 1.0, 1e-12);
  }
}

// ---- overshoot ---------------------------------------------------------------------------

// ζ = 0.3 with ωd = π rad/s puts the first peak at t_p = π/ωd = 1 s, on a sample.
constexpr double kZeta = 0.3;
const double kWn = kPi / std::sqrt(1.0 - kZeta * kZeta);

// Peak overshoot of the second-order step response, exp(−πζ/√(1−ζ²)), in %.
double second_order_overshoot_pct() {
  return 100.0 * std::exp(-kPi * kZeta / std::sqrt(1.0 - kZeta * kZeta));
}

TEST(MetricsOvershoot, UnderdampedStepOvershootMatchesTheDampingFormula) {
  const RunMetrics m =
      compute_metrics(step_run(1, kStepA, kEvent, 6.0, underdamped(kZeta, kWn)), kEvent);
  // The peak falls on a sample up to the rounding of the sample times (≪ 1 µs). Even half a
  // sample off, the error would be ½|ẍ(t_p)|(dt/2)²/A ≤ ½ωn²(dt/2)² = 1.4e-6, i.e. 1.4e-4
  // percentage points: tolerance 2e-4.
  EXPECT_NEAR(m.rate[1].overshoot_pct, second_order_overshoot_pct(), 2e-4);
}

TEST(MetricsOvershoot, NegativeCommandOvershootIsMeasuredInItsDirection) {
  const RunMetrics m =
      compute_metrics(step_run(2, -kStepA, kEvent, 6.0, underdamped(kZeta, kWn)), kEvent);
  EXPECT_NEAR(m.rate[2].overshoot_pct, second_order_overshoot_pct(), 2e-4);  // as above
}

TEST(MetricsOvershoot, HoldCommandHasNaNOvershoot) {
  // Zero command with a rate disturbance: overshoot is undefined without a nonzero command.
  const SimResult run = make_run(2.0, [](LogSample& s) {
    s.x(p) = 2.0 * kDeg * std::sin(2.0 * kPi * s.t_s);
  });
  const RunMetrics m = compute_metrics(run, 0.5);
  EXPECT_TRUE(std::isnan(m.rate[0].overshoot_pct));
  EXPECT_TRUE(std::isnan(m.rate[1].overshoot_pct));  // untouched channels hold zero too
}

// ---- settling ----------------------------------------------------------------------------

TEST(MetricsSettling, ChannelThatNeverSettlesHasNaNSettlingTime) {
  // A constant 1 deg/s error against a 10 deg/s command: 1 > max(0.1, 0.5) to the end.
  const RunMetrics m = compute_metrics(
      step_run(0, kStepA, kEvent, kEnd, [](double) { return 0.9; }), kEvent);
  EXPECT_TRUE(std::isnan(m.rate[0].settling_time_s));
}

TEST(MetricsSettling, ChannelAlwaysInsideTheBandSettlesAtZero) {
  // Error 0.2 deg/s < 0.5 deg/s (5 % of 10 deg/s) from the event on.
  const RunMetrics m = compute_metrics(
      step_run(0, kStepA, kEvent, kEnd, [](double) { return 0.98; }), kEvent);
  EXPECT_EQ(m.rate[0].settling_time_s, 0.0);
}

// ---- surfaces ----------------------------------------------------------------------------

constexpr double kSurfA = 5.0 * kDeg;  // 5 deg

TEST(MetricsSurfaces, MaxSurfaceOfASineIsItsAmplitudeInDeg) {
  const RunMetrics m = compute_metrics(sine_surface_run(kSurfA, 1.0, 2.0), 0.0);
  // The crest t = 0.25 s is a sample; off by the time rounding only (relative ≪ 1e-9).
  EXPECT_NEAR(m.max_surface_deg, 5.0, 1e-9);
}

TEST(MetricsSurfaces, PeakSurfaceRateOfASineIsTwoPiFaInDegPerSecond) {
  const double f = 1.0;
  const RunMetrics m = compute_metrics(sine_surface_run(kSurfA, f, 2.0), 0.0);
  // Backward differences give 2πfa · sinc(πf dt) · cos(2πf (t_k − dt/2)), whose largest value
  // on the grid is 2πfa (1 − ⅔(πf dt)² + …): relative 6.6e-6 below 2πfa at 1 Hz and 1 ms.
  const double expected = 2.0 * kPi * f * 5.0;  // 31.4 deg/s
  EXPECT_NEAR(m.peak_surface_rate_deg_s, expected, 1e-5 * expected);
  EXPECT_LT(m.peak_surface_rate_deg_s, expected);
}

TEST(MetricsSurfaces, SaturationTimeIsTakenFromTheRun) {
  SimResult run = sine_surface_run(kSurfA, 1.0, 1.0);
  run.saturation_time_s = 0.37;
  EXPECT_EQ(compute_metrics(run, 0.0).saturation_time_s, 0.37);
}

// ---- surface-rate energy above 5 Hz ------------------------------------------------------
//
// For δ = a sin(2πft) the rate is U cos(2πft), U = 2πfa (deg/s), and over a window of whole
// periods T, ∫ (HP₅ δ̇)² dt = |H(f)|² U² T/2 with |H(f)|² = (f/5)⁸/(1 + (f/5)⁸) for the
// 4th-order Butterworth high-pass. Error budget at 1 ms sampling:
//   - backward differences: U·sinc(πf dt), relative −(πf dt)²/3 in energy (1.3e-3 at 20 Hz);
//   - bilinear transform (prewarped at 5 Hz): frequency warping of (πf dt)² order, |H|² off
//     by < 1e-4 at 20 Hz and by 6.5e-4 relative at 0.5 Hz (8th power of a 8e-5 warp);
//   - the window holds one sample beyond whole periods: ≤ dt/(T/2) = 1e-3 relative for T = 2 s;
//   - start-up transient: the filter starts from rest on a rate that jumps to U at t = 0; its
//     slowest pole decays as e^{−ζω₀t} with ζω₀ = 2π·5/(2·1.3066) = 12.0 s⁻¹, so with the
//     event at ≈2 s the transient amplitude is down by e^{−24} — nothing.
// Total < 0.3 %; tolerance 0.5 %.
constexpr double kEnergyTol = 5e-3;
constexpr double kEnergyEvent = 2.0 - 0.5 * kDt;  // half a sample early: k = 2000 is the first

double butterworth_hp_gain_sq(double f_hz) {
  const double x8 = std::pow(f_hz / 5.0, 8);
  return x8 / (1.0 + x8);
}

// ∫ (HP₅ δ̇)² dt over the window, deg²/s.
double expected_energy(double a_deg, double f_hz, double window_s) {
  const double u = 2.0 * kPi * f_hz * a_deg;
  return butterworth_hp_gain_sq(f_hz) * u * u * window_s / 2.0;
}

TEST(MetricsRingingEnergy, TwentyHertzSurfaceSinePassesAlmostUnattenuated) {
  const double f = 20.0, window = 2.0;  // 40 periods
  const RunMetrics m =
      compute_metrics(sine_surface_run(1.0 * kDeg, f, kEnergyEvent + window), kEnergyEvent);
  const double expected = expected_energy(1.0, f, window);  // (2π·20)²·1 ≈ 15791 (deg/s)² s
  EXPECT_NEAR(butterworth_hp_gain_sq(f), 1.0, 2e-5);  // 1/(1 + (5/20)⁸) ≈ 0.99998
  EXPECT_NEAR(m.surface_rate_energy_above_5hz, expected, kEnergyTol * expected);
}

TEST(MetricsRingingEnergy, HalfHertzSurfaceSineIsAttenuatedByTheEighthPowerOfTheRatio) {
  const double window = 4.0;  // two periods at 0.5 Hz
  const RunMetrics slow =
      compute_metrics(sine_surface_run(1.0 * kDeg, 0.5, kEnergyEvent + window), kEnergyEvent);
  // |H(0.5 Hz)|² ≈ (0.1)⁸ = 1e-8 of the unfiltered ∫ δ̇² dt = π²·2 ≈ 19.7 (deg/s)² s.
  const double expected = expected_energy(1.0, 0.5, window);
  EXPECT_NEAR(expected / (kPi * kPi * window / 2.0), 1e-8, 1e-15);
  EXPECT_NEAR(slow.surface_rate_energy_above_5hz, expected, kEnergyTol * expected);
  // And tiny next to the 20 Hz sine of the same amplitude: ratio (0.5/20)²·1e-8/… ≈ 1e-11.
  const RunMetrics fast =
      compute_metrics(sine_surface_run(1.0 * kDeg, 20.0, kEnergyEvent + window), kEnergyEvent);
  EXPECT_LT(slow.surface_rate_energy_above_5hz, 1e-10 * fast.surface_rate_energy_above_5hz);
}

TEST(MetricsRingingEnergy, EnergyIsSummedOverTheThreeSurfaces) {
  const double f = 20.0, end = kEnergyEvent + 2.0;
  const double one =
      compute_metrics(sine_surface_run(1.0 * kDeg, f, end), kEnergyEvent)
          .surface_rate_energy_above_5hz;
  const double three =
      compute_metrics(sine_surface_run(1.0 * kDeg, f, end, true), kEnergyEvent)
          .surface_rate_energy_above_5hz;
  // Identical filter chains on identical inputs: the same sum three times, up to rounding.
  EXPECT_NEAR(three, 3.0 * one, 1e-12 * three);
}

// ---- adaptive signals --------------------------------------------------------------------

// Signals large before the event (t < 1 s) and smaller, with a known maximum, after it.
SimResult signals_run() {
  return make_run(2.0, [](LogSample& s) {
    control::RateSignals& g = s.signals;
    if (s.t_s < kEvent) {
      g.prediction_error_inf = 30.0 * kDeg;
      g.lambda_hat = Eigen::Vector3d(1.0, -4.0, 1.0);
      g.theta_hat = Eigen::Vector3d(0.0, 0.0, 9.0);
      g.sigma_hat = Eigen::Vector3d(-7.0, 0.0, 0.0);
      return;
    }
    const double bump = std::exp(-std::pow((s.t_s - 1.5) / 0.05, 2));  // 1 at t = 1.5 s
    g.prediction_error_inf = 2.0 * kDeg * bump;
    g.lambda_hat = Eigen::Vector3d(1.0, 1.0 - 0.3 * bump, 1.0 + 0.1 * bump);
    g.theta_hat = Eigen::Vector3d(0.5 * bump, 0.0, -0.2);
    g.sigma_hat = Eigen::Vector3d(0.0, -1.5 * bump, 0.0);
  });
}

// t = 1.5 s is a sample, so the bumps peak exactly at 1 (up to time rounding, ≪ 1e-9).
constexpr double kSignalTol = 1e-9;

TEST(MetricsSignals, PredictionErrorMaximumIsTakenAfterTheEventInDegPerSecond) {
  EXPECT_NEAR(compute_metrics(signals_run(), kEvent).max_prediction_error_deg_s, 2.0, kSignalTol);
}

TEST(MetricsSignals, EstimateMaximaAreTakenAfterTheEvent) {
  const RunMetrics m = compute_metrics(signals_run(), kEvent);
  EXPECT_NEAR(m.max_abs_lambda_hat_deviation, 0.3, kSignalTol);  // max |λ̂ − 1|
  EXPECT_NEAR(m.max_abs_theta_hat, 0.5, kSignalTol);
  EXPECT_NEAR(m.max_abs_sigma_hat, 1.5, kSignalTol);
}

// ---- misuse ------------------------------------------------------------------------------

TEST(MetricsErrors, LogWithFewerThanTwoSamplesThrows) {
  SimResult run;
  testing::expect_error_subject([&] { compute_metrics(run, 0.0); }, "metrics");
  run.log.push_back(blank_sample(0.0));
  testing::expect_error_subject([&] { compute_metrics(run, 0.0); }, "metrics");
}

TEST(MetricsErrors, NonPositiveOrNaNBandThrows) {
  const SimResult run = make_run(0.1, [](LogSample&) {});
  for (const double band : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    SCOPED_TRACE(band);
    testing::expect_error_subject([&] { compute_metrics(run, 0.0, band); }, "metrics");
  }
}

}  // namespace
}  // namespace l1andi::sim
