// Closed-loop rate-loop simulation on the RCAM at the paper's condition (80 m/s, 500 m).
#include "l1andi/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "l1andi/airframe/rcam.hpp"
#include "l1andi/core/error.hpp"

namespace l1andi::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Cruise {
  airframe::RcamModel model;
  airframe::MassProperties mass = model.nominal_mass_properties();
  airframe::ActuatorSet actuators = airframe::paper_actuators(2);
  airframe::OperatingPoint trim;
  Cruise() {
    airframe::TrimRequest rq;
    rq.airspeed_m_s = 80.0;
    rq.altitude_m = 500.0;
    rq.mass = mass;
    trim = airframe::trim(model, rq, airframe::TrimLimits::from(actuators, 18.0 * kDeg)).point;
  }
};

const Cruise& cruise() {
  static const Cruise c;
  return c;
}

control::RateControllerParams params(control::ControllerKind kind) {
  control::RateControllerParams p;
  p.kind = kind;
  p.theta_box = {Eigen::Vector3d::Constant(-2.0), Eigen::Vector3d::Constant(2.0), 0.1};
  return p;
}

ClosedLoopSetup setup(control::ControllerKind kind) {
  const Cruise& c = cruise();
  ClosedLoopSetup s;
  s.model = &c.model;
  s.mass = s.nominal = c.mass;
  s.trim = c.trim;
  s.actuators = c.actuators;
  s.rate = with_linear_baseline(params(kind), c.model, c.mass, c.trim);
  return s;
}

CommandSegment step(int channel, double start_s, double amplitude) {
  CommandSegment seg;
  seg.channel = channel;
  seg.start_s = start_s;
  seg.amplitude = amplitude;
  return seg;
}

// Largest |x_i − x_ref,i|/a_i over the log, x_ref the reference model's response to steps a at
// 0.5 s from rest: x_i(t) = a_i (1 − e^{−ω_i (t − 0.5)}), zero before.
double worst_reference_model_error(const SimResult& r, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& w) {
  double worst = 0.0;
  for (const LogSample& ls : r.log) {
    const double tau = std::max(0.0, ls.t_s - 0.5);
    const Eigen::Vector3d ref =
        a.cwiseProduct((Eigen::Vector3d::Ones() - (-tau * w).array().exp().matrix()));
    worst = std::max(worst, (ls.x.segment<3>(airframe::state_index::p) - ref)
                                .cwiseQuotient(a)
                                .cwiseAbs()
                                .maxCoeff());
  }
  return worst;
}

// Exact inversion: no CG shift, ideal actuators, continuous control, the nominal model equal to
// the plant (Δr = 0, RCAM moments affine in the surfaces): NDI makes the rate loop exactly the
// reference model ẋ = A_m(x − x_cmd). The remaining difference is RK4's truncation at
// h = 1e-3 s: O((ωh)⁵/120) per step for ω ≤ 5 rad/s, far below the 1e-6 relative asked for.
TEST(ClosedLoop, ContinuousNdiRateResponseIsTheReferenceModel) {
  SimConfig cfg;
  cfg.duration_s = 3.0;
  cfg.mode = ControllerMode::continuous;
  cfg.ideal_actuators = true;
  cfg.log_every = 1;
  const Eigen::Vector3d a(1.0 * kDeg, 0.5 * kDeg, 0.2 * kDeg);
  cfg.commands = {step(0, 0.5, a(0)), step(1, 0.5, a(1)), step(2, 0.5, a(2))};
  const ClosedLoopSetup s = setup(control::ControllerKind::ndi);
  const SimResult r = simulate(s, cfg);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_LT(worst_reference_model_error(r, a, s.rate.omega_rad_s), 1e-6);
}

// The sampled controller at 1e-4 s (zero-order hold) follows the same reference model to
// O(ω dt) of the response: ≤ 1e-3 relative (ω ≤ 5 rad/s, dt = 1e-4 s gives 5e-4).
TEST(ClosedLoop, SampledNdiRateResponseIsTheReferenceModelToTheHoldError) {
  SimConfig cfg;
  cfg.duration_s = 3.0;
  cfg.plant_dt_s = cfg.controller_dt_s = 1e-4;
  cfg.ideal_actuators = true;
  cfg.log_every = 10;
  const Eigen::Vector3d a(1.0 * kDeg, 0.5 * kDeg, 0.2 * kDeg);
  cfg.commands = {step(0, 0.5, a(0)), step(1, 0.5, a(1)), step(2, 0.5, a(2))};
  const ClosedLoopSetup s = setup(control::ControllerKind::ndi);
  const SimResult r = simulate(s, cfg);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_LT(worst_reference_model_error(r, a, s.rate.omega_rad_s), 1e-3);
}

// The continuous and the sampled (1 kHz, Euler) L1-ANDI agree through the CG shift of scenario
// (a) to O(dt): the sampled laws are the continuous ones' Euler discretisation.
TEST(ClosedLoop, SampledAndContinuousL1AndiAgreeThroughTheShift) {
  SimConfig cfg;
  cfg.duration_s = 14.0;
  cfg.shift_time_s = 12.0;
  cfg.cg_after_m = Vec3(0.2, 0.3, 0.25);
  const ClosedLoopSetup s = setup(control::ControllerKind::l1andi);
  const SimResult sampled = simulate(s, cfg);
  cfg.mode = ControllerMode::continuous;
  const SimResult continuous = simulate(s, cfg);
  ASSERT_EQ(sampled.status, RunStatus::ok) << sampled.reason;
  ASSERT_EQ(continuous.status, RunStatus::ok) << continuous.reason;
  ASSERT_EQ(sampled.log.size(), continuous.log.size());
  double peak = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < sampled.log.size(); ++k) {
    const Eigen::Vector3d a = sampled.log[k].x.segment<3>(airframe::state_index::p);
    const Eigen::Vector3d b = continuous.log[k].x.segment<3>(airframe::state_index::p);
    peak = std::max(peak, a.cwiseAbs().maxCoeff());
    diff = std::max(diff, (a - b).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(peak, 0.1 * kDeg);  // the shift does disturb the rates
  EXPECT_LT(diff, 0.05 * peak) << "peak " << peak / kDeg << " deg/s, diff " << diff / kDeg;
}

// A run that leaves the envelope is a result with status `diverged` and the time, not garbage:
// a 6 rad/s rate command (above the 5 rad/s envelope) with ideal actuators.
TEST(ClosedLoop, LeavingTheEnvelopeIsReportedAsDivergedWithTheTime) {
  SimConfig cfg;
  cfg.duration_s = 5.0;
  cfg.ideal_actuators = true;
  cfg.commands = {step(0, 1.0, 6.0)};
  const SimResult r = simulate(setup(control::ControllerKind::ndi), cfg);
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_GT(r.end_time_s, 1.0);
  EXPECT_LT(r.end_time_s, 5.0);
  EXPECT_NE(r.reason.find("rate"), std::string::npos) << r.reason;
}

// Misuse is an error, not a status: a controller step that is not a multiple of the plant step,
// and a reference system for an unfiltered controller.
TEST(ClosedLoop, RejectsMisuse) {
  SimConfig cfg;
  cfg.controller_dt_s = 1.5e-3;
  EXPECT_THROW(simulate(setup(control::ControllerKind::ndi), cfg), Error);
  cfg.controller_dt_s = 1e-3;
  cfg.reference_system = true;
  EXPECT_THROW(simulate(setup(control::ControllerKind::mrac), cfg), Error);
}

// Pure input delay: the surface command reaching the plant at t is the controller's output of
// t − 0.2 s (200 samples at 1 kHz), exactly; before that the trim surfaces.
TEST(ClosedLoop, InputDelayAppliesTheCommandOfTheDelayEarlier) {
  SimConfig cfg;
  cfg.duration_s = 1.5;
  cfg.ideal_actuators = true;
  cfg.log_every = 1;
  cfg.input_delay_s = 0.2;
  cfg.commands = {step(0, 0.5, 1.0 * kDeg)};
  const SimResult r = simulate(setup(control::ControllerKind::ndi), cfg);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    const Eigen::Vector3d expected =
        k >= 200 ? r.log[k - 200].signals.u : cruise().trim.u.surfaces_rad;
    ASSERT_EQ(r.log[k].surface_cmd_rad, expected) << "sample " << k;
  }
}

// A constant rate-sensor bias b (noise source ≡ 1, σ = 1 deg/s on p only): NDI drives the
// measured rate to zero, so the true rate settles at −b (the reference model
// ṗ = −ω_p(p + b) with exact inversion; ideal actuators, 1e-4 s sampling: hold error ≪ 1 %).
TEST(ClosedLoop, RateSensorBiasMovesTheTrueRateByMinusTheBias) {
  SimConfig cfg;
  cfg.duration_s = 4.0;
  cfg.plant_dt_s = cfg.controller_dt_s = 1e-4;
  cfg.ideal_actuators = true;
  cfg.rate_noise_sd_rad_s = 1.0 * kDeg;
  cfg.standard_normal = [](long, int channel) { return channel == 0 ? 1.0 : 0.0; };
  const SimResult r = simulate(setup(control::ControllerKind::ndi), cfg);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  // 4 s = 20 time constants of ω_p = 5 rad/s: e^{−20} ≈ 2e-9 of the bias left.
  EXPECT_NEAR(r.log.back().x(airframe::state_index::p), -1.0 * kDeg, 1e-3 * kDeg);
  EXPECT_NEAR(r.log.back().x(airframe::state_index::q), 0.0, 1e-3 * kDeg);
}

TEST(ClosedLoop, NoiseNeedsASourceAndDelayNeedsTheSampledMode) {
  SimConfig cfg;
  cfg.rate_noise_sd_rad_s = 0.01;
  EXPECT_THROW(simulate(setup(control::ControllerKind::ndi), cfg), Error);
  cfg.rate_noise_sd_rad_s = 0.0;
  cfg.input_delay_s = 0.01;
  cfg.mode = ControllerMode::continuous;
  EXPECT_THROW(simulate(setup(control::ControllerKind::ndi), cfg), Error);
}

}  // namespace
}  // namespace l1andi::sim
