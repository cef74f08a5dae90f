#pragma once
// The smallest report.json object (and plot traces) that job::render_html draws completely:
// every section (verdict, requirements, advisories, trims, both L1 tables, tuning, a rate-loop
// and an attitude-loop scenario with runs, bounds, claims and assumptions, the campaign with its
// dispersions, requirements and plots, limitations, traceability), with the text `x` in every
// string that is free text in a real report (a design's names, descriptions, requirement IDs and
// texts, paths, the command line, the host, claim and assumption texts). The strings the
// renderer branches on (verdicts, statuses, the loop kind, controller names) keep their fixed
// values, so the page has the same structure whatever `x` is: each '<', '>', '"', '\'' or '&' in
// the output beyond those of render(minimal_report("")) must come from an unescaped `x`.
// Used by tests/fuzz/report_strings_fuzzer.cpp and tests/hardening/report_escaping_test.cpp.
#include <nlohmann/json.hpp>
#include <string>

namespace l1andi::testing {

/// The report; `x` also forms the scenario names and IDs, with suffixes that keep them distinct.
inline nlohmann::json minimal_report(const std::string& x) {
  using nlohmann::json;
  const json metrics_axis = {{"peak_abs_error_after_event", 1.5}};
  auto run = [&](const char* controller, bool adaptive) {
    json r = {{"controller", controller},
              {"status", "ok"},
              {"closed_loop_min_damping", 0.7},
              {"metrics",
               {{"p", metrics_axis},
                {"q", metrics_axis},
                {"r", metrics_axis},
                {"alpha", metrics_axis},
                {"phi", metrics_axis},
                {"surface_rate_energy_above_5hz", 0.25},
                {"max_prediction_error", adaptive ? json(0.5) : json()},
                {"bound35", adaptive ? json(2.0) : json()},
                {"max_reference_deviation_x", adaptive ? json(0.25) : json()}}},
              {"assumptions", json::array()}};
    if (adaptive) {
      r["bound35_ratio"] = 0.25;
      r["bound35_verdict"] = "holds";
      r["bound42_ratio"] = 0.5;
      r["bound42_verdict"] = "not_applicable";
      r["bound42_x_deg_s"] = 0.5;
      r["assumptions"] = {
          {{"id", x + "-35"}, {"bound", "35"}, {"text", x}, {"held", true}, {"evidence", x}},
          {{"id", x + "-42"}, {"bound", "42"}, {"text", x}, {"held", false}, {"evidence", x}}};
    }
    return r;
  };
  auto scenario = [&](const char* loop) {
    return json{
        {"settings",
         {{"paper_figures", x}, {"description", x}, {"metrics_event_s", 12.0}, {"loop", loop}}},
        {"runs", {run("l1andi", true), run("ndi", false)}},
        {"claims",
         {{{"id", x + "-claim"},
           {"claim", x},
           {"status", "reproduced"},
           {"measured", {{{"name", x}, {"value", 1.25}, {"unit", x}}}},
           {"threshold", x},
           {"threshold_value", 0.5},
           {"explanation", x}}}}};
  };
  const json gains = {{"K_D", 10.0}, {"Gamma", 1e5}, {"Q_diag", {1.0, 2.0, 3.0}}};
  auto l1 = [&] {
    return json{
        {"gains", gains},
        {"lambda_min", 0.5},
        {"uncertainty", {{"theta_b", 0.1}, {"sigma_b", 0.2}, {"method", x}}},
        {"time_delay_margin_s", 0.05},
        {"closed_loop_min_damping", 0.3},
        {"closed_loop_min_damping_frequency_rad_s", 28.0},
        {"per_point",
         {{{"point", x},
           {"h1_l1_norm", 1.1},
           {"h1_lower", 1.0},
           {"h1_upper", 1.2},
           {"condition_value_upper", 0.4},
           {"condition_met", true}}}},
        {"worst_point_analysis", {{"bound35", 2.0}, {"bound42_x", 3.0}, {"bound42_u", json()}}},
        {"assumptions", {x, x}}};
  };
  json r;
  r["traceability"] = {{"tool", "l1andi"},    {"version", x},
                       {"git_commit", x},     {"build_type", x},
                       {"compiler", x},       {"cxx_flags", x},
                       {"command_line", x},   {"design_file", x},
                       {"design_sha256", x},  {"rng", x},
                       {"campaign_seed", 42}, {"host", x},
                       {"threads", 2},        {"started_utc", x},
                       {"finished_utc", x},   {"libraries", {{x, x}, {"eigen", x}}}};
  r["verdict"] = {{"overall", "FAIL"},
                  {"pass", 1},
                  {"fail", 1},
                  {"inconclusive", 1},
                  {"failing", {x + "-req1"}}};
  r["flown_gains"] = "tuned";
  r["requirements"] = {
      {{"id", x + "-req1"}, {"text", x}, {"verdict", "FAIL"}, {"evidence", {{"limit", 1.0}}}},
      {{"id", x + "-req2"}, {"text", x}, {"verdict", "PASS"}, {"evidence", {{"gains", x}}}},
      {{"id", x + "-req3"},
       {"text", x},
       {"verdict", "INCONCLUSIVE"},
       {"evidence", json::object()}}};
  r["advisories"] = {{{"id", x + "-adv"},
                      {"text", x},
                      {"finding", "would fail"},
                      {"evidence", {{"damping", 0.032}}}}};
  r["airframe"] = {{"model", x},
                   {"mass_kg", 120000.0},
                   {"trims",
                    {{{"point", x},
                      {"status", x},
                      {"residual_norm", 1e-12},
                      {"alpha_deg", 3.5},
                      {"surfaces_deg", {0.0, -2.0, 0.0}},
                      {"throttle", 0.1}}}}};
  r["l1_design"] = l1();
  r["l1_design_tuned"] = l1();
  r["tuning"] = {{"backend", x},
                 {"status", x},
                 {"objective_before", 2.0},
                 {"objective_after", 1.0},
                 {"evaluations", 100}};
  r["scenarios"] = {{x + "-rate", scenario("rate")}, {x + "-attitude", scenario("attitude")}};
  r["campaign"] = {
      {"runs", 3},
      {"scenario", x},
      {"seed", 7},
      {"dispersions",
       {{{"parameter", x}, {"unit", x}, {"nominal", 0.2}, {"distribution", x}, {"source", x}}}},
      {"requirements",
       {{{"id", x + "-req1"},
         {"controller", "l1andi"},
         {"metric", x},
         {"max", 2.0},
         {"pass_count", 2},
         {"runs", 3},
         {"lower_bound", 0.1},
         {"confidence", 0.95},
         {"verdict", "FAIL"},
         {"worst_runs", {{{"run", 1}, {"value", 3.0}}, {{"run", 2}, {"value", json()}}}}},
        {{"id", x + "-req1"},
         {"controller", "ndi"},
         {"metric", x},
         {"max", 2.0},
         {"pass_count", 3},
         {"runs", 3},
         {"lower_bound", 0.3},
         {"confidence", 0.95},
         {"verdict", "INCONCLUSIVE"},
         {"worst_runs", json::array()}},
        {{"id", x + "-req2"},
         {"controller", "l1andi"},
         {"metric", x},
         {"min", 0.0},
         {"pass_count", 3},
         {"runs", 3},
         {"lower_bound", 0.3},
         {"confidence", 0.95},
         {"verdict", "PASS"},
         {"worst_runs", json::array()}}}}};
  r["limitations"] = {x, x};
  return r;
}

/// The plot traces of minimal_report(x): both scenarios for both controllers, and the campaign.
inline nlohmann::json minimal_traces(const std::string& x) {
  using nlohmann::json;
  json t = json::object();
  const json series = {0.0, 1.0, -0.5};
  json one = {{"t", {0.0, 1.0, 2.0}}};
  for (const char* k : {"p", "q", "r", "elevator", "sigma_hat_q", "alpha", "beta", "phi", "aileron",
                        "rudder", "prediction_error"}) {
    one[k] = series;
  }
  for (const std::string& s : {x + "-rate", x + "-attitude"}) {
    t[s] = {{"l1andi", one}, {"ndi", one}};
  }
  t["__campaign"] = {{"cg_shift_norm_m", {0.3, 0.4, 0.5}},
                     {"metrics",
                      {{x + "-req1", {{"l1andi", {1.0, 3.0, json()}}, {"ndi", {0.5, 1.5, 1.0}}}},
                       {x + "-req2", {{"l1andi", {0.2, 0.1, 0.3}}}}}}};
  return t;
}

}  // namespace l1andi::testing
