#include "l1andi/sim/closed_loop.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/sim/oscillation.hpp"
#include "simulator.hpp"

namespace l1andi::sim {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::saturated:
      return "saturated";
    case RunStatus::unstable:
      return "unstable";
  }
  return "unknown";
}
const char* to_string(LoopKind k) { return k == LoopKind::rate ? "rate" : "attitude"; }
const char* to_string(ControllerMode m) {
  return m == ControllerMode::sampled ? "sampled" : "continuous";
}
const char* to_string(ThrottleMode m) { return m == ThrottleMode::hold ? "hold" : "airspeed_pi"; }

control::RateControllerParams with_linear_baseline(control::RateControllerParams params,
                                                   const airframe::AirframeModel& model,
                                                   const airframe::MassProperties& nominal,
                                                   const airframe::OperatingPoint& trim) {
  if (params.kind != control::ControllerKind::l1 && params.kind != control::ControllerKind::mrac) {
    return params;
  }
  airframe::MassProperties m = nominal;
  m.cg_offset_m.setZero();  // the controller's model knows no CG shift
  const airframe::Linearisation lin = airframe::linearise(model, m, m, trim);
  params.A_p = lin.A_p;
  params.B_p = lin.B_p;
  params.u_trim_rad = trim.u.surfaces_rad;
  return params;
}

namespace detail {
namespace si = airframe::state_index;

Vec3 attitude_of(const airframe::StateVector& x) {
  const double V = x.segment<3>(si::u).norm();
  return Vec3(std::atan2(x(si::w), x(si::u)),
              V > 0.0 ? std::asin(std::clamp(x(si::v) / V, -1.0, 1.0)) : 0.0, x(si::phi));
}

Simulator::Simulator(const ClosedLoopSetup& setup, const SimConfig& c)
    : setup_(setup), config_(c), controller_(setup.rate), main_(setup.outer) {
  if (setup.model == nullptr) throw Error("sim", "the closed loop needs an airframe model");
  if (!(c.plant_dt_s > 0.0) || !(c.controller_dt_s > 0.0) || !(c.duration_s > 0.0)) {
    throw Error("sim", "simulation steps and duration must be > 0");
  }
  per_sample_ = std::lround(c.controller_dt_s / c.plant_dt_s);
  if (per_sample_ < 1 || std::abs(per_sample_ * c.plant_dt_s - c.controller_dt_s) > 1e-12) {
    throw Error("sim", "the controller step must be a whole multiple of the plant step");
  }
  nc_ = static_cast<int>(setup.actuators.channels.size());
  engines_ = setup.model->engines();
  if (nc_ != 3 + engines_)
    throw Error("sim", "the actuator set must have 3 surfaces + the engines");
  if (nc_ > kMaxChannels) throw Error("sim", "at most 16 actuator channels");
  for (int k = 0; k < nc_; ++k) {
    const airframe::ActuatorChannel& ch = setup.actuators.channels[static_cast<std::size_t>(k)];
    lags_[static_cast<std::size_t>(k)] = Lag{ch.bandwidth_rad_s, ch.min, ch.max, ch.rate_limit};
  }
  if (c.reference_system && setup.rate.kind != control::ControllerKind::l1andi &&
      setup.rate.kind != control::ControllerKind::l1) {
    throw Error("sim", "the reference system is defined for the filtered controllers (l1andi, l1)");
  }
  const airframe::OperatingPoint& trim = setup.trim;
  V_trim_ = trim.x.segment<3>(si::u).norm();
  x2_trim_ = attitude_of(trim.x);
  main_.z.resize(12 + nc_);
  main_.z.head<12>() = trim.x;
  main_.z.segment<3>(12) = trim.u.surfaces_rad;
  main_.z.tail(engines_) = trim.u.throttles;
  main_.cmd = main_.z.tail(nc_);
  main_.x2_cmd = x2_trim_;
  controller_state_ = controller_.initial_state(trim.x.segment<3>(si::p));
  if (c.reference_system) reference_ = Reference{main_, Vec3::Zero()};
  if (!(c.input_delay_s >= 0.0) || !(c.rate_noise_sd_rad_s >= 0.0) ||
      !(c.angle_noise_sd_rad >= 0.0)) {
    throw Error("sim", "the input delay and the noise levels must be >= 0");
  }
  delay_samples_ = std::lround(c.input_delay_s / c.controller_dt_s);
  noisy_ = c.rate_noise_sd_rad_s > 0.0 || c.angle_noise_sd_rad > 0.0;
  if (noisy_ && !c.standard_normal) {
    throw Error("sim", "sensor noise needs a standard_normal source");
  }
  if ((noisy_ || delay_samples_ > 0) && c.mode == ControllerMode::continuous) {
    throw Error("sim", "input delay and sensor noise are sampled-mode features");
  }
  body_.emplace(setup.mass);  // the mass checks, after the configuration's
}

airframe::Controls Simulator::controls(const Vec& z, const Vec& cmd) const {
  // The surfaces and throttles: the commands for ideal actuators, else the positions.
  const double* a = config_.ideal_actuators ? cmd.data() : z.data() + 12;
  airframe::Controls u;
  u.surfaces_rad = Vec3(a[0], a[1], a[2]);
  u.throttles.resize(engines_);
  for (int e = 0; e < engines_; ++e) u.throttles[e] = a[3 + e];
  return u;
}

Vec3 Simulator::cg_at(double t) const {
  const Vec3& before = setup_.mass.cg_offset_m;
  if (t < config_.shift_time_s) return before;
  if (config_.shift_ramp_s <= 0.0) return config_.cg_after_m;
  const double s = std::min(1.0, (t - config_.shift_time_s) / config_.shift_ramp_s);
  return before + s * (config_.cg_after_m - before);
}

void Simulator::actuator_targets(const Vec& cmd, double* target) const {
  for (int k = 0; k < nc_; ++k) {
    const Lag& a = lags_[static_cast<std::size_t>(k)];
    const double c = cmd(k);
    target[k] = c < a.min ? a.min : (c > a.max ? a.max : c);  // ActuatorChannel::rate's sat_pos
  }
}

namespace {
// Whether all rigid-body states are finite: one vectorised sum (finite whenever every entry is,
// barring an overflow beyond 1e308, where the exact test decides).
bool finite_state(const airframe::StateVector& x) {
  double sum = 0.0;
  for (int i = 0; i < 12; ++i) sum += x[i];
  return std::isfinite(sum) || x.allFinite();
}
}  // namespace

bool Simulator::model_state(const airframe::StateVector& x, airframe::AirData& air) const {
  if (finite_state(x)) return air_data(x(si::altitude), air);
  if (fault_.empty()) fault_ = "non-finite state within a plant step";
  return false;
}

bool Simulator::air_data(double altitude_m, airframe::AirData& air) const {
  if (altitude_m >= airframe::kIsaMinAltitude_m && altitude_m <= airframe::kIsaMaxAltitude_m) {
    air = airframe::isa_troposphere(altitude_m);
    return true;
  }
  if (fault_.empty()) {
    std::ostringstream os;
    os << std::setprecision(9) << "altitude " << altitude_m << " m left the ISA model's band ["
       << airframe::kIsaMinAltitude_m << ", " << airframe::kIsaMaxAltitude_m
       << "] m within a plant step";
    fault_ = os.str();
  }
  return false;
}

void Simulator::plant_derivative(double t, const Vec& z, const Vec& cmd, const double* target,
                                 Vec& dz, const airframe::ForcesMoments* forces) const {
  // airframe::plant_derivative (ISA air data, the model's forces, the rigid body) with the
  // body's checks done once, and the ActuatorChannel::rate lag on the precomputed targets.
  const airframe::StateVector x = z.head<12>();
  const double g = setup_.model->gravity_m_s2();
  airframe::AirData air;
  if (forces == nullptr && !model_state(x, air)) {
    dz.setConstant(std::numeric_limits<double>::quiet_NaN());  // the stage left the models
    return;
  }
  const airframe::ForcesMoments fm =
      forces != nullptr
          ? *forces
          : setup_.model->forces_moments(x, controls(z, cmd), air, Eigen::VectorXd(0));
  dz.head<12>() = body_->derivative(x, cg_at(t), fm, g);
  if (config_.ideal_actuators) {
    dz.tail(nc_).setZero();
    return;
  }
  for (int k = 0; k < nc_; ++k) {
    const Lag& a = lags_[static_cast<std::size_t>(k)];
    const double r = a.bandwidth_rad_s * (target[k] - z(12 + k));
    dz(12 + k) = r < -a.rate_limit ? -a.rate_limit : (r > a.rate_limit ? a.rate_limit : r);
  }
}

void Simulator::plant_derivative(double t, const Vec& z, const Vec& cmd, Vec& dz) const {
  double target[kMaxChannels];
  actuator_targets(cmd, target);
  plant_derivative(t, z, cmd, target, dz);
}

control::RateInput Simulator::rate_input(const Vec& z, const Vec& cmd, const Vec3& omega_cmd,
                                         airframe::ForcesMoments* forces) const {
  const airframe::StateVector x = z.head<12>();
  const airframe::Controls u = controls(z, cmd);
  control::RateInput in;
  in.omega_rad_s = z.segment<3>(si::p);
  in.omega_cmd_rad_s = omega_cmd;
  airframe::AirData air;
  if (!model_state(x, air)) {
    // Outside the models: a NaN model, which the controller turns into a NaN command.
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    in.f1.setConstant(nan);
    in.G1.setConstant(nan);
    if (forces != nullptr)
      *forces = airframe::ForcesMoments{Vec3::Constant(nan), Vec3::Constant(nan)};
    return in;
  }
  const airframe::ForcesMoments fm = setup_.model->forces_moments(x, u, air, Eigen::VectorXd(0));
  if (forces != nullptr) *forces = fm;
  const airframe::RateDynamics rd =
      airframe::nominal_rate_dynamics(*setup_.model, setup_.nominal, x, u, fm, air);
  in.f1 = rd.f1;
  in.G1 = rd.G1;
  return in;
}

void Simulator::nominal_model(const control::RateInput& in, Vec3& f, Mat3& G) const {
  const control::RateControllerParams& p = setup_.rate;
  if (p.kind == control::ControllerKind::l1 || p.kind == control::ControllerKind::mrac) {
    f = p.A_p * in.omega_rad_s - p.B_p * p.u_trim_rad;
    G = p.B_p;
  } else {
    f = in.f1;
    G = in.G1;
  }
}

Vec3 Simulator::disturbance(double t, const Vec& z, const Vec& cmd,
                            const control::RateInput& in) const {
  airframe::MassProperties m = setup_.mass;
  m.cg_offset_m = cg_at(t);
  const airframe::Controls u = controls(z, cmd);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  airframe::AirData air;
  if (!model_state(z.head<12>(), air)) return Vec3::Constant(nan);
  const airframe::ForcesMoments fm =
      setup_.model->forces_moments(z.head<12>(), u, air, Eigen::VectorXd(0));
  const Vec3 omega_dot =
      airframe::rigid_body_derivative(z.head<12>(), m, fm, setup_.model->gravity_m_s2())
          .segment<3>(si::p);
  Vec3 f;
  Mat3 G;
  nominal_model(in, f, G);
  const Vec3 rhs = omega_dot - f;
  // A non-finite model never reaches the factorisation: δ is then NaN (sample() ends the run).
  if (!(std::isfinite(G.norm()) && rhs.allFinite())) return Vec3::Constant(nan);
  return G.partialPivLu().solve(rhs) - u.surfaces_rad;
}

double Simulator::noise(long k, int c, double sd) const {
  return noisy_ && sd > 0.0 ? sd * config_.standard_normal(k, c) : 0.0;
}

void Simulator::outer_sample(double t, Flight& f, bool measured) const {
  const double T = config_.controller_dt_s;
  const long k = std::lround(t / T);
  if (config_.loop == LoopKind::attitude) {
    const airframe::StateVector x = f.z.head<12>();
    control::OuterLoopInput in;
    in.x2 = attitude_of(x);
    if (measured) {
      for (int j = 0; j < 3; ++j) in.x2(j) += noise(k, 3 + j, config_.angle_noise_sd_rad);
    }
    f.x2_cmd = x2_trim_ + command_at(config_.commands, t);
    in.x2_cmd = f.x2_cmd;
    in.x2_cmd_dot = command_rate_at(config_.commands, t);
    in.theta_rad = x(si::theta) + (measured ? noise(k, 6, config_.angle_noise_sd_rad) : 0.0);
    // f2 = (1/(m V_a)) S2 F', F' = F_aero + F_thrust + m g_b of the nominal model (64).
    const airframe::Controls u = controls(f.z, f.cmd);
    airframe::AirData air;
    if (model_state(x, air)) {
      const airframe::ForcesMoments fm =
          setup_.model->forces_moments(x, u, air, Eigen::VectorXd(0));
      const double m = setup_.nominal.mass_kg;
      const Vec3 F = fm.force_N + m * airframe::gravity_body(x(si::phi), x(si::theta),
                                                             setup_.model->gravity_m_s2());
      in.f2 = control::outer_S2(in.x2(0), in.x2(1)) * F / (m * x.segment<3>(si::u).norm());
    } else {
      in.f2.setConstant(std::numeric_limits<double>::quiet_NaN());  // the outer loop's NaN
    }
    f.omega_cmd = f.outer.update(in, T);
  } else {
    f.omega_cmd = command_at(config_.commands, t);
  }
  if (config_.throttle == ThrottleMode::airspeed_pi && engines_ > 0) {
    const double e = V_trim_ - f.z.segment<3>(si::u).norm();
    const airframe::ActuatorChannel& ch = setup_.actuators.channels[3];
    const double lever_trim = setup_.trim.u.throttles(0);
    const double raw = lever_trim + config_.throttle_pi.kp_rad_per_m_s * e +
                       config_.throttle_pi.ki_rad_per_m * (f.airspeed_integral_m + T * e);
    const double lever = std::clamp(raw, ch.min, ch.max);
    if (lever == raw) f.airspeed_integral_m += T * e;  // anti-windup: frozen on a limit
    f.cmd.tail(engines_).setConstant(lever);
  }
}

void Simulator::sample(double t) {
  const double T = config_.controller_dt_s;
  outer_sample(t, main_, true);
  const control::RateInput truth = rate_input(main_.z, main_.cmd, main_.omega_cmd, &sample_forces_);
  // With lagged actuators the forces depend on the plant state only, so the next step's first
  // stage (the same state) can reuse them; ideal actuators take the new command instead.
  sample_forces_valid_ = !config_.ideal_actuators && !continuous();
  control::RateInput in = truth;
  if (noisy_) {
    const long k = std::lround(t / T);
    for (int j = 0; j < 3; ++j) in.omega_rad_s(j) += noise(k, j, config_.rate_noise_sd_rad_s);
  }
  Vec3 u;
  if (continuous()) {
    u = controller_.output(in, controller_state_, &continuous_signals_);
  } else {
    u = controller_.update(in, T);
  }
  // A non-finite command or controller state is a numerical blow-up of the loop: the run ends
  // (`diverged`) before the command reaches the actuators.
  if (fault_.empty()) {
    if (!u.allFinite() || !main_.omega_cmd.allFinite()) {
      fault_ = main_.omega_cmd.allFinite() ? "non-finite surface command from the rate controller"
                                           : "non-finite rate command from the attitude loop";
    } else if (!continuous() && !controller_.state().allFinite()) {
      fault_ = "non-finite rate-controller state";
    }
  }
  if (delay_samples_ > 0) {
    // Pure delay: the command of d samples ago (the trim surfaces before the first d samples).
    delay_line_.push_back(u);
    if (static_cast<long>(delay_line_.size()) > delay_samples_) {
      u = delay_line_.front();
      delay_line_.pop_front();
    } else {
      u = setup_.trim.u.surfaces_rad;
    }
  }
  main_.cmd.head<3>() = u;
  if (reference_ || config_.log_disturbance) {
    last_disturbance_ = disturbance(t, main_.z, main_.cmd, truth);
    if (fault_.empty() && !last_disturbance_.allFinite()) {
      fault_ = "non-finite lumped disturbance (the controller's model G is singular or not finite)";
    }
  }
  if (reference_) {
    Flight& r = reference_->flight;
    outer_sample(t, r, false);
    const control::RateInput rin = rate_input(r.z, r.cmd, r.omega_cmd);
    r.cmd.head<3>() = controller_.nominal_baseline(rin) + reference_->u_l1;
    // u̇_L1,ref = −K_D(u_L1,ref + δ(x_ref, t)): C(s)/λ with λ = 1 (docs/method.md §5).
    reference_->u_l1 +=
        T * (-setup_.rate.K_D * (reference_->u_l1 + disturbance(t, r.z, r.cmd, rin)));
  }
}

namespace {
// One classical Runge-Kutta step of ż = f(t, z) from t over h, in place; f(t, z, ż) writes the
// derivative into its last argument (stage buffers on the stack: Vec has a fixed capacity).
// The vector operations are loops over the entries (the same operations in the same order as
// the Eigen expressions y = z + (h/2) k, z += h/6 (k1 + 2 k2 + 2 k3 + k4), without the dynamic-size
// expression overhead; n ≤ 40).
template <class F>
void rk4_step(Vec& z, double t, double h, F&& f) {
  const Eigen::Index n = z.size();
  Vec k1(n), k2(n), k3(n), k4(n), y(n);
  // Distinct buffers (restrict: lets the compiler vectorise without overlap checks).
  const double* __restrict zp = z.data();
  double* __restrict yp = y.data();
  const auto stage_point = [&](double c, const Vec& k) {
    const double* __restrict kp = k.data();
    for (Eigen::Index i = 0; i < n; ++i) yp[i] = zp[i] + c * kp[i];
  };
  const double half_h = 0.5 * h;
  f(t, z, k1);
  stage_point(half_h, k1);
  f(t + half_h, y, k2);
  stage_point(half_h, k2);
  f(t + half_h, y, k3);
  stage_point(h, k3);
  f(t + h, y, k4);
  const double sixth_h = h / 6.0;
  double* __restrict zw = z.data();
  const double* __restrict a = k1.data();
  const double* __restrict b = k2.data();
  const double* __restrict c = k3.data();
  const double* __restrict d = k4.data();
  for (Eigen::Index i = 0; i < n; ++i)
    zw[i] += sixth_h * (((a[i] + 2.0 * b[i]) + 2.0 * c[i]) + d[i]);
}
}  // namespace

void Simulator::advance(double t) {
  const double h = config_.plant_dt_s;
  if (continuous()) {
    // Plant and controller states together; the surface command follows the controller output
    // at every stage (the attitude loop's rate command and the throttle are held).
    const int n = 12 + nc_;
    Vec w(n + control::kRateStates);
    w.head(n) = main_.z;
    w.tail(control::kRateStates) = controller_state_;
    rk4_step(w, t, h, [&](double ts, const Vec& s, Vec& ds) {
      const Vec z = s.head(n);
      const control::RateState c = s.tail(control::kRateStates);
      Vec cmd = main_.cmd;
      const control::RateInput in = rate_input(z, cmd, main_.omega_cmd);
      cmd.head<3>() = controller_.output(in, c);
      Vec dz(n);
      plant_derivative(ts, z, cmd, dz);
      ds.head(n) = dz;
      ds.tail(control::kRateStates) = controller_.state_derivative(in, c);
    });
    main_.z = w.head(n);
    controller_state_ = w.tail(control::kRateStates);
    if (config_.ideal_actuators) {
      // The surfaces are the controller output at the end of the step.
      main_.cmd.head<3>() =
          controller_.output(rate_input(main_.z, main_.cmd, main_.omega_cmd), controller_state_);
    }
  } else {
    held_command_step(main_, t, sample_forces_valid_ ? &sample_forces_ : nullptr);
  }
  sample_forces_valid_ = false;
  if (reference_) held_command_step(reference_->flight, t, nullptr);
}

void Simulator::held_command_step(Flight& f, double t,
                                  const airframe::ForcesMoments* first_stage_forces) {
  double target[kMaxChannels];
  actuator_targets(f.cmd, target);  // the commands are held over the step
  const airframe::ForcesMoments* forces = first_stage_forces;
  rk4_step(f.z, t, config_.plant_dt_s, [&](double ts, const Vec& z, Vec& dz) {
    plant_derivative(ts, z, f.cmd, target, dz, forces);
    forces = nullptr;  // the first stage only
  });
}

namespace {
// The reason a state is outside the simulated envelope, or nullptr (checked after every plant
// step: no string is built unless the run stops).
const char* outside_envelope(const Vec& z, double V_trim) {
  // One vectorised sum first: it is finite whenever every entry is (barring overflow beyond
  // 1e308, where the exact test below decides); the exact test runs only if it is not.
  double sum = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) sum += z[i];
  if (!std::isfinite(sum) && !z.allFinite()) return "non-finite state";
  if (z.segment<3>(si::p).cwiseAbs().maxCoeff() > 5.0) return "body rate above 5 rad/s";
  const double V = z.segment<3>(si::u).norm();
  if (V < 0.3 * V_trim || V > 3.0 * V_trim) return "airspeed outside 0.3 ... 3 x trim";
  const double h = z(si::altitude);
  if (h < airframe::kIsaMinAltitude_m || h > airframe::kIsaMaxAltitude_m) {
    static_assert(airframe::kIsaMinAltitude_m == -500.0 && airframe::kIsaMaxAltitude_m == 11000.0);
    return "altitude outside the ISA model's band [-500, 11000] m";
  }
  return nullptr;
}
}  // namespace

bool Simulator::within_envelope() const {
  return fault_.empty() && outside_envelope(main_.z, V_trim_) == nullptr &&
         !(continuous() && !controller_state_.allFinite()) &&
         !(reference_ && outside_envelope(reference_->flight.z, V_trim_) != nullptr);
}

std::string Simulator::divergence() const {
  if (!fault_.empty()) return fault_;
  if (const char* why = outside_envelope(main_.z, V_trim_)) return why;
  if (continuous() && !controller_state_.allFinite()) return "non-finite controller state";
  if (reference_) {
    if (const char* why = outside_envelope(reference_->flight.z, V_trim_)) {
      return std::string("reference system: ") + why;
    }
  }
  return {};
}

bool Simulator::surface_on_limit() const {
  if (config_.ideal_actuators) return false;
  for (int j = 0; j < 3; ++j) {
    const airframe::ActuatorChannel& ch = setup_.actuators.channels[static_cast<std::size_t>(j)];
    if (main_.z(12 + j) <= ch.min + 1e-9 || main_.z(12 + j) >= ch.max - 1e-9) return true;
  }
  return false;
}

LogSample Simulator::log_sample(double t) const {
  LogSample ls;
  ls.t_s = t;
  ls.x = main_.z.head<12>();
  ls.x2_rad = attitude_of(ls.x);
  ls.x2_cmd_rad = main_.x2_cmd;
  ls.omega_cmd_rad_s = main_.omega_cmd;
  ls.surfaces_rad = controls(main_.z, main_.cmd).surfaces_rad;
  ls.surface_cmd_rad = main_.cmd.head<3>();
  ls.throttle = engines_ > 0 ? controls(main_.z, main_.cmd).throttles(0) : 0.0;
  ls.signals = continuous() ? continuous_signals_ : controller_.signals();
  if (reference_) {
    ls.reference_omega_rad_s = reference_->flight.z.segment<3>(si::p);
    ls.reference_u_l1_rad = reference_->u_l1;
  }
  if (reference_ || config_.log_disturbance) ls.disturbance = last_disturbance_;
  return ls;
}

}  // namespace detail

SimResult simulate(const ClosedLoopSetup& setup, const SimConfig& c) {
  detail::Simulator sim(setup, c);
  SimResult out;
  out.reference_system = sim.has_reference();
  out.x2_trim_rad = detail::attitude_of(setup.trim.x);
  if (!(plant_steps(c) <= static_cast<double>(kMaxPlantSteps)) ||
      logged_samples(c) > kMaxLoggedSamples) {
    throw Error("sim", "a run is limited to " + std::to_string(kMaxPlantSteps) +
                           " plant steps and " + std::to_string(kMaxLoggedSamples) +
                           " logged samples");
  }
  const long log_every = std::max(1, c.log_every);
  const long steps = std::lround(plant_steps(c));
  const long per_sample = sim.plant_steps_per_sample();
  const double h = c.plant_dt_s;
  out.log.reserve(static_cast<std::size_t>(logged_samples(c)));
  OscillationCriteria criteria;
  criteria.quiet_from_s = events_end_s(c.commands, c.shift_time_s, c.shift_ramp_s);
  CommandChatter chatter(oscillation_window_start(static_cast<double>(steps) * h, criteria),
                         criteria);
  const auto diverged = [&out](const std::string& why, double t) {
    out.status = RunStatus::diverged;
    out.end_time_s = t;
    std::ostringstream os;
    os << why << " at t = " << t << " s";
    out.reason = os.str();
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    try {
      if (k % per_sample == 0) {
        sim.sample(t);
        // A blow-up found at the sample ends the run before its non-finite values are logged.
        if (!sim.fault().empty()) {
          diverged(sim.fault(), t);
          return out;
        }
        if (c.detect_oscillation) chatter.add(t, std::as_const(sim).flight().cmd.head<3>());
      }
      if (k % log_every == 0) out.log.push_back(sim.log_sample(t));
      if (c.progress && k % 2000 == 0) c.progress(t);
      out.end_time_s = t;
      if (k == steps) break;
      sim.advance(t);
    } catch (const Error& e) {
      // The models refuse states outside their range (l1andi::Error); the simulator checks
      // the known ranges first (fault()), this is the backstop: the run's outcome, not a crash.
      diverged(std::string("the model refused the state (") + e.what() + ")", t);
      return out;
    }
    if (!sim.within_envelope()) {  // the message is built only then
      diverged(sim.divergence(), t + h);
      return out;
    }
    if (sim.surface_on_limit()) out.saturation_time_s += h;
  }
  const bool saturated = out.saturation_time_s > c.saturation_limit_s;
  std::ostringstream os;
  if (saturated) os << "a surface sat on a position limit for " << out.saturation_time_s << " s";
  std::optional<Oscillation> o;
  if (c.detect_oscillation) {
    o = sustained_oscillation(out.log, criteria);
    if (!o) o = chatter.result();  // at the controller rate, which the log may alias
  }
  if (o) {
    out.status = RunStatus::unstable;
    out.reason = describe(*o) + (saturated ? "; " + os.str() : std::string());
  } else if (saturated) {
    out.status = RunStatus::saturated;
    out.reason = os.str();
  }
  return out;
}

}  // namespace l1andi::sim
