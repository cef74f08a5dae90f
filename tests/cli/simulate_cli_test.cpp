// `l1andi simulate` as a user runs it: the JSON summary, the CSV logs and the bad-input contract.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::count_lines;
using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;
using nlohmann::json;

const fs::path kSource(L1ANDI_SOURCE_DIR);
const std::string kCruise = (kSource / "designs" / "rcam_cruise.json").string();

class SimulateCli : public l1andi::testing::CliTest {};

TEST_F(SimulateCli, OneControllerPrintsTheSummaryAndWritesItsCsv) {
  const fs::path dir = dir_ / "out";
  const RunResult r = run("simulate " + quote(kCruise) +
                          " --scenario cg_shift_wings_level --controller ndi -o " +
                          quote(dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("scenario"), "cg_shift_wings_level");
  ASSERT_EQ(j.at("runs").size(), 1u);
  const json& run0 = j.at("runs").at(0);
  EXPECT_EQ(run0.at("controller"), "ndi");
  EXPECT_EQ(run0.at("status"), "ok");
  for (const char* ch : {"p", "q", "r", "alpha", "beta", "phi"}) {
    for (const char* k : {"peak_abs_error_after_event", "rms_error_after_event", "overshoot_pct",
                          "settling_time_s"}) {
      EXPECT_TRUE(run0.at("metrics").at(ch).contains(k)) << ch << " " << k;
    }
  }
  for (const char* k : {"surface_rate_energy_above_5hz", "max_surface_deg", "saturation_time_s",
                        "max_prediction_error", "bound35", "max_reference_deviation_x",
                        "max_reference_deviation_u"}) {
    EXPECT_TRUE(run0.at("metrics").contains(k)) << k;
  }
  EXPECT_TRUE(run0.at("closed_loop_min_damping").is_number());
  EXPECT_TRUE(run0.at("closed_loop_eigenvalues").is_array());
  // NDI has no estimator: no bound (35), no prediction error, no reference system.
  EXPECT_TRUE(run0.at("metrics").at("bound35").is_null());

  // The CSV: 20 s logged every 10 plant steps of 1 ms → 2001 lines + the header; the final
  // p equals the summary's (NDI's steady error after the shift, in deg/s).
  const std::string csv = slurp(dir / "cg_shift_wings_level_ndi.csv");
  EXPECT_EQ(count_lines(csv), 2002u);
  std::istringstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time_s,u_m_s,v_m_s,w_m_s,p_deg_s,", 0), 0u) << header;
  while (std::getline(in, line)) last = line;
  std::istringstream cells(last);
  std::string cell;
  std::vector<double> v;
  while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
  EXPECT_DOUBLE_EQ(v.at(0), 20.0);
  EXPECT_GT(std::abs(v.at(4)), 0.5);  // p_deg_s: the steady error NDI keeps
  EXPECT_EQ(run0.at("csv"), (dir / "cg_shift_wings_level_ndi.csv").string());
}

TEST_F(SimulateCli, AllRunsEveryControllerOfTheScenarioWithTheReferenceSystem) {
  const RunResult r = run("simulate " + quote(kCruise) + " --scenario cg_shift_wings_level");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.at("runs").size(), 5u);
  for (const json& run : j.at("runs")) {
    const bool filtered = run.at("controller") == "l1andi" || run.at("controller") == "l1";
    EXPECT_EQ(run.at("metrics").at("max_reference_deviation_x").is_number(), filtered)
        << run.at("controller");
  }
  EXPECT_EQ(r.err, "");  // no progress line when stderr is not a terminal
}

TEST_F(SimulateCli, ListShowsTheScenarios) {
  const RunResult r = run("simulate " + quote(kCruise) + " --list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.size(), 4u);
}

TEST_F(SimulateCli, UnknownScenarioIsBadInputNamingScenarios) {
  expect_bad_input(run("simulate " + quote(kCruise) + " --scenario nope"), kCruise, "/scenarios",
                   "cg_shift_wings_level");
}

TEST_F(SimulateCli, BadOverrideOfAScenarioIsBadInputWithItsPointer) {
  expect_bad_input(run("simulate " + quote(kCruise) +
                       " --scenario rate_commands --set /scenarios/rate_commands/duration_s=-1"),
                   "--set /scenarios/rate_commands/duration_s", "",
                   "expected a number in (0, 3600], found -1");
}

TEST_F(SimulateCli, DesignThatDoesNotTrimIsBadInputNamingTheFlightCondition) {
  // 30 m/s is far below the RCAM's stall speed at 120 t (the trim hits the α limit).
  expect_bad_input(run("simulate " + quote(kCruise) +
                       " --scenario rate_commands --set /flight_condition/airspeed_m_s=30"),
                   kCruise, "/flight_condition", "does not trim");
}

TEST_F(SimulateCli, UnknownControllerIsAUsageError) {
  const RunResult r =
      run("simulate " + quote(kCruise) + " --scenario rate_commands --controller pid");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
}

// The loop of the trust defect: RCAM's own actuators at 120 m/s and 3000 m. ANDI's linearised loop
// is unstable there and the nonlinear run sits in a ~20 deg/s pitch-rate limit cycle inside the
// envelope: the run is `unstable` (it used to read `ok`), naming the mode and the oscillation;
// L1-ANDI's loop is stable and its run `ok`.
TEST_F(SimulateCli, ALimitCycleIsUnstableNotOk) {
  const RunResult r = run("simulate " + quote(kCruise) +
                          " --scenario cg_shift_wings_level --controller all"
                          " --set /actuators/set=rcam --set /flight_condition/airspeed_m_s=120"
                          " --set /flight_condition/altitude_m=3000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  bool seen_andi = false, seen_l1andi = false;
  const json out = json::parse(r.out);  // alive through the loop
  for (const json& run : out.at("runs")) {
    const std::string k = run.at("controller");
    if (k == "andi") {
      seen_andi = true;
      EXPECT_EQ(run.at("status"), "unstable") << run.at("reason");
      EXPECT_FALSE(run.at("closed_loop_stable").get<bool>());
      EXPECT_LT(run.at("closed_loop_min_damping").get<double>(), 0.0);
      const std::string why = run.at("reason");
      EXPECT_NE(why.find("linearised closed loop at trim is unstable"), std::string::npos) << why;
      EXPECT_NE(why.find("sustained oscillation"), std::string::npos) << why;
      EXPECT_GT(run.at("metrics").at("q").at("peak_abs_error_after_event").get<double>(), 15.0);
    }
    if (k == "l1andi") {
      seen_l1andi = true;
      EXPECT_EQ(run.at("status"), "ok") << run.at("reason");
      EXPECT_TRUE(run.at("closed_loop_stable").get<bool>());
    }
  }
  EXPECT_TRUE(seen_andi && seen_l1andi);
}

// `--campaign-run K --controller C -o DIR` replays run K for C alone: its result object is the
// full replay's C object byte for byte (each controller flies the same case and noise), and the
// time histories are written; without -o nothing is written.
TEST_F(SimulateCli, CampaignRunHonoursControllerAndOutput) {
  const RunResult all = run("simulate " + quote(kCruise) + " --campaign-run 3");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  json expected;
  const json full = json::parse(all.out);
  for (const json& res : full.at("results")) {
    if (res.at("controller") == "l1andi") expected = res;
  }
  ASSERT_TRUE(expected.is_object());
  const fs::path dir = dir_ / "replay";
  const RunResult one = run("simulate " + quote(kCruise) +
                            " --campaign-run 3 --controller l1andi -o " + quote(dir.string()));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const json line = json::parse(one.out);
  ASSERT_EQ(line.at("results").size(), 1u);
  EXPECT_EQ(line.at("results").at(0).dump(), expected.dump());
  EXPECT_EQ(line.at("case"), full.at("case"));
  const std::string csv = slurp(dir / "campaign_run_3_l1andi.csv");
  EXPECT_EQ(csv.rfind("time_s,", 0), 0u);
  EXPECT_EQ(count_lines(csv), 1u + 2001u);  // header + 20 s logged at 100 Hz
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// No option is ignored: another scenario than the campaign's, and --list, are refused naming the
// option; the campaign's own scenario is accepted.
TEST_F(SimulateCli, CampaignRunRefusesAnotherScenarioAndList) {
  expect_bad_input(run("simulate " + quote(kCruise) + " --campaign-run 0 --scenario rate_commands"),
                   "--scenario", "", "the campaign flies scenario 'cg_shift_wings_level'");
  expect_bad_input(run("simulate " + quote(kCruise) + " --campaign-run 0 --list"), "--list", "",
                   "cannot be combined with --campaign-run");
  EXPECT_EQ(run("simulate " + quote(kCruise) +
                " --campaign-run 0 --controller ndi --scenario cg_shift_wings_level")
                .exit_code,
            0);
}

}  // namespace
