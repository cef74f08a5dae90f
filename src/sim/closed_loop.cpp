#include "l1andi/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/core/error.hpp"

namespace l1andi::sim {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::saturated:
      return "saturated";
  }
  return "unknown";
}

namespace {

using airframe::StateVector;
namespace si = airframe::state_index;

// CG offset at time t: the trim offset before the event, then a step or a linear ramp.
Vec3 cg_at(double t, const Vec3& before, const SimConfig& c) {
  if (t < c.shift_time_s) return before;
  if (c.shift_ramp_s <= 0.0) return c.cg_after_m;
  const double s = std::min(1.0, (t - c.shift_time_s) / c.shift_ramp_s);
  return before + s * (c.cg_after_m - before);
}

// Why the state is outside the simulation envelope, or "".
std::string divergence(const Eigen::VectorXd& z, double trim_airspeed) {
  if (!z.allFinite()) return "non-finite state";
  if (z.segment<3>(si::p).cwiseAbs().maxCoeff() > 5.0) return "body rate above 5 rad/s";
  const double V = z.segment<3>(si::u).norm();
  if (V < 0.3 * trim_airspeed || V > 3.0 * trim_airspeed)
    return "airspeed outside 0.3 ... 3 x trim";
  const double h = z(si::altitude);
  if (h < airframe::kIsaMinAltitude_m || h > airframe::kIsaMaxAltitude_m) {
    return "altitude outside the ISA troposphere";
  }
  return {};
}

}  // namespace

SimResult simulate_rate_loop(const airframe::AirframeModel& model,
                             const airframe::MassProperties& mass,
                             const airframe::MassProperties& nominal,
                             const airframe::OperatingPoint& trim,
                             const airframe::ActuatorSet& actuators,
                             control::RateController& controller, const RateCommand& command,
                             const SimConfig& c) {
  if (!(c.plant_dt_s > 0.0) || !(c.controller_dt_s > 0.0) || !(c.duration_s > 0.0)) {
    throw Error("sim", "simulation steps and duration must be > 0");
  }
  const long per_sample = std::lround(c.controller_dt_s / c.plant_dt_s);
  if (per_sample < 1 || std::abs(per_sample * c.plant_dt_s - c.controller_dt_s) > 1e-12) {
    throw Error("sim", "the controller step must be a whole multiple of the plant step");
  }
  const int nc = static_cast<int>(actuators.channels.size());
  const int engines = model.engines();
  if (nc != 3 + engines) throw Error("sim", "the actuator set must have 3 surfaces + the engines");

  // z = [12 rigid-body states; actuator positions (surfaces, throttles)].
  Eigen::VectorXd z(12 + nc);
  z.head<12>() = trim.x;
  z.segment<3>(12) = trim.u.surfaces_rad;
  z.tail(engines) = trim.u.throttles;
  Eigen::VectorXd cmd(nc);
  cmd.head<3>() = trim.u.surfaces_rad;
  cmd.tail(engines) = trim.u.throttles;  // throttles held at trim
  const double V_trim = trim.x.segment<3>(si::u).norm();

  auto controls_of = [&](const Eigen::VectorXd& s) {
    airframe::Controls u;
    const Eigen::VectorXd pos = c.ideal_actuators ? cmd : Eigen::VectorXd(s.tail(nc));
    u.surfaces_rad = pos.head<3>();
    u.throttles = pos.tail(engines);
    return u;
  };
  auto derivative = [&](double t, const Eigen::VectorXd& s) {
    airframe::MassProperties m = mass;
    m.cg_offset_m = cg_at(t, mass.cg_offset_m, c);
    Eigen::VectorXd ds(12 + nc);
    ds.head<12>() = airframe::plant_derivative(model, m, s.head<12>(), controls_of(s));
    ds.tail(nc) =
        c.ideal_actuators ? Eigen::VectorXd::Zero(nc) : actuators.derivative(s.tail(nc), cmd);
    return ds;
  };

  SimResult out;
  const long steps = std::lround(c.duration_s / c.plant_dt_s);
  const double h = c.plant_dt_s;
  controller.reset();
  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    const bool sample = k % per_sample == 0, logged = k % std::max(1, c.log_every) == 0;
    const Eigen::Vector3d xc = sample || logged ? command(t) : Eigen::Vector3d::Zero();
    if (sample) {
      const airframe::RateDynamics rd =
          airframe::nominal_rate_dynamics(model, nominal, z.head<12>(), controls_of(z));
      control::RateInput in;
      in.omega_rad_s = z.segment<3>(si::p);
      in.omega_cmd_rad_s = xc;
      in.f1 = rd.f1;
      in.G1 = rd.G1;
      cmd.head<3>() = controller.update(in, c.controller_dt_s);  // ideal actuators: used as is
    }
    if (logged) {
      LogSample ls;
      ls.t_s = t;
      ls.x = z.head<12>();
      ls.omega_cmd_rad_s = xc;
      ls.surfaces_rad = controls_of(z).surfaces_rad;
      ls.surface_cmd_rad = cmd.head<3>();
      ls.signals = controller.signals();
      out.log.push_back(ls);
    }
    out.end_time_s = t;
    if (k == steps) break;
    // Classical RK4 over one plant step, commands held.
    const Eigen::VectorXd k1 = derivative(t, z);
    const Eigen::VectorXd k2 = derivative(t + 0.5 * h, z + 0.5 * h * k1);
    const Eigen::VectorXd k3 = derivative(t + 0.5 * h, z + 0.5 * h * k2);
    const Eigen::VectorXd k4 = derivative(t + h, z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (const std::string why = divergence(z, V_trim); !why.empty()) {
      out.status = RunStatus::diverged;
      out.end_time_s = t + h;
      std::ostringstream os;
      os << why << " at t = " << t + h << " s";
      out.reason = os.str();
      return out;
    }
    if (!c.ideal_actuators) {
      for (int j = 0; j < 3; ++j) {
        const airframe::ActuatorChannel& ch = actuators.channels[static_cast<std::size_t>(j)];
        if (z(12 + j) <= ch.min + 1e-9 || z(12 + j) >= ch.max - 1e-9) {
          out.saturation_time_s += h;
          break;
        }
      }
    }
  }
  if (out.saturation_time_s > 1.0) {
    out.status = RunStatus::saturated;
    out.reason =
        "a surface sat on a position limit for " + std::to_string(out.saturation_time_s) + " s";
  }
  return out;
}

}  // namespace l1andi::sim
