#include "l1andi/report/tune_json.hpp"

#include <cmath>

namespace l1andi::report {
namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v(0), v(1), v(2)}; }

nlohmann::json figures_json(const tune::TuningFigures& f) {
  nlohmann::json c = nlohmann::json::array();
  for (const tune::ConstraintValue& k : f.constraints) {
    c.push_back({{"name", k.name},
                 {"value", k.value},
                 {"limit", k.limit},
                 {"sense", k.lower_limit ? ">=" : "<="},
                 {"met", k.normalised() <= 0.0}});
  }
  return {{"K_D", f.gains.K_D},
          {"Gamma", f.gains.Gamma},
          {"Q", vec3(f.gains.q)},
          {"omega_rad_s", vec3(f.gains.omega_rad_s)},
          {"objective_gamma1_over_sqrt_Gamma", finite_or_null(f.objective)},
          {"h1_l1_norm_worst", f.h1_worst},
          {"h1_l1_norm_worst_upper", f.h1_worst_upper},
          {"worst_point", f.worst_point},
          {"condition_value", f.condition_value},
          {"condition_value_upper", f.condition_value_upper},
          {"Theta_mimo", f.Theta},
          {"lambda_min_P", f.lambda_min_P},
          {"Gamma_lambda_min_P", f.gains.Gamma * f.lambda_min_P},
          {"bound35", f.bound35},
          {"gamma1", finite_or_null(f.gamma1)},
          {"bound42_x", finite_or_null(f.objective)},
          {"time_delay_margin_s", f.time_delay_margin_s},
          {"closed_loop_min_damping", f.damping ? nlohmann::json(f.damping->damping) : nullptr},
          {"closed_loop_min_damping_frequency_rad_s",
           f.damping ? nlohmann::json(f.damping->frequency_rad_s) : nullptr},
          {"closed_loop_stable", f.damping ? nlohmann::json(f.damping->stable) : nullptr},
          {"sim_objective", f.sim ? nlohmann::json(f.sim->value) : nullptr},
          {"sim_objective_per_scenario",
           f.sim ? nlohmann::json(f.sim->per_scenario) : nlohmann::json(nullptr)},
          {"sim_status", f.sim ? nlohmann::json(f.sim->status) : nlohmann::json(nullptr)},
          {"mixed_objective", f.mixed ? nlohmann::json(*f.mixed) : nullptr},
          {"constraints", c}};
}

}  // namespace

nlohmann::json tune_summary_json(const tune::TuningSpec& spec, const tune::TuneResult& r,
                                 const std::string& uncertainty_method,
                                 const std::optional<tune::UncertaintyEstimate>& estimate) {
  nlohmann::json j;
  j["backend"] = tune::to_string(r.backend);
  j["objective"] = tune::to_string(spec.objective);
  j["status"] = tune::to_string(r.status);
  j["message"] = r.message;
  j["objective_before"] = finite_or_null(r.objective_before);
  j["objective_after"] = finite_or_null(r.objective_after);
  j["K_D"] = r.after.gains.K_D;
  j["Gamma"] = r.after.gains.Gamma;
  j["Q"] = vec3(r.after.gains.q);
  j["omega_rad_s"] = vec3(r.after.gains.omega_rad_s);
  j["condition_value"] = r.after.condition_value_upper;
  j["zeta_min"] = spec.zeta_min ? nlohmann::json(*spec.zeta_min) : nullptr;
  j["closed_loop_min_damping"] =
      r.after.damping ? nlohmann::json(r.after.damping->damping) : nullptr;
  j["closed_loop_min_damping_frequency_rad_s"] =
      r.after.damping ? nlohmann::json(r.after.damping->frequency_rad_s) : nullptr;
  j["tau_min_s"] = spec.tau_min_s ? nlohmann::json(*spec.tau_min_s) : nullptr;
  j["time_delay_margin_s"] = r.after.time_delay_margin_s;
  if (spec.objective != tune::Objective::bound) {
    j["sim_scenarios"] = spec.sim_scenarios;
    j["sim_evaluations"] = r.sim_evaluations;
    if (spec.objective == tune::Objective::mixed) j["mixed_weight"] = spec.mixed_weight;
  }
  j["worst_point"] = r.after.worst_point;
  j["active_constraints"] = r.active_constraints;
  if (r.status == tune::TuneStatus::infeasible) {
    j["infeasible_constraint"] = r.infeasible_constraint;
    j["infeasible_violation"] = r.infeasible_violation;
  }
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["seed"] = spec.seed;
  j["lambda_min"] = spec.lambda_min;
  nlohmann::json u = {{"method", uncertainty_method},
                      {"theta_b", spec.uncertainty.theta_b},
                      {"sigma_b", spec.uncertainty.sigma_b},
                      {"d_theta", spec.uncertainty.d_theta},
                      {"d_sigma", spec.uncertainty.d_sigma}};
  if (estimate) {
    u["fit_without_margin"] = {{"theta_b", estimate->fit.theta_b},
                               {"sigma_b", estimate->fit.sigma_b},
                               {"d_theta", estimate->fit.d_theta},
                               {"d_sigma", estimate->fit.d_sigma}};
    u["theta_point"] = estimate->theta_point;
    u["sigma_point"] = estimate->sigma_point;
    u["samples"] = estimate->samples;
    u["how"] = estimate->method;
  }
  j["uncertainty"] = u;
  j["before"] = figures_json(r.before);
  j["after"] = figures_json(r.after);
  if (r.bound_optimal) j["bound_optimal"] = figures_json(*r.bound_optimal);
  const analysis::L1DesignAnalysis& a = r.analysis_after;
  j["analysis_at_worst_point"] = {
      {"h1_l1_norm", a.h1.value},
      {"h1_l1_norm_upper", a.h1.upper},
      {"lambda_scan_h1_worst", a.lambda_scan.h1_worst},
      {"lambda_scan_h1_worst_lambda", a.lambda_scan.h1_worst_lambda},
      {"bound35", a.bound35},
      {"gamma1", a.mimo.gamma1 ? nlohmann::json(*a.mimo.gamma1) : nullptr},
      {"gamma2", a.mimo.gamma2 ? nlohmann::json(*a.mimo.gamma2) : nullptr},
      {"bound42_x", a.mimo.bound42_x ? nlohmann::json(*a.mimo.bound42_x) : nullptr},
      {"bound42_u", a.mimo.bound42_u ? nlohmann::json(*a.mimo.bound42_u) : nullptr}};
  return j;
}

nlohmann::json tune_history_json(const tune::TuneResult& r) {
  nlohmann::json ev = nlohmann::json::array();
  for (const tune::EvaluationRecord& e : r.history) {
    ev.push_back({{"index", e.index},
                  {"K_D", e.gains.K_D},
                  {"Gamma", e.gains.Gamma},
                  {"Q", vec3(e.gains.q)},
                  {"omega_rad_s", vec3(e.gains.omega_rad_s)},
                  {"stage", e.stage},
                  {"objective", finite_or_null(e.objective)},
                  {"sim_objective", e.sim_objective ? nlohmann::json(*e.sim_objective) : nullptr},
                  {"closed_loop_min_damping", e.damping ? nlohmann::json(*e.damping) : nullptr},
                  {"constraints", e.constraints}});
  }
  return {{"constraint_names", r.constraint_names}, {"evaluations", ev}};
}

}  // namespace l1andi::report
