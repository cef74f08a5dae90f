// Numerical blow-ups, runs that leave the models' range, sizes and numbers beyond the limits, as
// a user meets them: a blow-up or an excursion is the run's outcome (`diverged` with its reason
// and time, `unstable` for a loop that chatters), the other runs and controllers go on; a size or
// a number beyond its limit is bad input (exit 2 naming it), refused before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;
using nlohmann::json;

const std::string kCruise = (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
// The campaign scenario (a) cut to 3 s with the shift at 1.5 s (as campaign_cli_test).
const std::string kShort =
    " --set /scenarios/cg_shift_wings_level/duration_s=3"
    " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
    " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'";

class NumericalOutcomes : public l1andi::testing::CliTest {
 protected:
  // The results of run 0 of a campaign log, by controller: {status, reason}.
  static std::map<std::string, std::pair<std::string, std::string>> results(const fs::path& dir) {
    std::map<std::string, std::pair<std::string, std::string>> out;
    const std::string log = slurp(dir / "runs.jsonl");
    const std::size_t second = log.find('\n') + 1;
    const json line = json::parse(log.substr(second, log.find('\n', second) - second));
    for (const json& r : line.at("results")) {
      out[r.at("controller")] = {r.at("status"), r.at("reason")};
    }
    return out;
  }
  static bool starts_with(const std::string& s, const std::string& head) {
    return s.rfind(head, 0) == 0;
  }
};

// K_D = 1e4 makes the filter's Euler step unstable at 1 kHz (K_D T λ = 10 > 2): u_L1 grows to
// infinity in 0.6 s. The blow-up never reaches the SVD of the inversion (it used to overrun the
// stack: a bus error without a message); the run ends `diverged` at its time with the reason,
// and the verdict is over complete results (FAIL: exit 1).
TEST_F(NumericalOutcomes, AGainThatBlowsUpTheLoopEndsTheRunDivergedNotTheProgram) {
  const fs::path dir = dir_ / "kd";
  const RunResult r = run("campaign " + quote(kCruise) + " -o " + quote(dir.string()) +
                          " --runs 1 --threads 1 --controller l1andi --controller ndi" + kShort +
                          " --set /controller/rate/K_D=1e4");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const auto res = results(dir);
  ASSERT_EQ(res.count("l1andi"), 1u);
  EXPECT_EQ(res.at("l1andi").first, "diverged");
  EXPECT_TRUE(starts_with(res.at("l1andi").second,
                          "non-finite surface command from the rate controller at t = 0.5"))
      << res.at("l1andi").second;
  EXPECT_EQ(res.at("ndi").first, "ok");  // K_D is no NDI gain: the other controller flies on
}

// The same through `simulate --campaign-run` (its replay), and a reference-model bandwidth of
// 1e6 rad/s (the predictor's Euler step diverges at once): statuses, exit 0.
TEST_F(NumericalOutcomes, ReplayAndAHugeBandwidthAreOutcomesToo) {
  RunResult r = run("simulate " + quote(kCruise) + " --campaign-run 0 --controller l1andi" +
                    kShort + " --set /controller/rate/K_D=1e4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json line = json::parse(r.out);
  EXPECT_EQ(line.at("results").at(0).at("status"), "diverged") << r.out;

  r = run("simulate " + quote(kCruise) + " --scenario cg_shift_wings_level --controller andi" +
          kShort + " --set /controller/rate/omega_rad_s/0=1e6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  line = json::parse(r.out).at("runs").at(0);
  EXPECT_EQ(line.at("status"), "diverged");
  EXPECT_TRUE(starts_with(line.at("reason"), "non-finite rate-controller state at t = "))
      << line.at("reason");
}

// A campaign whose design mass is 1e-300 kg: each case trims at its own dispersed mass, but the
// controllers keep the design's nominal model, whose inertia inverts to infinity. The NDI-type
// inversions see a non-finite model (never factorised), and L1/MRAC cannot even form their
// linear baseline: every result is `diverged` at t = 0 with its reason (it was a bus error).
TEST_F(NumericalOutcomes, ANominalModelThatIsNotFiniteIsAnOutcomeForEveryController) {
  const fs::path dir = dir_ / "mass";
  const RunResult r = run("campaign " + quote(kCruise) + " -o " + quote(dir.string()) +
                          " --runs 1 --threads 1" + kShort + " --set /mass/mass_kg=1e-300");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto res = results(dir);
  ASSERT_EQ(res.size(), 5u);
  for (const auto& [controller, result] : res) {
    EXPECT_EQ(result.first, "diverged") << controller;
    EXPECT_NE(result.second.find("at t = 0 s"), std::string::npos) << result.second;
  }
  EXPECT_TRUE(starts_with(res.at("l1").second, "the controller cannot be formed: "))
      << res.at("l1").second;
}

// A CG moved to 1e300 m at t = 0: the states of the next Runge-Kutta stage are infinite, which no
// model sees (the table atan2 indexed its table with a NaN: a segmentation fault).
TEST_F(NumericalOutcomes, AnInfiniteStateWithinAStepEndsTheRunBeforeTheModelsSeeIt) {
  const RunResult r = run("simulate " + quote(kCruise) +
                          " --scenario attitude_commands --controller l1andi"
                          " --set /scenarios/attitude_commands/duration_s=3"
                          " --set /scenarios/attitude_commands/cg_shift/time_s=0"
                          " --set /scenarios/attitude_commands/metrics_event_s=0"
                          " --set /cg/shift_m/1=-1e300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json run0 = json::parse(r.out).at("runs").at(0);
  EXPECT_EQ(run0.at("status"), "diverged");
  EXPECT_EQ(run0.at("reason"), "non-finite state within a plant step at t = 0.001 s");
}

// At the valid altitude −300 m, ANDI sinks below the ISA model's −500 m in `rate_commands`: the
// Runge-Kutta stage that leaves the band is caught before the atmosphere throws (it was exit 3,
// "internal error", for the whole command); the run is `diverged` with the reason, and the
// other controllers fly their runs.
TEST_F(NumericalOutcomes, LeavingTheAtmosphereBandIsTheRunsOutcome) {
  const RunResult r = run("simulate " + quote(kCruise) +
                          " --scenario rate_commands --controller all"
                          " --set /flight_condition/altitude_m=-300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, json> runs;
  const json out = json::parse(r.out);
  for (const json& one : out.at("runs")) runs[one.at("controller")] = one;
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs.at("andi").at("status"), "diverged");
  const std::string reason = runs.at("andi").at("reason");
  EXPECT_TRUE(
      starts_with(reason, "altitude -500.") &&
      reason.find(" m left the ISA model's band [-500, 11000] m within a plant step at t = ") !=
          std::string::npos)
      << reason;
  EXPECT_NE(runs.at("l1andi").at("status"), "diverged") << runs.at("l1andi").at("reason");
}

// A 10 Hz controller in a campaign: L1-ANDI sinks 1000 m in 18 s and leaves the band; the
// campaign records it and flies every controller of every run (it used to abort with exit 3).
TEST_F(NumericalOutcomes, AControllerThatLeavesTheBandDoesNotAbortTheCampaign) {
  const fs::path dir = dir_ / "slow";
  const RunResult r = run("campaign " + quote(kCruise) + " -o " + quote(dir.string()) +
                          " --runs 1 --threads 1 --set /controller/rate/sample_time_s=0.1");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(json::parse(r.out).at("runs"), 1);
  const auto res = results(dir);
  ASSERT_EQ(res.size(), 5u);
  EXPECT_EQ(res.at("l1andi").first, "diverged");
  EXPECT_NE(res.at("l1andi").second.find("left the ISA model's band"), std::string::npos)
      << res.at("l1andi").second;
}

// A trim at the band's lower edge, −500 m: the linearisations (the L1 baseline's A_p, B_p and
// the closed-loop modes) take one-sided altitude differences inside the band (the central one
// at −500.0005 m was exit 3); the run itself sinks out of the band at once, its outcome.
TEST_F(NumericalOutcomes, ATrimAtTheBandsEdgeIsLinearisedInsideIt) {
  const RunResult r =
      run("simulate " + quote(kCruise) + " --scenario cg_shift_wings_level --controller l1" +
          kShort + " --set /flight_condition/altitude_m=-500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json run0 = json::parse(r.out).at("runs").at(0);
  EXPECT_TRUE(run0.at("closed_loop_stable").get<bool>());
  EXPECT_EQ(run0.at("status"), "diverged");
  EXPECT_NE(run0.at("reason").get<std::string>().find("left the ISA model's band"),
            std::string::npos);
}

// Γ = 1e12: the Euler adaptation is unstable and the surface commands alternate at the 1 kHz
// controller rate, between about 2 and 10 deg of aileron, while the rate-limited surfaces move
// by 0.08 deg per sample; the 100 Hz log (every tenth sample) sees a constant. Without the
// linearisation (a campaign's runs, no dispersions so no noise) the run read `ok`; the chatter
// test at the controller rate makes it `unstable`.
TEST_F(NumericalOutcomes, CommandsThatChatterAtTheControllerRateAreUnstable) {
  const fs::path dir = dir_ / "gamma";
  const RunResult r = run("campaign " + quote(kCruise) + " -o " + quote(dir.string()) +
                          " --runs 1 --threads 1 --controller l1andi"
                          " --set /controller/rate/Gamma=1e12 --set '/campaign/dispersions={}'");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto res = results(dir);
  EXPECT_EQ(res.at("l1andi").first, "unstable");
  const std::string& reason = res.at("l1andi").second;
  EXPECT_TRUE(starts_with(reason, "sustained oscillation in ") &&
              reason.find(" command: amplitude ") != std::string::npos &&
              reason.find(" at 500 Hz over the last 4 s") != std::string::npos)
      << reason;
}

// Sizes beyond the limits are refused before any work, naming the key and the limit: an
// unbounded duration (a vector::reserve failure, exit 3), a 1 ns controller step (about 1 TB of
// log), 3.6e7 plant steps, 3.6e6 logged samples. Nothing is written.
TEST_F(NumericalOutcomes, RunSizesBeyondTheLimitsAreBadInputBeforeAnyWork) {
  const fs::path out = dir_ / "csv";
  const std::string sim = "simulate " + quote(kCruise) +
                          " --scenario cg_shift_wings_level --controller ndi -o " +
                          quote(out.string()) + " --set /scenarios/cg_shift_wings_level/";
  // The values come from --set: the messages name the override, not the design file.
  expect_bad_input(run(sim + "duration_s=1e300"), "--set /scenarios/cg_shift_wings_level/duration_s",
                   "", "expected a number in (0, 3600], found 1e+300");
  expect_bad_input(run(sim + "duration_s=20 --set /controller/rate/sample_time_s=1e-9"),
                   "--set /controller/rate/sample_time_s", "",
                   "expected a number >= 1e-05, found 1e-09");
  expect_bad_input(
      run(sim + "duration_s=3600 --set /scenarios/cg_shift_wings_level/plant_step_s=1e-4"),
      "--set /scenarios/cg_shift_wings_level/duration_s", "",
      "is 3.6e+07 plant steps, more than the limit of 20000000 per run");
  expect_bad_input(run(sim + "duration_s=3600 --set /scenarios/cg_shift_wings_level/log_every=1"),
                   "--set /scenarios/cg_shift_wings_level/log_every", "",
                   "3600001 samples, more than the limit of 400000 per run (about 200 MB in "
                   "memory): set log_every to at least 10");
  EXPECT_FALSE(fs::exists(out));
  // At the limits themselves a run is accepted: an hour at the default 100 Hz logging.
  const RunResult ok =
      run("trim " + quote(kCruise) + " --set /scenarios/cg_shift_wings_level/duration_s=3600");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// A number beyond the option's integer type is refused, not clamped to the 64-bit maximum (which
// `--force` then flew as 9.2e18 runs); so are a negative seed, hexadecimal and exponent forms.
// (The design is made invalid too, so that a regression ends at the design, exit 2 with another
// message, instead of flying: the options are checked first.)
TEST_F(NumericalOutcomes, IntegerOptionsOutOfRangeAreRefusedNotClamped) {
  const fs::path dir = dir_ / "c";
  const std::string campaign = "campaign " + quote(kCruise) + " -o " + quote(dir.string()) +
                               " --set /campaign/runs=0";
  for (const char* force : {"", " --force"}) {
    const RunResult r = run(campaign + " --runs 99999999999999999999" + force);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err,
              "l1andi: --runs: 99999999999999999999 is out of range (expected a whole number "
              "from -9223372036854775808 to 9223372036854775807) (see l1andi --help)\n");
    EXPECT_EQ(r.out, "");
  }
  RunResult r = run(campaign + " --runs 1 --seed -1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--seed: -1 is out of range"), std::string::npos) << r.err;
  r = run(campaign + " --runs 0x10");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--runs: expected a whole decimal number, got '0x10'"), std::string::npos)
      << r.err;
  r = run("simulate " + quote(kCruise) + " --campaign-run 99999999999999999999");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--campaign-run: 99999999999999999999 is out of range"), std::string::npos)
      << r.err;
  r = run("tune " + quote(kCruise) + " --max-evaluations 2147483648");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--max-evaluations: 2147483648 is out of range"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// λmin of the L1 analysis below 1e-3 (given, or defaulted from the controller's λ box): the
// certified L1 norm of H1 fails on its near-zero filter pole (exit 3) or takes unbounded time;
// bad input naming the key.
TEST_F(NumericalOutcomes, ALambdaMinTheL1AnalysisCannotTakeIsBadInput) {
  expect_bad_input(run("tune " + quote(kCruise) + " --set /tuning/lambda_min=1e-15"),
                   "--set /tuning/lambda_min", "", "expected a number in [0.001, 1], found 1e-15");
  expect_bad_input(
      run("tune " + quote(kCruise) + " --set '/controller/rate/lambda_box=[1e-15, 1.2]'"), kCruise,
      "/controller/rate/lambda_box/0",
      "the tuning's lambda_min defaults to this lower bound, 1e-15, below the smallest 0.001");
}

}  // namespace
