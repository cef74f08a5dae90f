#pragma once
// Closed-loop simulation of the rate loop (first part of the `sim` module; NOTES §7).
//
// Plant: the 12 rigid-body states of the airframe with its (possibly shifting) CG, plus one
// first-order actuator state per channel (surfaces, throttles), integrated together by a
// fixed-step classical RK4 at `plant_dt_s`. The controller is sampled every `controller_dt_s`
// (zero-order hold of its surface commands); throttles are held at trim. Each sample the
// controller receives the measured rates and the nominal model f1, G1 of (67) at the current
// state (Δr = 0, nominal inertia: the CG shift reaches it only as a disturbance).
//
// Events: the CG moves from the trim offset to `cg_after_m` at `shift_time_s`, instantly or as a
// linear ramp over `shift_ramp_s`; the rigid body uses J_O of the current offset (NOTES §6).
// A run stops with status `diverged` (and the time) when a state becomes non-finite or leaves
// the envelope (|rates| > 5 rad/s, airspeed outside 0.3 … 3 × trim, altitude outside the ISA
// range); `saturated` when a surface sat on a position limit for more than 1 s in total.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "l1andi/airframe/actuators.hpp"
#include "l1andi/airframe/airframe_model.hpp"
#include "l1andi/airframe/trim.hpp"
#include "l1andi/control/rate_controller.hpp"

namespace l1andi::sim {

/// Rate command x_cmd(t) in rad/s.
using RateCommand = std::function<Eigen::Vector3d(double t_s)>;

struct SimConfig {
  double duration_s = 20.0;
  double plant_dt_s = 1e-3;
  double controller_dt_s = 1e-3;
  Vec3 cg_after_m = Vec3::Zero();
  double shift_time_s = 1e30;    ///< never, by default
  double shift_ramp_s = 0.0;     ///< 0: instantaneous (the paper)
  bool ideal_actuators = false;  ///< surfaces follow the commands exactly (no lag, no limits)
  int log_every = 10;            ///< log one sample in this many plant steps
};

enum class RunStatus { ok, diverged, saturated };
const char* to_string(RunStatus s);

struct LogSample {
  double t_s = 0.0;
  airframe::StateVector x;
  Eigen::Vector3d omega_cmd_rad_s, surfaces_rad, surface_cmd_rad;
  control::RateSignals signals;
};

struct SimResult {
  RunStatus status = RunStatus::ok;
  double end_time_s = 0.0;  ///< time reached (the divergence time for `diverged`)
  std::string reason;       ///< why it diverged or saturated
  double saturation_time_s = 0.0;
  std::vector<LogSample> log;
};

/// Flies the rate loop from a trim point. `mass` is the true mass with the trim's CG offset,
/// `nominal` the controller's model (its Δr is ignored). Outcomes are statuses, never throws
/// (except for misuse: non-positive steps, a controller step not a multiple of the plant step).
SimResult simulate_rate_loop(const airframe::AirframeModel& model,
                             const airframe::MassProperties& mass,
                             const airframe::MassProperties& nominal,
                             const airframe::OperatingPoint& trim,
                             const airframe::ActuatorSet& actuators,
                             control::RateController& controller, const RateCommand& command,
                             const SimConfig& config);

}  // namespace l1andi::sim
