#pragma once
// Closed-loop simulation: the 6-DOF airframe with its (possibly shifting) CG, first-order
// actuators, the rate controller (NDI, L1-ANDI, ANDI, L1, MRAC), optionally the integral-NDI
// attitude loop on [α, β, φ], a throttle law, the virtual reference system (docs/method.md §5, §7).
//
// Integration: the 12 rigid-body states and one actuator state per channel (surfaces, throttles)
// are advanced together by a fixed-step classical RK4 at `plant_dt_s`. The controller runs every
// `controller_dt_s` (a whole multiple of the plant step):
//   sampled mode    — the rate controller's laws are Euler-discretised at its sample time and
//                     its surface commands held (zero-order hold) until the next sample;
//   continuous mode — the rate controller's 15 states (rate_controller.hpp) are integrated by
//                     the same RK4 with the plant, the surface command recomputed at every stage.
// The attitude loop and the throttle law always run at the controller sample time (they are
// 5-10 times slower than the rate loop; their integrals are Euler-integrated).
//
// The controller's nominal model: f1, G1 of (67) (and f2 of (64)) from the airframe at the
// current state with Δr = 0 and the nominal mass and inertia; the CG shift reaches the controller
// only as a disturbance. Commands: rate loop — [p, q, r] in rad/s (absolute; the trim rates are
// zero); attitude loop — increments of [α, β, φ] from their trim values, rad.
//
// Throttle: `hold` keeps the trim lever; `airspeed_pi` holds the trim airspeed with
//   δth = δth_trim + k_p (V_trim − V) + k_i ∫(V_trim − V) dt   (all engines alike, the integral
// frozen while the lever is on a limit).
//
// Events: the CG moves from the trim offset to `cg_after_m` at `shift_time_s`, instantly or as a
// linear ramp over `shift_ramp_s`; the rigid body uses the offset's own J_O (docs/method.md §6).
//
// Reference system (docs/method.md §5, paper (36)-(41)), for the filtered controllers L1-ANDI, L1:
// a second copy of the airframe, actuators, attitude loop and throttle law, flown by
//   u_ref = u_base(x_ref) + u_L1,ref,   u̇_L1,ref = −K_D (u_L1,ref + δ(x_ref, t))   (C(s)/λ, λ = 1)
// where u_base is the controller's baseline with λ̂ = 1 (NDI (8), or the linear baseline of L1)
// and δ the true lumped disturbance: ω̇_true = f + G(δ_surf + δ), i.e. δ = G⁻¹(ω̇_true − f) − δ_surf
// with f, G the controller's model and δ_surf the reference copy's surface positions. Both the
// filter and δ are evaluated at the controller sample time (Euler, zero-order hold).
//
// Outcomes are statuses: `diverged` (with the time) when a state becomes non-finite or leaves
// the envelope (|rates| > 5 rad/s, airspeed outside 0.3 … 3 × trim, altitude outside the ISA
// range, or a numerical blow-up: a non-finite command or controller state, a Runge-Kutta stage
// that leaves the atmosphere's band — nothing non-finite reaches a factorisation or the models,
// and a model that still refuses a state ends the run the same way, with its message);
// `unstable` when the run ends in a sustained oscillation (oscillation.hpp: a limit
// cycle or a growing oscillation the limits keep inside the envelope, or surface commands that
// chatter at the controller rate); `saturated` when a
// surface sat on a position limit for more than `saturation_limit_s` in total; `ok` otherwise.
// `unstable` takes precedence over `saturated` (the reason then names both). app::run_scenario
// also marks a run `unstable` when its linearised closed loop at trim has an unstable mode.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "l1andi/airframe/actuators.hpp"
#include "l1andi/airframe/airframe_model.hpp"
#include "l1andi/airframe/trim.hpp"
#include "l1andi/control/outer_loop.hpp"
#include "l1andi/control/rate_controller.hpp"
#include "l1andi/sim/commands.hpp"

namespace l1andi::sim {

enum class LoopKind { rate, attitude };
enum class ControllerMode { sampled, continuous };
enum class ThrottleMode { hold, airspeed_pi };
const char* to_string(LoopKind k);
const char* to_string(ControllerMode m);
const char* to_string(ThrottleMode m);

struct ThrottlePi {
  double kp_rad_per_m_s = 0.02;  ///< lever per airspeed error, rad/(m/s)
  double ki_rad_per_m = 0.004;   ///< lever per integrated airspeed error, rad/m
};

/// The aircraft and its controller: what does not change between runs of a scenario.
struct ClosedLoopSetup {
  const airframe::AirframeModel* model = nullptr;
  airframe::MassProperties mass;     ///< the true mass properties, with the trim's CG offset
  airframe::MassProperties nominal;  ///< the controller's (its Δr is ignored)
  airframe::OperatingPoint trim;
  airframe::ActuatorSet actuators;
  control::RateControllerParams rate;  ///< kind, gains; A_p, B_p, u_trim for L1 and MRAC
  control::OuterLoopParams outer;
};

/// For the linear baselines (L1, MRAC): A_p, B_p of the controller's model (Δr = 0, nominal
/// inertia) at the trim point and the trim surfaces, copied into `params`; other kinds unchanged.
control::RateControllerParams with_linear_baseline(control::RateControllerParams params,
                                                   const airframe::AirframeModel& model,
                                                   const airframe::MassProperties& nominal,
                                                   const airframe::OperatingPoint& trim);

/// Size limits of one run (docs/errors.md "Limits"; the design reader refuses a scenario beyond
/// them before any work, `simulate` throws l1andi::Error("sim", …) as for misuse):
///   plant steps duration_s / plant_dt_s ≤ kMaxPlantSteps — at about 1.5 µs a sampled-mode step,
///     half a minute of computing per controller (an hour at 1 kHz is 3.6e6);
///   logged samples steps / log_every + 1 ≤ kMaxLoggedSamples — a LogSample is about 500 bytes,
///     so a run's log stays under 200 MB (an hour at the default 100 Hz is 360 001 samples).
/// The schema bounds duration_s ≤ 3600 s and the steps ≥ 1e-5 s.
inline constexpr long kMaxPlantSteps = 20'000'000;
inline constexpr long kMaxLoggedSamples = 400'000;

struct SimConfig {
  double duration_s = 20.0;
  double plant_dt_s = 1e-3;
  double controller_dt_s = 1e-3;
  LoopKind loop = LoopKind::rate;
  ControllerMode mode = ControllerMode::sampled;
  ThrottleMode throttle = ThrottleMode::hold;
  ThrottlePi throttle_pi;
  std::vector<CommandSegment> commands;  ///< rate: p, q, r (rad/s); attitude: Δα, Δβ, Δφ (rad)
  Vec3 cg_after_m = Vec3::Zero();
  double shift_time_s = 1e30;    ///< never, by default
  double shift_ramp_s = 0.0;     ///< 0: instantaneous (the paper)
  bool ideal_actuators = false;  ///< surfaces follow the commands exactly (no lag, no limits)
  bool reference_system = false;  ///< fly the reference system alongside (L1-ANDI and L1 only)
  /// Log δ(x, t) (LogSample::disturbance) in every run, not only with the reference system:
  /// one more plant derivative per controller sample. The report judges bound assumptions on it.
  bool log_disturbance = false;
  double saturation_limit_s = 1.0;
  /// Pure time delay of the surface commands at the plant input, s, rounded to whole controller
  /// samples (the controller's own laws see the undelayed command, as in a real loop). Delay and
  /// noise are features of the sampled mode.
  double input_delay_s = 0.0;
  /// Sensor noise (standard deviations) on the measurements the controller receives: the rates
  /// (rad/s) and the angles α, β, φ, θ (rad). The nominal model f1, G1 is evaluated at the true
  /// state. Needs `standard_normal`.
  double rate_noise_sd_rad_s = 0.0, angle_noise_sd_rad = 0.0;
  /// Deterministic N(0, 1) draws by (controller sample index, channel 0…6): 0-2 rates, 3-5 α β φ,
  /// 6 θ. A campaign supplies a counter-based generator, so runs are reproducible in any order.
  std::function<double(long sample, int channel)> standard_normal;
  int log_every = 10;  ///< log one sample in this many plant steps
  /// The sustained-oscillation test of the run's end (status `unstable`); see oscillation.hpp.
  bool detect_oscillation = true;
  /// Called now and then with the simulated time (for progress lines); may be empty.
  std::function<void(double t_s)> progress;
};

/// The plant steps of a run, duration_s / plant_dt_s (as a double: huge before the limits are
/// checked), and its logged samples, round(steps) / log_every + 1 (for steps ≤ kMaxPlantSteps).
inline double plant_steps(const SimConfig& c) { return c.duration_s / c.plant_dt_s; }
inline long logged_samples(const SimConfig& c) {
  return std::lround(plant_steps(c)) / std::max(1, c.log_every) + 1;
}

enum class RunStatus { ok, diverged, saturated, unstable };
const char* to_string(RunStatus s);

struct LogSample {
  double t_s = 0.0;
  airframe::StateVector x = airframe::StateVector::Zero();
  Vec3 x2_rad = Vec3::Zero();           ///< [α, β, φ]
  Vec3 x2_cmd_rad = Vec3::Zero();       ///< attitude commands (rate loop: the trim values)
  Vec3 omega_cmd_rad_s = Vec3::Zero();  ///< rate command (the scenario's or the attitude loop's)
  Vec3 surfaces_rad = Vec3::Zero(), surface_cmd_rad = Vec3::Zero();
  double throttle = 0.0;  ///< first engine's lever position
  control::RateSignals signals;
  // Reference system (zeros when it is not flown).
  Vec3 reference_omega_rad_s = Vec3::Zero();  ///< x_ref
  Vec3 reference_u_l1_rad = Vec3::Zero();     ///< u_L1,ref
  Vec3 disturbance = Vec3::Zero();            ///< δ(x, t) of the flown aircraft (rad of surface)
};

struct SimResult {
  RunStatus status = RunStatus::ok;
  double end_time_s = 0.0;  ///< time reached (the divergence time for `diverged`)
  std::string reason;       ///< why it diverged or saturated
  double saturation_time_s = 0.0;
  bool reference_system = false;  ///< the log carries the reference system
  Vec3 x2_trim_rad = Vec3::Zero();  ///< [α, β, φ] at trim
  std::vector<LogSample> log;
};

/// Flies one run from the setup's trim point. Throws for noise without `standard_normal`. Outcomes
/// are statuses, never throws (except for misuse: non-positive steps, a controller step not a
/// multiple of the plant step, a reference system for an unfiltered controller, a missing model, a
/// run beyond kMaxPlantSteps or kMaxLoggedSamples).
SimResult simulate(const ClosedLoopSetup& setup, const SimConfig& config);

}  // namespace l1andi::sim
