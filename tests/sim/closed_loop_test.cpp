// Closed-loop rate-loop simulation on the RCAM at the paper's condition (80 m/s, 500 m).
#include "l1andi/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "l1andi/airframe/rcam.hpp"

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

// Exact inversion: no CG shift, ideal actuators, the nominal model equal to the plant: NDI makes
// the rate loop the reference model ẋ = A_m(x − x_cmd). With the controller sampled every
// 1e-4 s (zero-order hold) the difference is O(ω dt) of the response: ≤ 1e-3 relative to the
// peak (ω ≤ 5 rad/s, dt = 1e-4 s gives 5e-4).
TEST(ClosedLoop, NdiRateResponseIsTheReferenceModel) {
  const Cruise& c = cruise();
  control::RateController ctl(params(control::ControllerKind::ndi));
  SimConfig cfg;
  cfg.duration_s = 3.0;
  cfg.plant_dt_s = cfg.controller_dt_s = 1e-4;
  cfg.ideal_actuators = true;
  cfg.log_every = 1;
  const Eigen::Vector3d step(1.0 * kDeg, 0.5 * kDeg, 0.2 * kDeg);
  const SimResult r = simulate_rate_loop(
      c.model, c.mass, c.mass, c.trim, c.actuators, ctl,
      [&](double t) { return t >= 0.5 ? step : Eigen::Vector3d::Zero().eval(); }, cfg);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  const Eigen::Vector3d w = ctl.params().omega_rad_s;
  double worst = 0.0;
  for (const LogSample& s : r.log) {
    if (s.t_s < 0.5) continue;
    // Reference model from x(0.5) = 0: x_i(t) = step_i (1 − e^{−ω_i (t − 0.5)}).
    const Eigen::Vector3d ref =
        step.cwiseProduct((Eigen::Vector3d::Ones() - (-(s.t_s - 0.5) * w).array().exp().matrix()));
    worst = std::max(
        worst,
        (s.x.segment<3>(airframe::state_index::p) - ref).cwiseQuotient(step).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-3);
}

// Scenario (a) of NOTES §7: wings level, CG shift Δr = [0.2, 0.3, 0.25] m at 12 s, instantaneous;
// paper actuators; controller at 1 kHz. NDI keeps a steady rate error (the shift's moments are
// not in its model): measured 0.78 deg/s at 20 s; documented threshold 0.5 deg/s. L1-ANDI
// returns below 5 % of NDI's error within 8 s of the shift (measured 3e-5 deg/s at 20 s).
TEST(ClosedLoop, CgShiftLeavesNdiWithAnErrorThatL1AndiRemoves) {
  const Cruise& c = cruise();
  SimConfig cfg;
  cfg.duration_s = 20.0;
  cfg.shift_time_s = 12.0;
  cfg.cg_after_m = Vec3(0.2, 0.3, 0.25);
  const RateCommand hold = [](double) { return Eigen::Vector3d::Zero().eval(); };
  auto final_error = [&](control::ControllerKind kind) {
    control::RateController ctl(params(kind));
    const SimResult r =
        simulate_rate_loop(c.model, c.mass, c.mass, c.trim, c.actuators, ctl, hold, cfg);
    EXPECT_EQ(r.status, RunStatus::ok) << r.reason;
    return r.log.back().x.segment<3>(airframe::state_index::p).cwiseAbs().maxCoeff() / kDeg;
  };
  const double ndi = final_error(control::ControllerKind::ndi);
  const double l1andi = final_error(control::ControllerKind::l1andi);
  EXPECT_GT(ndi, 0.5);
  EXPECT_LT(l1andi, 0.05 * ndi);
}

// A run that leaves the envelope is a result with status `diverged` and the time, not garbage:
// a 6 rad/s rate command (above the 5 rad/s envelope) with ideal actuators.
TEST(ClosedLoop, LeavingTheEnvelopeIsReportedAsDivergedWithTheTime) {
  const Cruise& c = cruise();
  control::RateController ctl(params(control::ControllerKind::ndi));
  SimConfig cfg;
  cfg.duration_s = 5.0;
  cfg.ideal_actuators = true;
  const SimResult r = simulate_rate_loop(
      c.model, c.mass, c.mass, c.trim, c.actuators, ctl,
      [](double t) { return Eigen::Vector3d(t >= 1.0 ? 6.0 : 0.0, 0.0, 0.0); }, cfg);
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_GT(r.end_time_s, 1.0);
  EXPECT_LT(r.end_time_s, 5.0);
  EXPECT_NE(r.reason.find("rate"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace l1andi::sim
