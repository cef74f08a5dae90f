#include "l1andi/report/simulation_results.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "l1andi/report/json_results.hpp"

namespace l1andi::report {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json channel_json(const sim::ChannelMetrics& c) {
  return {{"peak_abs_error_after_event", number(c.peak_abs_error_after_event)},
          {"rms_error_after_event", number(c.rms_error_after_event)},
          {"overshoot_pct", number(c.overshoot_pct)},
          {"settling_time_s", number(c.settling_time_s)}};
}

}  // namespace

nlohmann::json scenario_run_json(const app::ScenarioRun& run) {
  const sim::RunMetrics& m = run.metrics;
  nlohmann::json metrics = nlohmann::json::object();
  for (int j = 0; j < 3; ++j) {
    metrics[sim::channel_name(j)] = channel_json(m.rate[static_cast<std::size_t>(j)]);
    metrics[sim::channel_name(3 + j)] = channel_json(m.attitude[static_cast<std::size_t>(j)]);
  }
  metrics["surface_rate_energy_above_5hz"] = number(m.surface_rate_energy_above_5hz);
  metrics["max_surface_deg"] = number(m.max_surface_deg);
  metrics["peak_surface_rate_deg_s"] = number(m.peak_surface_rate_deg_s);
  metrics["saturation_time_s"] = number(m.saturation_time_s);
  metrics["max_prediction_error"] = number(m.max_prediction_error_deg_s);
  metrics["bound35"] = run.bound35_deg_s ? number(*run.bound35_deg_s) : nlohmann::json();
  metrics["max_reference_deviation_x"] = number(m.max_reference_deviation_x_deg_s);
  metrics["max_reference_deviation_u"] = number(m.max_reference_deviation_u_deg);
  metrics["max_abs_lambda_hat_deviation"] = number(m.max_abs_lambda_hat_deviation);
  metrics["max_abs_theta_hat"] = number(m.max_abs_theta_hat);
  metrics["max_abs_sigma_hat"] = number(m.max_abs_sigma_hat);

  nlohmann::json eig = nlohmann::json::array();
  for (const sim::ClosedLoopMode& mode : run.modes.modes) {
    eig.push_back({{"real", mode.s.real()},
                   {"imag", mode.s.imag()},
                   {"damping", mode.damping},
                   {"frequency_rad_s", mode.frequency_rad_s}});
  }
  return {{"controller", control::to_string(run.kind)},
          {"status", sim::to_string(run.result.status)},
          {"reason", run.result.reason},
          {"end_time_s", run.result.end_time_s},
          {"wall_time_s", run.seconds},
          {"metrics", metrics},
          {"closed_loop_min_damping", run.modes.min_damping},
          {"closed_loop_min_damping_frequency_rad_s", run.modes.min_damping_frequency_rad_s},
          {"closed_loop_stable", run.modes.stable},
          {"closed_loop_neutral_modes", run.modes.neutral},
          {"closed_loop_eigenvalues", eig}};
}

nlohmann::json scenario_json(const design::ScenarioSpec& s, const airframe::ActuatorSet& set) {
  const sim::SimConfig& c = s.config;
  const bool rate = c.loop == sim::LoopKind::rate;
  nlohmann::json commands = nlohmann::json::array();
  for (const sim::CommandSegment& seg : c.commands) {
    const char* shape = seg.shape == sim::CommandSegment::Shape::doublet ? "doublet"
                        : seg.shape == sim::CommandSegment::Shape::ramp  ? "ramp"
                                                                         : "step";
    commands.push_back({{"channel", sim::channel_name(rate ? seg.channel : 3 + seg.channel)},
                        {"shape", shape},
                        {"start_s", seg.start_s},
                        {rate ? "amplitude_deg_s" : "amplitude_deg", seg.amplitude * kDeg},
                        {"duration_s", seg.duration_s},
                        {"edge_s", seg.edge_s}});
  }
  nlohmann::json j = {
      {"name", s.name},
      {"description", s.description},
      {"paper_figures", s.paper_figures},
      {"loop", sim::to_string(c.loop)},
      {"duration_s", c.duration_s},
      {"controller_mode", sim::to_string(c.mode)},
      {"controller_sample_time_s", c.controller_dt_s},
      {"plant_step_s", c.plant_dt_s},
      {"throttle", sim::to_string(c.throttle)},
      {"actuators", c.ideal_actuators ? nlohmann::json("ideal") : actuators_json(set)},
      {"reference_system", c.reference_system},
      {"metrics_event_s", s.metrics_event_s},
      {"settling_band", s.settling_band},
      {"commands", commands}};
  if (c.shift_time_s < 1e29) {
    j["cg_shift"] = {{"time_s", c.shift_time_s},
                     {"to_m", {c.cg_after_m(0), c.cg_after_m(1), c.cg_after_m(2)}},
                     {"ramp_s", c.shift_ramp_s}};
  }
  return j;
}

std::string run_csv(const sim::SimResult& run) {
  std::ostringstream os;
  os.precision(10);
  os << "time_s,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,phi_deg,theta_deg,psi_deg,north_m,"
        "east_m,altitude_m,alpha_deg,beta_deg,p_cmd_deg_s,q_cmd_deg_s,r_cmd_deg_s,alpha_cmd_deg,"
        "beta_cmd_deg,phi_cmd_deg,aileron_deg,elevator_deg,rudder_deg,aileron_cmd_deg,"
        "elevator_cmd_deg,rudder_cmd_deg,throttle_rad,p_hat_deg_s,q_hat_deg_s,r_hat_deg_s,"
        "lambda_hat_p,lambda_hat_q,lambda_hat_r,theta_hat_p,theta_hat_q,theta_hat_r,"
        "sigma_hat_p_deg,sigma_hat_q_deg,sigma_hat_r_deg,u_base_aileron_deg,u_base_elevator_deg,"
        "u_base_rudder_deg,u_ad_aileron_deg,u_ad_elevator_deg,u_ad_rudder_deg,"
        "prediction_error_deg_s";
  if (run.reference_system) {
    os << ",p_ref_deg_s,q_ref_deg_s,r_ref_deg_s,u_l1_ref_aileron_deg,u_l1_ref_elevator_deg,"
          "u_l1_ref_rudder_deg,disturbance_aileron_deg,disturbance_elevator_deg,"
          "disturbance_rudder_deg";
  }
  os << "\n";
  auto put = [&](const Eigen::Vector3d& v, double scale) {
    for (int k = 0; k < 3; ++k) os << ',' << v(k) * scale;
  };
  for (const sim::LogSample& s : run.log) {
    os << s.t_s;
    for (int k = 0; k < 12; ++k) {
      const bool angle = k >= 3 && k <= 8;  // rates and Euler angles in deg(/s)
      os << ',' << s.x(k) * (angle ? kDeg : 1.0);
    }
    os << ',' << s.x2_rad(0) * kDeg << ',' << s.x2_rad(1) * kDeg;
    put(s.omega_cmd_rad_s, kDeg);
    put(s.x2_cmd_rad, kDeg);
    put(s.surfaces_rad, kDeg);
    put(s.surface_cmd_rad, kDeg);
    os << ',' << s.throttle;
    put(s.signals.predictor, kDeg);
    put(s.signals.lambda_hat, 1.0);
    put(s.signals.theta_hat, 1.0);
    put(s.signals.sigma_hat, kDeg);
    put(s.signals.u_baseline, kDeg);
    put(s.signals.u_adaptive, kDeg);
    os << ',' << s.signals.prediction_error_inf * kDeg;
    if (run.reference_system) {
      put(s.reference_omega_rad_s, kDeg);
      put(s.reference_u_l1_rad, kDeg);
      put(s.disturbance, kDeg);
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace l1andi::report
