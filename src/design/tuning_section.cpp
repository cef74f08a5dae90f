#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"

namespace l1andi::design {
namespace {

// RCAM: CL_max of the cubic post-stall lift curve at α = 18.0° (docs/airframes.md §1.5), as `trim`.
constexpr double kStallAlphaRad = 18.0 * std::numbers::pi / 180.0;

tune::Range range(const nlohmann::json& t, const std::string& key, tune::Range fallback,
                  const std::string& file) {
  if (!t.contains(key)) return fallback;
  const tune::Range r{t.at(key).at(0).get<double>(), t.at(key).at(1).get<double>()};
  if (r.max < r.min) {
    throw InputError(file, "/tuning/" + key + "/1",
                     "max must be >= min (" + std::to_string(r.min) + ")");
  }
  return r;
}

std::array<tune::Range, 3> ranges3(const nlohmann::json& t, const std::string& key,
                                   const std::string& file) {
  std::array<tune::Range, 3> out;
  const nlohmann::json& j = t.at(key);
  for (int i = 0; i < 3; ++i) {
    out[i] = {j.at("min").at(i).get<double>(), j.at("max").at(i).get<double>()};
    const std::string at = "/tuning/" + key;
    if (!(out[i].min > 0.0)) {
      throw InputError(file, at + "/min/" + std::to_string(i), "must be > 0");
    }
    if (out[i].max < out[i].min) {
      throw InputError(file, at + "/max/" + std::to_string(i),
                       "max must be >= min (" + std::to_string(out[i].min) + ")");
    }
  }
  return out;
}

}  // namespace

TuningSetup tuning_setup(const Design& d) {
  const std::string& file = d.file;
  const nlohmann::json t = d.document.value("tuning", nlohmann::json::object());
  TuningSetup s;
  tune::TuningSpec& spec = s.spec;
  spec.K_D = range(t, "K_D", spec.K_D, file);
  spec.Gamma = range(t, "Gamma", spec.Gamma, file);
  if (t.contains("Q_diag")) spec.q = ranges3(t, "Q_diag", file);
  if (t.contains("omega_rad_s")) spec.omega_rad_s = ranges3(t, "omega_rad_s", file);
  spec.lambda_min = t.value("lambda_min", std::min(1.0, d.rate_controller.lambda_box.lower(0)));
  if (!t.contains("lambda_min") && !(spec.lambda_min >= tune::kMinLambdaMin)) {
    // The schema's limit of /tuning/lambda_min, for its default.
    std::ostringstream os;
    os << "the tuning's lambda_min defaults to this lower bound, " << spec.lambda_min
       << ", below the smallest " << tune::kMinLambdaMin
       << " the L1 analysis takes (give /tuning/lambda_min)";
    throw InputError(file, "/controller/rate/lambda_box/0", os.str());
  }
  spec.condition_margin = t.value("condition_margin", spec.condition_margin);
  spec.filter_bandwidth_fraction =
      t.value("filter_bandwidth_fraction", spec.filter_bandwidth_fraction);
  spec.adaptation_step_fraction =
      t.value("adaptation_step_fraction", spec.adaptation_step_fraction);
  spec.adaptation_regressor = t.value("adaptation_regressor", spec.adaptation_regressor);
  spec.seed = t.value("seed", spec.seed);
  spec.max_evaluations = t.value("max_evaluations", spec.max_evaluations);
  if (t.contains("zeta_min")) spec.zeta_min = t.at("zeta_min").get<double>();
  spec.zeta_min_frequency_rad_s =
      t.value("zeta_min_frequency_rad_s", spec.zeta_min_frequency_rad_s);
  if (t.contains("tau_min_s")) spec.tau_min_s = t.at("tau_min_s").get<double>();
  spec.mixed_weight = t.value("mixed_weight", spec.mixed_weight);
  spec.sim_max_evaluations = t.value("sim_max_evaluations", spec.sim_max_evaluations);
  if (t.contains("sim_scenarios")) {
    const nlohmann::json& names = t.at("sim_scenarios");
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string name = names.at(k).get<std::string>();
      const bool known = std::any_of(d.scenarios.begin(), d.scenarios.end(),
                                     [&](const ScenarioSpec& sc) { return sc.name == name; });
      if (!known) {
        std::string list;
        for (const ScenarioSpec& sc : d.scenarios) list += (list.empty() ? "" : ", ") + sc.name;
        throw InputError(file, "/tuning/sim_scenarios/" + std::to_string(k),
                         "no scenario '" + name + "' in /scenarios (known: " + list + ")");
      }
      spec.sim_scenarios.push_back(name);
    }
  }
  spec.sample_time_s = d.controller_sample_time_s;
  const std::string objective = t.value("objective", std::string("bound"));
  spec.objective = objective == "sim"     ? tune::Objective::sim
                   : objective == "mixed" ? tune::Objective::mixed
                                          : tune::Objective::bound;
  spec.backend = tune::backend_from_string(t.value("backend", std::string("nlopt")));

  const control::RateControllerParams& rp = d.rate_controller;
  s.start.K_D = rp.K_D;
  s.start.Gamma = rp.Gamma;
  s.start.q = rp.Q.diagonal();
  s.start.omega_rad_s = rp.omega_rad_s;

  const auto model = make_airframe(d);
  const airframe::ActuatorSet actuators = actuator_set(d, model->engines());
  spec.actuator_bandwidth_rad_s = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 3 && k < actuators.channels.size(); ++k) {  // the surfaces
    spec.actuator_bandwidth_rad_s =
        std::min(spec.actuator_bandwidth_rad_s, actuators.channels[k].bandwidth_rad_s);
  }
  const airframe::TrimRequest rq = trim_request(d, *model);
  airframe::MassProperties nominal = rq.mass;
  nominal.cg_offset_m.setZero();
  try {
    s.envelope =
        tune::trim_envelope(*model, rq, d.cg.envelope_min_m, d.cg.envelope_max_m,
                            airframe::TrimLimits::from(actuators, kStallAlphaRad), nominal);
  } catch (const Error& e) {
    throw InputError(file, "/cg/envelope", e.what());
  }
  s.points = tune::envelope_points(s.envelope);

  const nlohmann::json u = t.value("uncertainty", nlohmann::json{{"method", "estimate"}});
  s.uncertainty_method = u.at("method").get<std::string>();
  if (s.uncertainty_method == "given") {
    for (const char* key : {"theta_b", "sigma_b", "d_theta", "d_sigma"}) {
      if (!u.contains(key)) {
        throw InputError(file, "/tuning/uncertainty",
                         std::string("missing ") + key + " (required when method is given)");
      }
    }
    spec.uncertainty = {u.at("theta_b").get<double>(), u.at("sigma_b").get<double>(),
                        u.at("d_theta").get<double>(), u.at("d_sigma").get<double>()};
  } else {
    for (const char* key : {"theta_b", "sigma_b", "d_theta", "d_sigma"}) {
      if (u.contains(key)) {
        throw InputError(file, std::string("/tuning/uncertainty/") + key,
                         "a given bound with method estimate (set method to given, or drop it)");
      }
    }
    tune::UncertaintyEstimateOptions eo;
    eo.rate_max_rad_s = u.value("rate_max_rad_s", eo.rate_max_rad_s);
    eo.rate_levels = u.value("rate_levels", eo.rate_levels);
    eo.margin = u.value("margin", eo.margin);
    eo.cg_transit_s = u.value("cg_transit_s", eo.cg_transit_s);
    s.estimate = tune::estimate_uncertainty(*model, nominal, s.envelope, eo);
    spec.uncertainty = s.estimate->bounds;
  }
  try {
    spec.validate();
  } catch (const Error& e) {
    throw InputError(file, "/tuning/" + e.subject(), e.what());
  }
  return s;
}

std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string file_fnv1a64(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  return fnv1a64(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
}

nlohmann::json tuned_design_document(const Design& d, const tune::Gains& g, bool omega_searched,
                                     const Provenance& p) {
  nlohmann::json doc = d.document;
  nlohmann::json& rate = doc["controller"]["rate"];
  rate["K_D"] = g.K_D;
  rate["Gamma"] = g.Gamma;
  rate["Q_diag"] = {g.q(0), g.q(1), g.q(2)};
  if (omega_searched) rate["omega_rad_s"] = {g.omega_rad_s(0), g.omega_rad_s(1), g.omega_rad_s(2)};
  if (doc["controller"].contains("rationale")) {
    doc["controller"]["rationale"] =
        "Rate-loop gains K_D, Gamma, Q tuned by l1andi tune (see /provenance). Before tuning: " +
        doc["controller"]["rationale"].get<std::string>();
  }
  doc["provenance"] = {{"tool", p.tool},
                       {"backend", p.backend},
                       {"objective", p.objective},
                       {"seed", p.seed},
                       {"status", p.status},
                       {"date_utc", p.date_utc},
                       {"input_design", p.input_design},
                       {"input_design_fnv1a64", p.input_design_fnv1a64}};
  validate_design_document(doc, "tuned design");
  return doc;
}

}  // namespace l1andi::design
