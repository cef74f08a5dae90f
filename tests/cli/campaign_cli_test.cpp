// `l1andi campaign`, `l1andi merge` and `simulate --campaign-run` as a user runs them, on the
// shipped design's campaign cut short (--runs 4, scenario (a) of 3 s via --set), and their exit
// codes: 1 when a requirement verdict is FAIL (summary written and printed first), else 0.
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
const std::string kShortRuns =
    " --runs 4"
    " --set /scenarios/cg_shift_wings_level/duration_s=3"
    " --set /scenarios/cg_shift_wings_level/reference_system=false"
    " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
    " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'";
const std::string kShort = " --controller l1andi --controller ndi" + kShortRuns;

// NDI keeps a steady roll-rate error after the shift (the paper's point): REQ-RATE-3 fails in all
// 4 runs (0/4 passes, Clopper-Pearson upper bound 0.53 < 0.95), so kShort's verdict is FAIL.
const std::string kShortVerdictLine = "l1andi campaign: verdict FAIL: REQ-RATE-3 (ndi): exit 1\n";

class CampaignCli : public l1andi::testing::CliTest {};

TEST_F(CampaignCli, PrintsTheSummaryAndWritesTheLogThatReplayReproduces) {
  const fs::path dir = dir_ / "c";
  const RunResult r = run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir.string()));
  ASSERT_EQ(r.exit_code, 1) << r.err;
  // No progress bar when stderr is not a terminal: only the verdict line.
  EXPECT_EQ(r.err, kShortVerdictLine);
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
  // Each shard alone already fails REQ-RATE-3 for NDI (0/2 passes): exit 1 everywhere.
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " -o " + quote(whole)).exit_code, 1);
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " --shard 0/2 -o " + quote(a)).exit_code,
            1);
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " --shard 1/2 -o " + quote(b)).exit_code,
            1);
  const RunResult r =
      run("merge " + quote(kCruise) + kShort + " " + quote(a) + " " + quote(b) + " -o " + quote(m));
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "l1andi merge: verdict FAIL: REQ-RATE-3 (ndi): exit 1\n");
  EXPECT_EQ(json::parse(r.out), json::parse(slurp(fs::path(m) / "summary.json")));
  EXPECT_EQ(slurp(fs::path(m) / "summary.json"), slurp(fs::path(whole) / "summary.json"));
}

TEST_F(CampaignCli, MalformedShardIsBadInput) {
  expect_bad_input(run("campaign " + quote(kCruise) + kShort + " --shard 3/2 -o " +
                       quote((dir_ / "x").string())),
                   "--shard", "", "0 <= K < N");
}

TEST_F(CampaignCli, ExistingLogWithoutResumeIsBadInputNamingTheLog) {
  const std::string dir = (dir_ / "twice").string();
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir)).exit_code, 1);
  expect_bad_input(run("campaign " + quote(kCruise) + kShort + " -o " + quote(dir)),
                   (fs::path(dir) / "runs.jsonl").string(), "", "--resume");
}

TEST_F(CampaignCli, DesignWithoutCampaignIsBadInputNamingTheSection) {
  expect_bad_input(run("campaign " + quote(kCruise) + " --set /campaign=null -o " +
                       quote((dir_ / "n").string())),
                   kCruise, "/campaign");
}

// The verdict's exit codes on L1-ANDI alone with one requirement of the given limit, probability
// and confidence (4 runs; each summary.json is complete and equals stdout).
class CampaignExitCode : public l1andi::testing::CliTest {
 protected:
  RunResult fly(const std::string& limit, const std::string& probability,
                const std::string& confidence, const std::string& dir) const {
    return run("campaign " + quote(kCruise) + " --controller l1andi" + kShortRuns +
               " --set '/campaign/requirements=[{\"id\":\"REQ-T\",\"text\":\"t\","
               "\"metric\":\"/p/peak_abs_error_after_event\",\"max\":" +
               limit + ",\"probability\":" + probability + ",\"confidence\":" + confidence +
               "}]' -o " + quote(dir));
  }
  // The summary on disk is complete, equals stdout, and has REQ-T for L1-ANDI with `verdict`.
  void expect_summary(const RunResult& r, const fs::path& dir, const std::string& verdict) const {
    const std::string text = slurp(dir / "summary.json");
    ASSERT_TRUE(json::accept(text)) << text.size() << " bytes";
    EXPECT_EQ(text, r.out);
    const json s = json::parse(text);
    EXPECT_EQ(s.at("runs"), 4);
    ASSERT_EQ(s.at("requirements").size(), 1u);
    EXPECT_EQ(s.at("requirements").at(0).at("controller"), "l1andi");
    EXPECT_EQ(s.at("requirements").at(0).at("verdict"), verdict);
  }
};

// Peak roll-rate error at most 0 deg/s: no run passes, the upper bound (0.53) is below 0.99.
TEST_F(CampaignExitCode, AFailedRequirementExitsOneWithACompleteSummary) {
  const fs::path dir = dir_ / "fail";
  const RunResult r = fly("0", "0.99", "0.95", dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "l1andi campaign: verdict FAIL: REQ-T (l1andi): exit 1\n");
  expect_summary(r, dir, "FAIL");
  // The log is complete too: the header and one line per run.
  EXPECT_EQ(l1andi::testing::count_lines(slurp(dir / "runs.jsonl")), 5u);
}

// A limit every run meets, asked with probability 0.5 at confidence 0.5: 4/4 passes give the
// lower bound 0.5^(1/4) = 0.84 >= 0.5, PASS.
TEST_F(CampaignExitCode, APassedRequirementExitsZero) {
  const fs::path dir = dir_ / "pass";
  const RunResult r = fly("1000", "0.5", "0.5", dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_summary(r, dir, "PASS");
}

// The same runs asked with probability 0.99 at 0.95: 4/4 passes prove neither (lower bound 0.47,
// upper 1): INCONCLUSIVE is not a failure, exit 0.
TEST_F(CampaignExitCode, AnInconclusiveRequirementExitsZero) {
  const fs::path dir = dir_ / "inconclusive";
  const RunResult r = fly("1000", "0.99", "0.95", dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_summary(r, dir, "INCONCLUSIVE");
}

}  // namespace
