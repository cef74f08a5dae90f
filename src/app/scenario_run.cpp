#include "l1andi/app/scenario_run.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"

namespace l1andi::app {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// RCAM: CL_max of the cubic post-stall lift curve at α = 18.0° (docs/airframes.md §1.5).
constexpr double kAlphaStallRad = 18.0 * std::numbers::pi / 180.0;
}  // namespace

PreparedDesign prepare(const design::Design& d) {
  PreparedDesign p;
  std::shared_ptr<airframe::AirframeModel> model = design::make_airframe(d);
  p.model = model;
  p.mass = design::mass_properties(d, *model);
  p.nominal = p.mass;
  p.nominal.cg_offset_m.setZero();
  p.actuators = design::actuator_set(d, model->engines());
  const airframe::TrimRequest rq = design::trim_request(d, *model);
  p.trim = airframe::trim(*model, rq, airframe::TrimLimits::from(p.actuators, kAlphaStallRad));
  if (p.trim.status != airframe::TrimStatus::converged &&
      p.trim.status != airframe::TrimStatus::converged_inaccurate) {
    throw design::InputError(d.file, "/flight_condition",
                             std::string("the design does not trim (") + to_string(p.trim.status) +
                                 "): " + p.trim.message + " " + p.trim.binding_limit);
  }
  return p;
}

sim::ClosedLoopSetup closed_loop_setup(const design::Design& d, const PreparedDesign& p,
                                       control::ControllerKind kind) {
  sim::ClosedLoopSetup s;
  s.model = p.model.get();
  s.mass = p.mass;
  s.nominal = p.nominal;
  s.trim = p.trim.point;
  s.actuators = p.actuators;
  control::RateControllerParams rate = d.rate_controller;
  rate.kind = kind;
  s.rate = sim::with_linear_baseline(rate, *p.model, p.nominal, p.trim.point);
  s.outer = d.outer_loop;
  return s;
}

void mark_linear_instability(ScenarioRun& run) {
  if (run.modes.stable || run.result.status == sim::RunStatus::diverged) return;
  const sim::ClosedLoopMode* worst = nullptr;
  for (const sim::ClosedLoopMode& m : run.modes.modes) {
    if (!(m.s.real() < 0.0) && (!worst || m.s.real() > worst->s.real())) worst = &m;
  }
  std::ostringstream os;
  os << "the linearised closed loop at trim is unstable";
  if (!run.modes.finite) os << " (not finite: one controller period from trim blows up)";
  if (worst) {
    os << ": s = " << worst->s.real() << (worst->s.imag() < 0 ? " - " : " + ")
       << std::abs(worst->s.imag()) << "j 1/s (damping " << worst->damping << ", "
       << worst->frequency_rad_s << " rad/s)";
  }
  const std::string previous = run.result.reason;
  run.result.reason = os.str() + (previous.empty() ? std::string() : "; " + previous);
  run.result.status = sim::RunStatus::unstable;
}

analysis::Bound35 controller_bound35(const control::RateControllerParams& p, double d_sigma) {
  // P of A_mᵀP + PA_m = −Q, as the controller's adaptive laws use it.
  const Eigen::Matrix3d P = control::RateController(p).P();
  const Eigen::Vector3d eig_P = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues();
  analysis::Bound35Inputs b;
  b.lambda_min_P = eig_P(0);
  b.lambda_max_P = eig_P(2);
  b.lambda_min_Q = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.Q).eigenvalues()(0);
  b.Gamma = p.Gamma;
  b.boxes = {p.lambda_box, p.theta_box, p.sigma_box, d_sigma};
  return analysis::bound35(b);
}

double bound35_rad_s(const control::RateControllerParams& p) {
  return *controller_bound35(p).from_projection_boxes_rad_s;  // (35)
}

ScenarioRun run_scenario(const design::Design& d, const PreparedDesign& p,
                         const design::ScenarioSpec& s, control::ControllerKind kind,
                         const std::function<void(double)>& progress, bool linearise) {
  const auto start = std::chrono::steady_clock::now();
  ScenarioRun run;
  run.kind = kind;
  const sim::ClosedLoopSetup setup = closed_loop_setup(d, p, kind);
  sim::SimConfig config = s.config;
  config.reference_system = config.reference_system && (kind == control::ControllerKind::l1andi ||
                                                        kind == control::ControllerKind::l1);
  config.progress = progress;
  if (kind == control::ControllerKind::l1 || kind == control::ControllerKind::mrac) {
    // The linear baselines invert B_p of the airframe linearised at this trim point: when that
    // model is not finite or B_p is singular (an extreme design or case), the controller
    // cannot be formed, an outcome of the run (at t = 0), not an internal error.
    try {
      setup.rate.validate();
    } catch (const Error& e) {
      if (e.subject() != "B_p") throw;
      run.result.status = sim::RunStatus::diverged;
      run.result.reason =
          std::string("the controller cannot be formed: ") + e.what() + " at t = 0 s";
      run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return run;
    }
  }
  run.result = sim::simulate(setup, config);
  if (run.result.log.size() >= 2) {
    run.metrics = sim::compute_metrics(run.result, s.metrics_event_s, s.settling_band);
  }
  if (kind != control::ControllerKind::ndi)
    run.bound35_deg_s = bound35_rad_s(setup.rate) * kRadToDeg;
  if (linearise) {
    run.modes = sim::closed_loop_modes(setup, config);
    mark_linear_instability(run);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace l1andi::app
