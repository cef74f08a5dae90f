// `l1andi tune` as a user runs it: the summary on stdout, the tuned design and the history
// written atomically, and bad input (exit 2, one stderr line naming the file and the pointer).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"

namespace {

using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;
using nlohmann::json;

const std::string kCruise = std::string(L1ANDI_SOURCE_DIR) + "/designs/rcam_cruise.json";

class TuneCli : public l1andi::testing::CliTest {};

TEST_F(TuneCli, WritesTheTunedDesignHistoryAndSummary) {
  const std::string out = (dir_ / "tuned.json").string(), hist = (dir_ / "hist.json").string();
  const RunResult r = run("tune " + quote(kCruise) + " --backend ipopt -o " + quote(out) +
                          " --history " + quote(hist));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // stderr is not a terminal here: no progress line
  const json s = json::parse(r.out);
  for (const char* key :
       {"backend", "status", "objective_before", "objective_after", "K_D", "Gamma", "Q",
        "condition_value", "active_constraints", "evaluations", "seconds"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s.at("backend"), "ipopt");
  EXPECT_EQ(s.at("status"), "converged");
  EXPECT_LT(s.at("objective_after").get<double>(), s.at("objective_before").get<double>());
  const json tuned = json::parse(slurp(out));
  EXPECT_EQ(tuned.at("controller").at("rate").at("K_D"), s.at("K_D"));
  EXPECT_EQ(tuned.at("controller").at("rate").at("Gamma"), s.at("Gamma"));
  EXPECT_EQ(tuned.at("provenance").at("backend"), "ipopt");
  EXPECT_EQ(tuned.at("provenance").at("input_design_fnv1a64").get<std::string>().size(), 16u);
  const json h = json::parse(slurp(hist));
  EXPECT_EQ(h.at("evaluations").size(), s.at("evaluations").get<std::size_t>());
  // The tuned design is a design: it tunes again (from its own gains) without error.
  const RunResult again = run("tune " + quote(out) + " --backend ipopt");
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(TuneCli, AnEmptyRangeIsBadInputNamingThePointer) {
  const RunResult r = run("tune " + quote(kCruise) + " --set '/tuning/K_D=[50, 10]'");
  expect_bad_input(r, kCruise, "/tuning/K_D/1", "max must be >= min");
}

TEST_F(TuneCli, TheSimulationObjectiveIsNotAvailableYet) {
  const RunResult r = run("tune " + quote(kCruise) + " --objective sim");
  expect_bad_input(r, kCruise, "/tuning/objective", "not available yet");
}

TEST_F(TuneCli, GivenUncertaintyNeedsAllFourBounds) {
  const RunResult r = run("tune " + quote(kCruise) +
                          " --set '/tuning/uncertainty={\"method\": \"given\", \"theta_b\": 1}'");
  expect_bad_input(r, kCruise, "/tuning/uncertainty", "missing sigma_b");
}

}  // namespace
