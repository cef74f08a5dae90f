#include "l1andi/app/tuning_closed_loop.hpp"

#include <cmath>
#include <exception>
#include <memory>

#include "l1andi/design/tuning.hpp"

namespace l1andi::app {

design::Design with_gains(const design::Design& d, const tune::Gains& g) {
  return design::with_rate_gains(d, g);
}

sim::SimConfig damping_config(const design::Design& d) {
  sim::SimConfig c;
  c.controller_dt_s = c.plant_dt_s = d.controller_sample_time_s;
  c.loop = sim::LoopKind::rate;
  c.mode = sim::ControllerMode::sampled;
  c.throttle = sim::ThrottleMode::hold;
  c.ideal_actuators = false;  // limited, first-order actuators
  return c;
}

double rate_error_integral(const sim::SimResult& r) {
  namespace si = airframe::state_index;
  double J = 0.0;
  for (std::size_t k = 1; k < r.log.size(); ++k) {
    const sim::LogSample &a = r.log[k - 1], &b = r.log[k];
    const double ea = (a.x.segment<3>(si::p) - a.omega_cmd_rad_s).squaredNorm();
    const double eb = (b.x.segment<3>(si::p) - b.omega_cmd_rad_s).squaredNorm();
    J += 0.5 * (ea + eb) * (b.t_s - a.t_s);
  }
  return J;
}

double penalised_rate_error(const sim::SimResult& r, double duration_s) {
  const double K = kSimPenaltyRate, T = duration_s;
  const double J = rate_error_integral(r);
  if (!std::isfinite(J)) return 2.0 * K * T;
  switch (r.status) {
    case sim::RunStatus::diverged:
      return J + K * (2.0 * T - r.end_time_s);
    case sim::RunStatus::saturated:
      return J + K * r.saturation_time_s;
    case sim::RunStatus::unstable:  // a limit cycle: as bad as a whole run on a limit
      return J + K * T;
    default:
      return J;
  }
}

tune::ClosedLoopModel tuning_closed_loop(const design::Design& d, const tune::TuningSpec& spec) {
  struct Shared {
    design::Design design;
    PreparedDesign prepared;
    sim::ClosedLoopSetup setup;  // L1-ANDI at the nominal trim, with the design's gains
    sim::SimConfig config;
    std::vector<design::ScenarioSpec> scenarios;
    double min_frequency_rad_s = 0.0;
  };
  auto s = std::make_shared<Shared>();
  s->design = d;
  s->prepared = prepare(d);
  s->setup = closed_loop_setup(d, s->prepared, control::ControllerKind::l1andi);
  s->config = damping_config(d);
  s->min_frequency_rad_s = spec.zeta_min_frequency_rad_s;
  for (const std::string& name : spec.sim_scenarios) {
    design::ScenarioSpec sc = design::find_scenario(d, name);
    sc.config.reference_system = false;  // a second airframe that does not act on the first
    sc.config.progress = nullptr;
    s->scenarios.push_back(sc);
  }

  tune::ClosedLoopModel m;
  m.damping_point = "nominal";
  // closed_loop_setup copies /controller/rate into setup.rate and leaves L1-ANDI's gains as they
  // are, so replacing them here is closed_loop_setup(with_gains(d, g), …) without the copies.
  m.damping = [s](const tune::Gains& g) {
    sim::ClosedLoopSetup setup = s->setup;
    setup.rate.K_D = g.K_D;
    setup.rate.Gamma = g.Gamma;
    setup.rate.Q = g.q.asDiagonal();
    setup.rate.omega_rad_s = g.omega_rad_s;
    try {
      const sim::ClosedLoopModes modes = sim::closed_loop_modes(setup, s->config);
      tune::DampingFigure f;
      f.damping = sim::min_damping_above(modes, s->min_frequency_rad_s);
      f.frequency_rad_s = 0.0;
      for (const sim::ClosedLoopMode& mode : modes.modes) {  // least damped first
        if (mode.frequency_rad_s >= s->min_frequency_rad_s) {
          f.frequency_rad_s = mode.frequency_rad_s;
          break;
        }
      }
      f.stable = modes.stable;
      return f;
    } catch (const std::exception&) {
      return tune::DampingFigure{-1.0, 0.0, false};
    }
  };
  m.sim_cost = [s](const tune::Gains& g) {
    tune::SimCost c;
    const design::Design dg = with_gains(s->design, g);
    for (const design::ScenarioSpec& sc : s->scenarios) {
      double J = 2.0 * kSimPenaltyRate * sc.config.duration_s;
      std::string status = "failed";
      try {
        const ScenarioRun run = run_scenario(dg, s->prepared, sc, control::ControllerKind::l1andi);
        J = penalised_rate_error(run.result, sc.config.duration_s);
        status = sim::to_string(run.result.status);
      } catch (const std::exception&) {
      }
      c.per_scenario.push_back(J);
      c.status.push_back(status);
      c.value += J;
    }
    return c;
  };
  return m;
}

}  // namespace l1andi::app
