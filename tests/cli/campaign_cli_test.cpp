// `l1andi campaign`, `l1andi merge` and `simulate --campaign-run` as a user runs them, on the
// shipped design's campaign cut short (--runs 4, scenario (a) of 3 s via --set).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;
using nlohmann::json;

const std::string kCruise = (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
const std::string kShort =
    " --runs 4 --controller l1andi --controller ndi"
    " --set /scenarios/cg_shift_wings_level/duration_s=3"
    " --set /scenarios/cg_shift_wings_level/reference_system=false"
    " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
    " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'";

class CampaignCli : public l1andi::testing::CliTest {};

TEST_F(CampaignCli, PrintsTheSummaryAndWritesTheLogThatReplayReproduces) {
  const fs::path dir = dir_ / "c";
  const RunResult r = run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress bar when stderr is not a terminal
  const json s = json::parse(r.out);
  EXPECT_EQ(s.at("runs"), 4);
  EXPECT_EQ(s.at("seed"), 20261212);
  EXPECT_TRUE(s.at("per_controller").contains("l1andi"));
  EXPECT_TRUE(s.at("per_controller").contains("ndi"));
  EXPECT_FALSE(s.at("per_controller").contains("mrac"));
  for (const json& q : s.at("requirements")) {
    for (const char* k : {"pass_count", "lower_bound", "confidence", "verdict"}) {
      EXPECT_TRUE(q.contains(k)) << k;
    }
  }
  EXPECT_EQ(slurp(dir / "summary.json"), s.dump(2) + "\n");
  // Run 2 replayed: its runs.jsonl line (line 4 after the header), byte for byte. The replay
  // flies every controller of the design's campaign, so ask for the same two.
  std::istringstream log(slurp(dir / "runs.jsonl"));
  std::string line;
  for (int k = 0; k < 4; ++k) std::getline(log, line);
  const RunResult replay =
      run("simulate " + quote(kCruise) +
          " --set /scenarios/cg_shift_wings_level/duration_s=3"
          " --set /scenarios/cg_shift_wings_level/reference_system=false"
          " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
          " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'"
          " --set '/campaign/controllers=[\"l1andi\",\"ndi\"]' --campaign-run 2");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(replay.out, line + "\n");
}

TEST_F(CampaignCli, TwoShardsMergedEqualTheWholeCampaign) {
  const std::string whole = (dir_ / "whole").string(), a = (dir_ / "a").string(),
                    b = (dir_ / "b").string(), m = (dir_ / "m").string();
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " -o " + quote(whole)).exit_code, 0);
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " --shard 0/2 -o " + quote(a)).exit_code,
            0);
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " --shard 1/2 -o " + quote(b)).exit_code,
            0);
  const RunResult r =
      run("merge " + quote(kCruise) + kShort + " " + quote(a) + " " + quote(b) + " -o " + quote(m));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(fs::path(m) / "summary.json"), slurp(fs::path(whole) / "summary.json"));
}

TEST_F(CampaignCli, MalformedShardIsBadInput) {
  expect_bad_input(run("campaign " + quote(kCruise) + kShort + " --shard 3/2 -o " +
                       quote((dir_ / "x").string())),
                   "--shard", "", "0 <= K < N");
}

TEST_F(CampaignCli, ExistingLogWithoutResumeIsBadInputNamingTheLog) {
  const std::string dir = (dir_ / "twice").string();
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir)).exit_code, 0);
  expect_bad_input(run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir)),
                   (fs::path(dir) / "runs.jsonl").string(), "", "--resume");
}

TEST_F(CampaignCli, DesignWithoutCampaignIsBadInputNamingTheSection) {
  expect_bad_input(run("campaign " + quote(kCruise) + " --set /campaign=null -o " +
                       quote((dir_ / "n").string())),
                   kCruise, "/campaign");
}

}  // namespace
