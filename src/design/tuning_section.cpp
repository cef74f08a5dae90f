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

tune::Range range(const std::optional<std::array<double, 2>>& given, const std::string& key,
                  tune::Range fallback, const std::string& file) {
  if (!given) return fallback;
  const tune::Range r{(*given)[0], (*given)[1]};
  if (r.max < r.min) {
    throw InputError(file, "/tuning/" + key + "/1",
                     "max must be >= min (" + std::to_string(r.min) + ")");
  }
  return r;
}

std::array<tune::Range, 3> ranges3(const TuningSection::Ranges3& given, const std::string& key,
                                   const std::string& file) {
  std::array<tune::Range, 3> out;
  for (int i = 0; i < 3; ++i) {
    out[i] = {given.min(i), given.max(i)};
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

template <typename T>
void read_if(const nlohmann::json& j, const char* key, std::optional<T>& out) {
  if (j.contains(key)) out = j.at(key).get<T>();
}

}  // namespace

void read_tuning(const nlohmann::json& doc, Design& d) {
  if (!doc.contains("tuning")) return;
  const nlohmann::json& t = doc.at("tuning");
  TuningSection& s = d.tuning;
  for (const char* key : {"K_D", "Gamma"}) {
    if (!t.contains(key)) continue;
    (std::string(key) == "K_D" ? s.K_D : s.Gamma) =
        std::array<double, 2>{t.at(key).at(0).get<double>(), t.at(key).at(1).get<double>()};
  }
  for (const char* key : {"Q_diag", "omega_rad_s"}) {
    if (!t.contains(key)) continue;
    TuningSection::Ranges3 r;
    for (int i = 0; i < 3; ++i) {
      r.min(i) = t.at(key).at("min").at(i).get<double>();
      r.max(i) = t.at(key).at("max").at(i).get<double>();
    }
    (std::string(key) == "Q_diag" ? s.Q_diag : s.omega_rad_s) = r;
  }
  read_if(t, "lambda_min", s.lambda_min);
  read_if(t, "condition_margin", s.condition_margin);
  read_if(t, "filter_bandwidth_fraction", s.filter_bandwidth_fraction);
  read_if(t, "adaptation_step_fraction", s.adaptation_step_fraction);
  read_if(t, "adaptation_regressor", s.adaptation_regressor);
  read_if(t, "zeta_min", s.zeta_min);
  read_if(t, "zeta_min_frequency_rad_s", s.zeta_min_frequency_rad_s);
  read_if(t, "tau_min_s", s.tau_min_s);
  read_if(t, "mixed_weight", s.mixed_weight);
  read_if(t, "seed", s.seed);
  read_if(t, "max_evaluations", s.max_evaluations);
  read_if(t, "sim_max_evaluations", s.sim_max_evaluations);
  read_if(t, "sim_scenarios", s.sim_scenarios);
  read_if(t, "objective", s.objective);
  read_if(t, "backend", s.backend);
  if (t.contains("uncertainty")) {
    const nlohmann::json& u = t.at("uncertainty");
    TuningSection::Uncertainty& su = s.uncertainty;
    su.method = u.at("method").get<std::string>();
    read_if(u, "theta_b", su.theta_b);
    read_if(u, "sigma_b", su.sigma_b);
    read_if(u, "d_theta", su.d_theta);
    read_if(u, "d_sigma", su.d_sigma);
    read_if(u, "rate_max_rad_s", su.rate_max_rad_s);
    read_if(u, "rate_levels", su.rate_levels);
    read_if(u, "margin", su.margin);
    read_if(u, "cg_transit_s", su.cg_transit_s);
  }
}

TuningSettings tuning_setup(const Design& d) {
  const std::string& file = d.file;
  const TuningSection& t = d.tuning;
  TuningSettings s;
  tune::TuningSpec& spec = s.spec;
  spec.K_D = range(t.K_D, "K_D", spec.K_D, file);
  spec.Gamma = range(t.Gamma, "Gamma", spec.Gamma, file);
  if (t.Q_diag) spec.q = ranges3(*t.Q_diag, "Q_diag", file);
  if (t.omega_rad_s) spec.omega_rad_s = ranges3(*t.omega_rad_s, "omega_rad_s", file);
  spec.lambda_min = t.lambda_min.value_or(std::min(1.0, d.rate_controller.lambda_box.lower(0)));
  if (!t.lambda_min && !(spec.lambda_min >= tune::kMinLambdaMin)) {
    // The schema's limit of /tuning/lambda_min, for its default.
    std::ostringstream os;
    os << "the tuning's lambda_min defaults to this lower bound, " << spec.lambda_min
       << ", below the smallest " << tune::kMinLambdaMin
       << " the L1 analysis takes (give /tuning/lambda_min)";
    throw InputError(file, "/controller/rate/lambda_box/0", os.str());
  }
  spec.condition_margin = t.condition_margin.value_or(spec.condition_margin);
  spec.filter_bandwidth_fraction =
      t.filter_bandwidth_fraction.value_or(spec.filter_bandwidth_fraction);
  spec.adaptation_step_fraction =
      t.adaptation_step_fraction.value_or(spec.adaptation_step_fraction);
  spec.adaptation_regressor = t.adaptation_regressor.value_or(spec.adaptation_regressor);
  spec.seed = t.seed.value_or(spec.seed);
  spec.max_evaluations = t.max_evaluations.value_or(spec.max_evaluations);
  if (t.zeta_min) spec.zeta_min = *t.zeta_min;
  spec.zeta_min_frequency_rad_s =
      t.zeta_min_frequency_rad_s.value_or(spec.zeta_min_frequency_rad_s);
  if (t.tau_min_s) spec.tau_min_s = *t.tau_min_s;
  spec.mixed_weight = t.mixed_weight.value_or(spec.mixed_weight);
  spec.sim_max_evaluations = t.sim_max_evaluations.value_or(spec.sim_max_evaluations);
  if (t.sim_scenarios) {
    const std::vector<std::string>& names = *t.sim_scenarios;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string& name = names[k];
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
  const std::string objective = t.objective.value_or("bound");
  spec.objective = objective == "sim"     ? tune::Objective::sim
                   : objective == "mixed" ? tune::Objective::mixed
                                          : tune::Objective::bound;
  spec.backend = tune::backend_from_string(t.backend.value_or("nlopt"));

  const control::RateControllerParams& rp = d.rate_controller;
  s.start.K_D = rp.K_D;
  s.start.Gamma = rp.Gamma;
  s.start.q = rp.Q.diagonal();
  s.start.omega_rad_s = rp.omega_rad_s;

  const TuningSection::Uncertainty& u = t.uncertainty;
  s.uncertainty_method = u.method;
  const std::pair<const char*, const std::optional<double>*> bounds[] = {
      {"theta_b", &u.theta_b}, {"sigma_b", &u.sigma_b}, {"d_theta", &u.d_theta},
      {"d_sigma", &u.d_sigma}};
  if (s.uncertainty_method == "given") {
    for (const auto& [key, value] : bounds) {
      if (!value->has_value()) {
        throw InputError(file, "/tuning/uncertainty",
                         std::string("missing ") + key + " (required when method is given)");
      }
    }
    spec.uncertainty = {*u.theta_b, *u.sigma_b, *u.d_theta, *u.d_sigma};
  } else {
    for (const auto& [key, value] : bounds) {
      if (value->has_value()) {
        throw InputError(file, std::string("/tuning/uncertainty/") + key,
                         "a given bound with method estimate (set method to given, or drop it)");
      }
    }
    tune::UncertaintyEstimateOptions& eo = s.estimate_options;
    eo.rate_max_rad_s = u.rate_max_rad_s.value_or(eo.rate_max_rad_s);
    eo.rate_levels = u.rate_levels.value_or(eo.rate_levels);
    eo.margin = u.margin.value_or(eo.margin);
    eo.cg_transit_s = u.cg_transit_s.value_or(eo.cg_transit_s);
  }
  return s;
}

Design with_rate_gains(const Design& d, const tune::Gains& g) {
  Design out = d;
  control::RateControllerParams& r = out.rate_controller;
  r.K_D = g.K_D;
  r.Gamma = g.Gamma;
  r.Q = g.q.asDiagonal();
  r.omega_rad_s = g.omega_rad_s;
  nlohmann::json doc = resolved_document(d);
  nlohmann::json& rate = doc["controller"]["rate"];
  rate["K_D"] = g.K_D;
  rate["Gamma"] = g.Gamma;
  rate["Q_diag"] = {g.q(0), g.q(1), g.q(2)};
  rate["omega_rad_s"] = {g.omega_rad_s(0), g.omega_rad_s(1), g.omega_rad_s(2)};
  out.resolved_json = doc.dump();
  return out;
}

Design with_campaign_runs(const Design& d, long runs) {
  Design out = d;
  if (!out.campaign) return out;
  out.campaign->runs = runs;
  nlohmann::json doc = resolved_document(d);
  doc["campaign"]["runs"] = runs;
  out.resolved_json = doc.dump();
  return out;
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
  nlohmann::json doc = resolved_document(d);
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
