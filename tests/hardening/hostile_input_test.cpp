// Hostile inputs to the loaders: resource limits, `--set` pointers that would allocate
// without bound, campaign logs of the wrong shape, and the regression inputs found by the fuzz
// targets of tests/fuzz (each named after what it found). Every refusal is an InputError that
// names the file and, where there is one, the JSON pointer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "l1andi/airframe/trim.hpp"
#include "l1andi/report/run_log.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/lti_files.hpp"
#include "l1andi/report/json_checks.hpp"
#include "l1andi/report/json_results.hpp"
#include "support/cli.hpp"
#include "support/design.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;
using testing::catch_input_error;
using testing::slurp;

const std::string& shipped_text() {
  static const std::string text =
      slurp(fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json");
  return text;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ---- JSON limits -----------------------------------------------------------------------------

TEST(JsonLimits, NestingDeeperThanTheLimitIsRefusedWithItsPointer) {
  // kMaxJsonDepth + 1 nested arrays inside a member: refused before any recursive consumer
  // (schema validation, dump) sees it. 100 000 levels would overflow their stacks.
  const std::string deep = "{\"A\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const design::InputError e =
      catch_input_error([&] { (void)design::parse_json_text(deep, "deep.json"); });
  EXPECT_EQ(e.file(), "deep.json");
  EXPECT_TRUE(contains(e.message(), "nesting deeper than 64")) << e.what();
  EXPECT_EQ(e.pointer().rfind("/A/0/0", 0), 0u) << e.pointer();
}

TEST(JsonLimits, NestingAtTheLimitIsAccepted) {
  const int n = design::kMaxJsonDepth;
  const std::string text = std::string(static_cast<std::size_t>(n), '[') +
                           std::string(static_cast<std::size_t>(n), ']');
  EXPECT_NO_THROW((void)design::parse_json_text(text, "ok.json"));
}

class FileLimits : public testing::TempDirTest {};

TEST_F(FileLimits, AFileOverFourMebibytesIsRefusedBeforeParsing) {
  // Valid JSON (a long string) just over the limit: the size, not the syntax, is the reason.
  const std::string text = "\"" + std::string(design::kMaxInputFileBytes, 'x') + "\"";
  const std::string path = write("big.json", text);
  const design::InputError e = catch_input_error([&] { (void)design::read_json_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_TRUE(contains(e.message(), "expected at most 4194304")) << e.what();
}

TEST_F(FileLimits, ADeviceWithoutSizeIsReadOnlyUpToTheLimit) {
  // /dev/zero has no size: the bounded read stops after 4 MiB + 1 byte and refuses it.
  const design::InputError e =
      catch_input_error([&] { (void)design::read_json_file("/dev/zero"); });
  EXPECT_TRUE(contains(e.message(), "more than 4194304 bytes")) << e.what();
}

TEST(MatrixLimits, AMatrixOverTheDimensionLimitIsRefusedAtItsKey) {
  nlohmann::json doc = {{"A", nlohmann::json::array()}, {"B", {{1.0}}}, {"C", {{1.0}}}};
  for (long i = 0; i <= design::kMaxMatrixDimension; ++i) doc["A"].push_back({-1.0});
  const design::InputError e =
      catch_input_error([&] { (void)design::read_state_space(doc, "big_a.json"); });
  EXPECT_EQ(e.pointer(), "/A");
  EXPECT_TRUE(contains(e.message(), "201 rows and 1 columns, expected at most 200")) << e.what();
}

// ---- --set overrides -------------------------------------------------------------------------

TEST(Overrides, AnArrayIndexFarPastTheEndIsRefusedInsteadOfAllocated) {
  // nlohmann's operator[] would resize /cg/offset_m to 10^9 entries (8 GB of nulls).
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(shipped_text(), "d.json",
                                   {design::parse_override("/cg/offset_m/999999999=1")});
  });
  EXPECT_EQ(e.pointer(), "/cg/offset_m/999999999");
  EXPECT_TRUE(contains(e.message(), "out of range (the array has 3 entries)")) << e.what();
}

TEST(Overrides, AnIndexBelowANewMemberIsRefusedInsteadOfAllocated) {
  // nlohmann's json_pointer operator[] turns a new null into an array for a numeric token and
  // fills it up to that index. Fuzz finding (set_override, in CI): the pointer
  // /de/rame/888888888886000006/dei threw std::length_error (exit 3); /new/12345678 allocated
  // 12 million nulls before the schema refused /new. Both are now refused at the --set.
  for (const std::string pointer : {"/de/rame/888888888886000006/dei", "/new/12345678"}) {
    const design::InputError e = catch_input_error([&] {
      (void)design::read_design_text(shipped_text(), "d.json",
                                     {design::parse_override(pointer + "=1")});
    });
    EXPECT_EQ(e.pointer(), pointer);
    EXPECT_TRUE(contains(e.message(), "out of range (a new array has 0 entries)")) << e.what();
  }
  // Index 0 of a new array is its end: allowed, and then the schema refuses the unknown key.
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(shipped_text(), "d.json",
                                   {design::parse_override("/new/0=1")});
  });
  EXPECT_EQ(e.pointer(), "/new");
  EXPECT_TRUE(contains(e.message(), "unknown key")) << e.what();
}

TEST(Overrides, AppendingOnePastTheEndStillReachesTheSchema) {
  // Index = size appends; the schema then refuses a 4-vector with the pointer of the array.
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(shipped_text(), "d.json",
                                   {design::parse_override("/cg/offset_m/3=0.1")});
  });
  EXPECT_EQ(e.pointer(), "/cg/offset_m");
}

TEST(Overrides, AValueWithDuplicateKeysIsAnErrorNotASilentString) {
  const design::InputError e = catch_input_error(
      [] { (void)design::parse_override("/tuning={\"K_D\":[1,2],\"K_D\":[3,4]}"); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_TRUE(contains(e.message(), "duplicate key")) << e.what();
}

TEST(Overrides, TextThatIsNotJsonIsStillAString) {
  EXPECT_EQ(design::parse_override("/description=hello world").value, "hello world");
  EXPECT_EQ(design::parse_override("/airframe/model=f16").value, "f16");
}

TEST(Overrides, ThroughAPrimitiveIsRefusedWithItsType) {
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(shipped_text(), "d.json",
                                   {design::parse_override("/mass/mass_kg/x=1")});
  });
  EXPECT_EQ(e.pointer(), "/mass/mass_kg/x");
  EXPECT_TRUE(contains(e.message(), "the parent is a number")) << e.what();
}

// ---- Fuzz findings (tests/fuzz; each input as found, minimised where it helps) ---------------

TEST(FuzzFinding, SetOverrideWithInvalidUtf8IsBadInput) {
  // fuzz_set_override, crash-328a63c4: "/tuning/K_D=[50,10\x80]" is not JSON, so it became the
  // string value; validating it then threw nlohmann type_error 316 from dump() (an internal
  // error, and every output of that design would have thrown the same way).
  const design::InputError e =
      catch_input_error([] { (void)design::parse_override("/tuning/K_D=[50,10\x80]"); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_TRUE(contains(e.message(), "not valid UTF-8")) << e.what();
  EXPECT_TRUE(design::is_valid_utf8("/description=caf\xc3\xa9"));  // valid two-byte UTF-8
  EXPECT_FALSE(design::is_valid_utf8("\xc3"));                      // truncated sequence
}

TEST(PropertyFinding, ADivergedTrimListsItsUndefinedValuesInsteadOfSilentNulls) {
  // cli_hardening_test MutatedInputs.TrimExitsZeroOrTwo, seed 3, case 39: /cg/offset_m/0 =
  // -1e308 made the trim iteration diverge (status infeasible); its residuals and unknowns were
  // NaN and were written as null without a word. Now they are nulls listed in `non_finite`.
  // The offset is set in the request, not the file, so that the writer is tested whatever
  // range the schema gives the CG offset.
  const design::Design d = design::read_design_text(shipped_text(), "d.json");
  const auto model = design::make_airframe(d);
  airframe::TrimRequest rq = design::trim_request(d, *model);
  rq.mass.cg_offset_m(0) = -1e308;
  const airframe::TrimResult r = airframe::trim(
      *model, rq,
      airframe::TrimLimits::from(design::actuator_set(d, model->engines()),
                                 18.0 * 3.14159265358979323846 / 180.0));
  ASSERT_EQ(r.status, airframe::TrimStatus::infeasible);
  EXPECT_FALSE(std::isfinite(r.residual_norm));
  const nlohmann::json j = report::trim_json(*model, rq, r, nullptr);
  EXPECT_EQ(report::non_finite_pointers(j), std::vector<std::string>{});
  ASSERT_TRUE(j.contains("non_finite"));
  EXPECT_NE(std::find(j.at("non_finite").begin(), j.at("non_finite").end(), "/residual_norm"),
            j.at("non_finite").end());
  EXPECT_TRUE(j.at("residual_norm").is_null());
}

// ---- Campaign requirements -------------------------------------------------------------------

TEST(CampaignRequirements, AMalformedMetricPointerIsBadInputAtItsKey) {
  // Before: accepted by the schema ("^/"), then nlohmann threw parse_error inside the campaign
  // (an internal error). "~2" is not an RFC 6901 escape, and no metric has this name.
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(
        shipped_text(), "d.json",
        {design::parse_override("/campaign/requirements/0/metric=\"/p/~2\"")});
  });
  EXPECT_EQ(e.pointer(), "/campaign/requirements/0/metric");
  EXPECT_TRUE(contains(e.message(), "unknown metric '/p/~2'")) << e.what();
}

TEST(CampaignRequirements, AConfidenceBelowOneHalfIsBadInputAtItsKey) {
  // Found by VerdictExitCodes (cli_hardening_test.cpp): the schema allowed (0, 1), the
  // statistics need [0.5, 1) and threw after every run had been flown: exit 3, no summary.
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(
        shipped_text(), "d.json",
        {design::parse_override("/campaign/requirements/0/confidence=0.3")});
  });
  EXPECT_EQ(e.pointer(), "/campaign/requirements/0/confidence");
  EXPECT_NO_THROW((void)design::read_design_text(
      shipped_text(), "d.json",
      {design::parse_override("/campaign/requirements/0/confidence=0.5")}));
}

TEST(CampaignRequirements, RunsAboveTheDocumentedMaximumAreRefusedByTheSchema) {
  const design::InputError e = catch_input_error([] {
    (void)design::read_design_text(shipped_text(), "d.json",
                                   {design::parse_override("/campaign/runs=100001")});
  });
  EXPECT_EQ(e.pointer(), "/campaign/runs");
}

// ---- Campaign logs ---------------------------------------------------------------------------

const std::string kHeader = "{\"header\":{\"runs\":2}}\n";
const std::string kRun0 =
    "{\"run\":0,\"results\":[{\"controller\":\"l1andi\",\"status\":\"ok\",\"metrics\":{\"p\":"
    "{\"x\":1.5}},\"requirements\":{\"R1\":true}}]}\n";

TEST(CampaignLog, AWellFormedLogIsReadWithItsRunIndices) {
  const report::RunLog log = report::parse_run_log(kHeader + kRun0, "runs.jsonl");
  EXPECT_EQ(log.header.at("runs"), 2);
  ASSERT_EQ(log.runs.size(), 1u);
  EXPECT_EQ(log.run_index.at(0), 0);
  EXPECT_EQ(log.good_bytes, kHeader.size() + kRun0.size());
}

TEST(CampaignLog, ATornLastLineIsDropped) {
  const std::string text = kHeader + kRun0 + "{\"run\":1,\"res";
  const report::RunLog log = report::parse_run_log(text, "runs.jsonl");
  EXPECT_EQ(log.runs.size(), 1u);
  EXPECT_EQ(log.good_bytes, kHeader.size() + kRun0.size());
}

struct BadLine {
  const char* line;
  const char* pointer;
  const char* message;
};

TEST(CampaignLog, ACompleteLineOfTheWrongShapeIsBadInputNamingLineAndPointer) {
  // Before: each of these reached summarise() or merge and threw nlohmann::type_error there,
  // which the CLI reported as an internal error (exit 1) instead of bad input (exit 2).
  const BadLine cases[] = {
      {"[1,2]", "", "line 2: expected a run object, got array"},
      {"{\"results\":[]}", "/run", "line 2: expected the run index"},
      {"{\"run\":-4,\"results\":[]}", "/run", "integer >= 0"},
      {"{\"run\":1.5,\"results\":[]}", "/run", "integer >= 0"},
      {"{\"run\":0,\"results\":{}}", "/results", "expected an array"},
      {"{\"run\":0,\"results\":[7]}", "/results/0", "expected an object, got number"},
      {"{\"run\":0,\"results\":[{\"status\":\"ok\"}]}", "/results/0/controller", "controller"},
      {"{\"run\":0,\"results\":[{\"controller\":\"pid\",\"status\":\"ok\"}]}",
       "/results/0/controller", "unknown controller 'pid'"},
      {"{\"run\":0,\"results\":[{\"controller\":\"ndi\",\"status\":\"fine\"}]}",
       "/results/0/status", "expected ok, saturated, unstable, diverged or trim_failed"},
      {"{\"run\":0,\"results\":[{\"controller\":\"ndi\",\"status\":\"ok\",\"metrics\":3}]}",
       "/results/0/metrics", "expected an object"},
      {"{\"run\":0,\"results\":[{\"controller\":\"ndi\",\"status\":\"ok\",\"requirements\":"
       "{\"a/b\":1}}]}",
       "/results/0/requirements/a~1b", "expected true or false"},
  };
  for (const BadLine& c : cases) {
    const design::InputError e = catch_input_error(
        [&] { (void)report::parse_run_log(kHeader + c.line + "\n", "runs.jsonl"); });
    EXPECT_EQ(e.file(), "runs.jsonl") << c.line;
    EXPECT_EQ(e.pointer(), c.pointer) << c.line;
    EXPECT_TRUE(contains(e.message(), c.message)) << c.line << " -> " << e.what();
  }
}

TEST(CampaignLog, ALogWithoutHeaderIsRefused) {
  EXPECT_TRUE(contains(
      catch_input_error([] { (void)report::parse_run_log("", "r.jsonl"); }).message(),
      "no campaign header"));
  EXPECT_TRUE(contains(
      catch_input_error([] { (void)report::parse_run_log("5\n", "r.jsonl"); }).message(),
      "line 1 is not a campaign header"));
}

// ---- The NaN policy --------------------------------------------------------------------------

TEST(NanPolicy, NonFinitePointersFindsEveryNaNAndInfinityWithItsPointer) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const nlohmann::json j = {{"a", 1.0}, {"b", {0.0, nan}}, {"c/d", {{"e", -inf}}}, {"f", nullptr}};
  EXPECT_EQ(report::non_finite_pointers(j), (std::vector<std::string>{"/b/1", "/c~1d/e"}));
  EXPECT_THROW((void)report::dump_finite(j), Error);
  EXPECT_EQ(report::dump_finite({{"f", nullptr}, {"g", 2}}, -1), "{\"f\":null,\"g\":2}");
}

}  // namespace
}  // namespace l1andi
