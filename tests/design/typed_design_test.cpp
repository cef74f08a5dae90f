// What the loader returns instead of JSON: the typed actuator channels and /tuning section, the
// canonical resolved text, and the designs derived from a design (other gains, another campaign
// run count) with their text kept in step with the typed fields.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"
#include "support/design.hpp"

namespace l1andi::design {
namespace {

using nlohmann::json;
using testing::catch_input_error;

const std::string kCruisePath =
    (std::filesystem::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(TypedDesign, ActuatorChannelsAreReadInTheFileUnitsAndReplaceOnlyTheKeysGiven) {
  const Design d = read_design(
      kCruisePath,
      {{"/actuators/channels/rudder", json::parse(R"({"max": 20.0, "confirmed": false})")}});
  const ActuatorChannelOverride& a = d.actuator_channels.at("aileron");
  EXPECT_EQ(*a.bandwidth_rad_s, 60.0);
  EXPECT_EQ(*a.min, -21.5);  // deg, as in the file
  EXPECT_EQ(*a.rate_limit, 80.0);
  const ActuatorChannelOverride& r = d.actuator_channels.at("rudder");
  EXPECT_FALSE(r.min.has_value());
  EXPECT_FALSE(r.bandwidth_rad_s.has_value());
  const airframe::ActuatorSet set = actuator_set(d, 2);
  EXPECT_EQ(set.channels[0].min, -21.5 * kDeg);
  EXPECT_EQ(set.channels[2].max, 20.0 * kDeg);
  EXPECT_EQ(set.channels[2].min, airframe::paper_actuators(2).channels[2].min);  // kept
  EXPECT_FALSE(set.channels[2].confirmed);
}

TEST(TypedDesign, ResolvedTextIsTheCompactDumpOfTheDocumentWithOverrides) {
  const Design d = read_design(kCruisePath, {{"/mass/mass_kg", json(130000.5)}});
  json doc = read_json_file(kCruisePath);
  doc["mass"]["mass_kg"] = 130000.5;
  EXPECT_EQ(d.resolved_json, doc.dump());
  EXPECT_EQ(resolved_document(d), doc);
  EXPECT_EQ(design_file_text(d), doc.dump(2) + "\n");
}

TEST(TypedDesign, ScenarioKnowsWhetherItsShiftTargetIsItsOwn) {
  const Design d = read_design(
      kCruisePath, {{"/scenarios/rate_commands/cg_shift/to_m", json::array({0.1, 0.0, 0.0})}});
  for (const ScenarioSpec& s : d.scenarios) {
    EXPECT_EQ(s.own_cg_shift_target, s.name == "rate_commands") << s.name;
  }
}

// A /tuning that does not fit the design is tuning_setup's error, not the loader's: the design
// still loads (and trims and flies).
TEST(TypedDesign, TuningSectionIsReadAsWrittenAndCheckedByTuningSetup) {
  const Design d = read_design(
      kCruisePath, {{"/tuning/K_D", json::array({5.0, 2.0})}, {"/tuning/seed", json(7)}});
  ASSERT_TRUE(d.tuning.K_D.has_value());
  EXPECT_EQ((*d.tuning.K_D)[0], 5.0);
  EXPECT_EQ(*d.tuning.seed, 7ul);
  EXPECT_EQ(*d.tuning.zeta_min, 0.1);
  EXPECT_FALSE(d.tuning.Gamma.has_value());
  const InputError e = catch_input_error([&] { (void)tuning_setup(d); });
  EXPECT_EQ(e.file(), kCruisePath);
  EXPECT_EQ(e.pointer(), "/tuning/K_D/1");
  EXPECT_EQ(e.message(), "max must be >= min (5.000000)");

  const Design g = read_design(
      kCruisePath, {{"/tuning/uncertainty", json::parse(R"({"method": "given", "theta_b": 0.1,
                      "sigma_b": 0.2, "d_theta": 0.01, "d_sigma": 0.02})")}});
  const TuningSettings s = tuning_setup(g);
  EXPECT_EQ(s.uncertainty_method, "given");
  EXPECT_EQ(s.spec.uncertainty.sigma_b, 0.2);
  EXPECT_EQ(s.spec.seed, 1ul);  // the default
  EXPECT_EQ(s.spec.sim_scenarios, std::vector<std::string>{"cg_shift_wings_level"});
}

TEST(TypedDesign, WithRateGainsChangesTheTypedGainsAndTheTextTogether) {
  const Design d = read_design(kCruisePath);
  tune::Gains g;
  g.K_D = 12.345678901234567;
  g.Gamma = 2345.0;
  g.q = Eigen::Vector3d(1.5, 2.5, 0.1 + 0.2);
  g.omega_rad_s = Eigen::Vector3d(4.0, 5.0, 6.0);
  const Design t = with_rate_gains(d, g);
  EXPECT_EQ(t.rate_controller.K_D, g.K_D);
  EXPECT_EQ(t.rate_controller.Q(2, 2), g.q(2));
  json doc = resolved_document(d);
  doc["controller"]["rate"]["K_D"] = g.K_D;
  doc["controller"]["rate"]["Gamma"] = g.Gamma;
  doc["controller"]["rate"]["Q_diag"] = {g.q(0), g.q(1), g.q(2)};
  doc["controller"]["rate"]["omega_rad_s"] = {4.0, 5.0, 6.0};
  EXPECT_EQ(t.resolved_json, doc.dump());
  // The text reads back as the same gains, bit for bit.
  const Design back = read_design_text(design_file_text(t), "flown");
  EXPECT_EQ(back.rate_controller.K_D, g.K_D);
  EXPECT_EQ(back.rate_controller.Q(2, 2), g.q(2));
  EXPECT_EQ(back.resolved_json, t.resolved_json);
  EXPECT_EQ(d.resolved_json, read_design(kCruisePath).resolved_json);  // the input untouched
}

TEST(TypedDesign, WithCampaignRunsSetsTheRunCountWhereThereIsACampaign) {
  const Design d = read_design(kCruisePath);
  ASSERT_TRUE(d.campaign.has_value());
  const Design c = with_campaign_runs(d, 7);
  EXPECT_EQ(c.campaign->runs, 7);
  EXPECT_EQ(resolved_document(c).at("/campaign/runs"_json_pointer), json(7));
  json doc = resolved_document(d);
  doc["campaign"]["runs"] = 7;
  EXPECT_EQ(c.resolved_json, doc.dump());

  json no_campaign = resolved_document(d);
  no_campaign.erase("campaign");
  const Design n = read_design_text(no_campaign.dump(), "nc");
  EXPECT_EQ(with_campaign_runs(n, 7).resolved_json, n.resolved_json);
  EXPECT_FALSE(with_campaign_runs(n, 7).campaign.has_value());
}

}  // namespace
}  // namespace l1andi::design
