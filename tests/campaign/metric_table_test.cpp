// The metric table of sim/metric_table.hpp (the names a campaign requirement may judge) against
// what a flown run puts out: the names are exactly the numeric and null leaves of a runs.jsonl
// result's "metrics" (report::scenario_run_json plus the campaign's own
// /prediction_error_over_bound35), and each typed field has the value the output carries.
// A metric added to, renamed in or dropped from the output without the table fails here.
#include "l1andi/sim/metric_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/report/simulation_results.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;

// The JSON pointers of the numeric and null leaves of a metrics object.
void leaves(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [key, v] : j.items()) {
    const std::string p = prefix + "/" + design::escape_pointer_token(key);
    if (v.is_object()) {
      leaves(v, p, out);
    } else if (v.is_number() || v.is_null()) {
      out.insert(p);
    } else {
      ADD_FAILURE() << p << " is neither a number nor null: " << v;
    }
  }
}

// The shipped design with its campaign scenario cut to 3 s (shift at 1.5 s, inside the shipped
// shift-time dispersion's range once that is narrowed to [1, 2] s), flown by L1-ANDI (adaptive:
// bound (35) defined) and NDI (not).
design::Design short_design() {
  nlohmann::json doc = design::read_json_file(
      (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string());
  doc["scenarios"]["cg_shift_wings_level"]["duration_s"] = 3.0;
  doc["scenarios"]["cg_shift_wings_level"]["cg_shift"]["time_s"] = 1.5;
  doc["campaign"]["controllers"] = {"l1andi", "ndi"};
  doc["campaign"]["dispersions"]["shift_time_s"] = {{"uniform", {{"min", 1.0}, {"max", 2.0}}}};
  return design::read_design_document(doc, "short.json");
}

// Run 0 of the design's campaign, as its line of runs.jsonl.
nlohmann::json campaign_line(const design::Design& d) {
  const app::DesignCaseFlyer flyer(d, *d.campaign);
  return report::run_record_json(
      campaign::fly_run(flyer, design::campaign_settings(d, *d.campaign), 0));
}

TEST(MetricTable, NamesAreExactlyTheMetricLeavesOfSimulateAndOfACampaignRun) {
  const design::Design d = short_design();
  const nlohmann::json line = campaign_line(d);
  const std::vector<std::string>& names = sim::metric_names();
  const std::set<std::string> table(names.begin(), names.end());
  EXPECT_EQ(table.size(), names.size()) << "a name appears twice in the table";
  ASSERT_EQ(line.at("results").size(), 2u) << line.dump();
  for (const nlohmann::json& r : line.at("results")) {
    ASSERT_EQ(r.at("status"), "ok") << r.dump();
    std::set<std::string> out;
    leaves(r.at("metrics"), "", out);
    EXPECT_EQ(out, table) << r.at("controller");
  }
  // simulate's metrics (report::scenario_run_json) are the table but the campaign's quotient.
  const app::PreparedDesign p = app::prepare(d);
  const app::ScenarioRun run = app::run_scenario(
      d, p, design::find_scenario(d, d.campaign->scenario), control::ControllerKind::ndi, {},
      false);
  std::set<std::string> simulated;
  leaves(report::scenario_run_json(run).at("metrics"), "", simulated);
  simulated.insert("/prediction_error_over_bound35");
  EXPECT_EQ(simulated, table);
}

TEST(MetricTable, TypedValuesAreTheValuesOfTheOutput) {
  const design::Design d = short_design();
  const app::PreparedDesign p = app::prepare(d);
  const design::ScenarioSpec& s = design::find_scenario(d, d.campaign->scenario);
  for (const control::ControllerKind kind :
       {control::ControllerKind::l1andi, control::ControllerKind::ndi}) {
    const app::ScenarioRun run = app::run_scenario(d, p, s, kind, {}, false);
    const nlohmann::json metrics = report::scenario_run_json(run).at("metrics");
    const sim::ScenarioMetrics typed{run.metrics, run.bound35_deg_s};
    int defined = 0;
    for (const sim::MetricField& f : sim::metric_fields()) {
      const std::optional<double> v = sim::metric_value(typed, f.name);
      if (f.name == "/prediction_error_over_bound35") {
        // Not in scenario_run_json: the campaign adds it as the quotient of two of its leaves.
        ASSERT_EQ(v.has_value(), run.bound35_deg_s.has_value()) << control::to_string(kind);
        if (v) {
          EXPECT_EQ(*v, run.metrics.max_prediction_error_deg_s / *run.bound35_deg_s);
        }
        continue;
      }
      const nlohmann::json& j = metrics.at(nlohmann::json::json_pointer(f.name));
      // Bit-identical: the output carries the same double (or null where it is not finite).
      if (j.is_null()) {
        EXPECT_FALSE(v.has_value()) << f.name << " " << control::to_string(kind);
      } else {
        ASSERT_TRUE(v.has_value()) << f.name << " " << control::to_string(kind);
        EXPECT_EQ(*v, j.get<double>()) << f.name << " " << control::to_string(kind);
        ++defined;
      }
    }
    EXPECT_GE(defined, 20) << "most metrics are defined in a flown run";
  }
  // The campaign's quotient is the quotient of the leaves it sits beside.
  const nlohmann::json line = campaign_line(d);
  for (const nlohmann::json& r : line.at("results")) {
    const nlohmann::json& m = r.at("metrics");
    if (m.at("bound35").is_null()) {
      EXPECT_TRUE(m.at("prediction_error_over_bound35").is_null());
    } else {
      EXPECT_EQ(m.at("prediction_error_over_bound35").get<double>(),
                m.at("max_prediction_error").get<double>() / m.at("bound35").get<double>());
    }
  }
}

TEST(MetricTable, EveryFieldHasAUnitAndAnUnknownNameIsAnError) {
  for (const sim::MetricField& f : sim::metric_fields()) {
    EXPECT_FALSE(f.unit.empty()) << f.name;
    EXPECT_EQ(sim::find_metric(f.name), &f);
  }
  EXPECT_EQ(sim::find_metric("/p/peak_error"), nullptr);
  EXPECT_THROW((void)sim::metric_value(sim::ScenarioMetrics{}, "/p/peak_error"), Error);
  // Undefined is no value, not NaN: an NDI run has no bound (35).
  EXPECT_FALSE(sim::metric_value(sim::ScenarioMetrics{}, "/bound35").has_value());
  EXPECT_FALSE(sim::metric_value(sim::ScenarioMetrics{}, "/prediction_error_over_bound35"));
}

}  // namespace
}  // namespace l1andi
