#pragma once
// Internal: the closed loop of closed_loop.hpp as a stepper whose whole state can be read and
// written, shared by `simulate` and the linearisation of closed_loop_modes.hpp.

#include <Eigen/Core>
#include <array>
#include <deque>
#include <optional>
#include <string>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/sim/closed_loop.hpp"

namespace l1andi::sim::detail {

/// Plant (12 rigid-body states + actuator positions) and, in continuous mode, the 15 rate
/// controller states: at most 12 + 8 + 15 entries, kept off the heap.
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 40, 1>;
/// Actuator channels at most (3 surfaces + the engines, as airframe::ChannelVector).
inline constexpr int kMaxChannels = 16;

/// One flown aircraft: its plant states, the held actuator commands, its attitude loop and the
/// throttle integral.
struct Flight {
  Vec z;    ///< 12 rigid-body states, then one position per actuator channel
  Vec cmd;  ///< actuator commands (surfaces, throttles), held between samples
  control::OuterLoop outer;
  double airspeed_integral_m = 0.0;  ///< ∫(V_trim − V) dt
  Vec3 omega_cmd = Vec3::Zero(), x2_cmd = Vec3::Zero();
  explicit Flight(const control::OuterLoopParams& p) : outer(p) {}
};

class Simulator {
 public:
  Simulator(const ClosedLoopSetup& setup, const SimConfig& config);

  int channels() const { return nc_; }
  long plant_steps_per_sample() const { return per_sample_; }
  bool continuous() const { return config_.mode == ControllerMode::continuous; }
  bool has_reference() const { return reference_.has_value(); }

  /// Controller sample at time t: attitude loop, rate controller (sampled mode: its Euler step),
  /// throttle law; and the same for the reference system.
  void sample(double t);
  /// One RK4 plant step from t (and the controller states in continuous mode).
  void advance(double t);
  /// Why the flown state (or the reference system's) is outside the envelope, or why the run
  /// cannot go on (fault()), or "".
  std::string divergence() const;
  /// The first numerical fault since construction, or "": a non-finite command, controller state
  /// or disturbance at a sample, or a Runge-Kutta stage with a non-finite state or an altitude
  /// outside the atmosphere's band (that stage's derivative, and so the step, is then NaN). Nothing
  /// non-finite reaches a factorisation or the atmosphere model; the run ends `diverged` with this
  /// reason.
  const std::string& fault() const { return fault_; }
  /// divergence().empty(), without building the message.
  bool within_envelope() const;
  /// Adds the plant step to the saturation time when a surface sits on a position limit.
  bool surface_on_limit() const;
  LogSample log_sample(double t) const;

  /// The flown aircraft; a caller may write its state, so this access ends the first-stage force
  /// reuse of the current sample (see sample_forces_).
  Flight& flight() {
    sample_forces_valid_ = false;
    return main_;
  }
  const Flight& flight() const { return main_; }
  control::RateController& controller() { return controller_; }
  control::RateState& controller_state() { return controller_state_; }  ///< continuous mode

 private:
  airframe::Controls controls(const Vec& z, const Vec& cmd) const;
  /// The ISA air data at altitude_m; false (and the fault recorded) outside the model's band.
  bool air_data(double altitude_m, airframe::AirData& air) const;
  /// air_data at x's altitude when every state of x is finite; false (the fault recorded) when
  /// the models must not see x.
  bool model_state(const airframe::StateVector& x, airframe::AirData& air) const;
  Vec3 cg_at(double t) const;
  /// The actuator targets: `cmd` saturated to each channel's position limits.
  void actuator_targets(const Vec& cmd, double* target) const;
  /// d/dt of the plant states under the actuator commands `cmd`, written to dz (size of z);
  /// `target` holds actuator_targets(cmd) (a sampled step computes them once for its four
  /// stages). `forces`: the model's forces and moments at (z, cmd) when already known, else
  /// nullptr.
  void plant_derivative(double t, const Vec& z, const Vec& cmd, const double* target, Vec& dz,
                        const airframe::ForcesMoments* forces = nullptr) const;
  void plant_derivative(double t, const Vec& z, const Vec& cmd, Vec& dz) const;
  /// One RK4 plant step of f from t with its commands held (sampled mode).
  void held_command_step(Flight& f, double t, const airframe::ForcesMoments* first_stage_forces);
  /// The controller's input at plant state z with actuator commands cmd (the surface positions
  /// are cmd's for ideal actuators); the model's forces and moments there go to *forces when
  /// given.
  control::RateInput rate_input(const Vec& z, const Vec& cmd, const Vec3& omega_cmd,
                                airframe::ForcesMoments* forces = nullptr) const;
  /// The controller's f, G (f1, G1 of (67); for the linear baselines A_p x − B_p u_trim, B_p).
  void nominal_model(const control::RateInput& in, Vec3& f, Mat3& G) const;
  /// δ = G⁻¹(ω̇_true − f) − δ_surf at the plant state z and time t.
  Vec3 disturbance(double t, const Vec& z, const Vec& cmd, const control::RateInput& in) const;
  /// The attitude loop (or the scenario's rate command) and the throttle law.
  void outer_sample(double t, Flight& f, bool measured) const;
  /// Measurement noise of channel c at controller sample k (0 without noise).
  double noise(long k, int c, double sd) const;

  const ClosedLoopSetup& setup_;
  /// The plant's rigid body (setup.mass, checked once); the CG offset moves with cg_at(t).
  std::optional<airframe::RigidBody> body_;
  /// Each actuator channel's lag data, contiguous for the stage loop (setup.actuators).
  struct Lag {
    double bandwidth_rad_s, min, max, rate_limit;
  };
  std::array<Lag, kMaxChannels> lags_{};
  const SimConfig& config_;
  control::RateController controller_;
  control::RateState controller_state_ = control::RateState::Zero();
  long per_sample_ = 1;
  int nc_ = 0, engines_ = 0;
  double V_trim_ = 0.0;
  Vec3 x2_trim_ = Vec3::Zero();
  Flight main_;
  control::RateSignals continuous_signals_;
  struct Reference {
    Flight flight;
    Vec3 u_l1 = Vec3::Zero();
  };
  std::optional<Reference> reference_;
  Vec3 last_disturbance_ = Vec3::Zero();
  /// The forces and moments at the flown state of the last sample, reused by the first
  /// Runge-Kutta stage of the next plant step (the same state and, with lagged actuators, the
  /// same surface positions); valid only from a sample to the step that follows it, and only
  /// while nobody could have written the flown state (a caller may, through flight()).
  airframe::ForcesMoments sample_forces_;
  bool sample_forces_valid_ = false;
  std::deque<Vec3> delay_line_;  ///< surface commands waiting for the input delay
  long delay_samples_ = 0;
  bool noisy_ = false;
  mutable std::string fault_;  ///< see fault(); set by the first fault only
};

/// [α, β, φ] of a plant state.
Vec3 attitude_of(const airframe::StateVector& x);

}  // namespace l1andi::sim::detail
