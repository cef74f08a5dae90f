// The typed results of a campaign (campaign/results.hpp): requirements judged on the typed
// metrics, the summary of a stream of records against hand-computed counts, and the JSONL form
// of a record (report/campaign_json.hpp): record → line → record is the identity, and so is
// line → record → line.
#include "l1andi/campaign/results.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/report/run_log.hpp"
#include "support/temp_dir.hpp"

namespace l1andi::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
using control::ControllerKind;

std::size_t index_of(const std::string& name) {
  const std::vector<std::string>& n = sim::metric_names();
  const auto it = std::find(n.begin(), n.end(), name);
  EXPECT_NE(it, n.end()) << name;
  return static_cast<std::size_t>(it - n.begin());
}

// Metrics with every value defined (0, 1, 2, … by table order) but `name`, which is `v`.
MetricValues metrics_with(const std::string& name, double v) {
  MetricValues m(sim::metric_fields().size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = static_cast<double>(i);
  m[index_of(name)] = v;
  return m;
}

Requirement requirement(const std::string& id, const std::string& metric, double limit,
                        bool at_most, std::vector<ControllerKind> controllers = {}) {
  Requirement q;
  q.id = id;
  q.text = id + " text";
  q.metric = metric;
  q.limit = limit;
  q.at_most = at_most;
  q.controllers = std::move(controllers);
  return q;
}

const std::string kPeak = "/p/peak_abs_error_after_event";
const std::string kSettle = "/q/settling_time_s";

// ---- requirements on typed metrics -------------------------------------------------------

TEST(TypedRequirements, AMetricIsJudgedAgainstItsLimitAndAFailureToFlyFailsEveryRequirement) {
  const Requirement at_most = requirement("R1", kPeak, 2.0, true);
  const Requirement at_least = requirement("R2", kPeak, 2.0, false);
  // Hand-computed: ≤ 2 holds for 1.5 and for 2 (the limit itself), not for 2.5.
  EXPECT_TRUE(passes(at_most, RunStatus::ok, metric_value(metrics_with(kPeak, 1.5), kPeak)));
  EXPECT_TRUE(passes(at_most, RunStatus::ok, 2.0));
  EXPECT_FALSE(passes(at_most, RunStatus::ok, 2.5));
  EXPECT_TRUE(passes(at_least, RunStatus::ok, 2.5));
  EXPECT_FALSE(passes(at_least, RunStatus::ok, 1.5));
  // Saturated runs are judged on their metric; diverged, unstable and untrimmed never pass.
  EXPECT_TRUE(passes(at_most, RunStatus::saturated, 1.0));
  EXPECT_FALSE(passes(at_most, RunStatus::diverged, 1.0));
  EXPECT_FALSE(passes(at_most, RunStatus::unstable, 1.0));
  EXPECT_FALSE(passes(at_most, RunStatus::trim_failed, 1.0));
  // An undefined metric passes neither side.
  EXPECT_FALSE(passes(at_most, RunStatus::ok, kNaN));
  EXPECT_FALSE(passes(at_least, RunStatus::ok, kNaN));
}

TEST(TypedRequirements, JudgeGivesAVerdictForEveryRequirementThatAppliesByMetricName) {
  const std::vector<Requirement> qs = {
      requirement("R-peak", kPeak, 2.0, true),
      requirement("R-settle", kSettle, 1.0, true, {ControllerKind::ndi}),
      requirement("R-l1", kPeak, 0.5, true, {ControllerKind::l1andi})};
  MetricValues m = metrics_with(kPeak, 1.5);
  m[index_of(kSettle)] = 0.8;
  const std::map<std::string, bool> ndi = judge(qs, ControllerKind::ndi, RunStatus::ok, m);
  EXPECT_EQ(ndi, (std::map<std::string, bool>{{"R-peak", true}, {"R-settle", true}}));
  const std::map<std::string, bool> l1 = judge(qs, ControllerKind::l1andi, RunStatus::ok, m);
  EXPECT_EQ(l1, (std::map<std::string, bool>{{"R-l1", false}, {"R-peak", true}}));
  EXPECT_TRUE(std::isnan(metric_value(m, "/no/such_metric")));
}

TEST(TypedRequirements, ARecordHasTheFlownMetricsWithNonFiniteValuesUndefined) {
  CampaignSettings s;
  s.spec.requirements = {requirement("R1", kSettle, 1.0, true)};
  Case k;
  k.run = 4;
  k.value[static_cast<std::size_t>(Parameter::mass_kg)] = 9000.0;
  FlownCase flown;
  flown.trim = "converged";
  FlownController f;
  f.controller = ControllerKind::ndi;
  f.metrics.run.rate[1].settling_time_s = kInf;  // never settles
  f.metrics.run.rate[0].peak_abs_error_after_event = 0.25;
  flown.results.push_back(f);
  const RunRecord r = make_record(k, flown, s);
  EXPECT_EQ(r.run, 4);
  ASSERT_TRUE(r.drawn.has_value());
  EXPECT_EQ((*r.drawn)[static_cast<std::size_t>(Parameter::mass_kg)], 9000.0);
  ASSERT_EQ(r.results.size(), 1u);
  ASSERT_TRUE(r.results[0].metrics.has_value());
  EXPECT_TRUE(std::isnan((*r.results[0].metrics)[index_of(kSettle)]));
  EXPECT_EQ((*r.results[0].metrics)[index_of(kPeak)], 0.25);
  // Bound (35) is undefined for a run without one.
  EXPECT_TRUE(std::isnan((*r.results[0].metrics)[index_of("/prediction_error_over_bound35")]));
  EXPECT_EQ(*r.results[0].requirements, (std::map<std::string, bool>{{"R1", false}}));
  EXPECT_FALSE(has_failure(r));
  flown.trim = "failed";
  flown.results[0].status = RunStatus::trim_failed;
  flown.results[0].reason = "no trim";
  const RunRecord t = make_record(k, flown, s);
  EXPECT_FALSE(t.results[0].metrics.has_value());
  EXPECT_FALSE(t.results[0].requirements.has_value());
  EXPECT_TRUE(has_failure(t));
}

// ---- the summary of typed records ---------------------------------------------------------

class VectorSource : public RunSource {
 public:
  explicit VectorSource(std::vector<RunRecord> r) : records_(std::move(r)) {}
  bool next(RunRecord& r) override {
    if (at_ == records_.size()) return false;
    r = records_[at_++];
    return true;
  }
  std::string name() const override { return "records"; }

 private:
  std::vector<RunRecord> records_;
  std::size_t at_ = 0;
};

ControllerResult result(ControllerKind k, RunStatus s, double peak,
                        const std::vector<Requirement>& qs) {
  ControllerResult r;
  r.controller = k;
  r.status = s;
  if (s != RunStatus::trim_failed) {
    r.metrics = metrics_with(kPeak, peak);
    r.requirements = judge(qs, k, s, *r.metrics);
  }
  return r;
}

class TypedSummary : public l1andi::testing::TempDirTest {};

TEST_F(TypedSummary, CountsVerdictsAndWorstRunsAsComputedByHand) {
  CampaignSettings s;
  s.spec.scenario = "sc";
  s.spec.runs = 5;
  s.spec.seed = 3;
  s.spec.worst_runs = 2;
  s.spec.controllers = {ControllerKind::ndi};
  s.spec.requirements = {requirement("R1", kPeak, 2.0, true)};
  s.nominal.fill(1.0);
  const auto& qs = s.spec.requirements;
  // Runs 0, 1, 2, 4 (run 3 missing): peaks 1.0 (pass), 3.0 (fail), diverged, 1.5 (pass).
  std::vector<RunRecord> records(4);
  const long index[] = {0, 1, 2, 4};
  const double peak[] = {1.0, 3.0, 0.5, 1.5};
  const RunStatus status[] = {RunStatus::ok, RunStatus::ok, RunStatus::diverged,
                              RunStatus::saturated};
  for (int i = 0; i < 4; ++i) {
    records[i].run = index[i];
    records[i].results = {result(ControllerKind::ndi, status[i], peak[i], qs)};
  }
  CampaignHeader h;
  h.design_sha256 = "abc";
  h.gains_hash = "def";
  h.identity.gains_source = "tuned";
  h.shard = "0/1";
  VectorSource src(records);
  const CampaignSummary out = summarise(src, s, h, dir_.string());
  EXPECT_EQ(out.runs, 4);
  EXPECT_EQ(out.campaign_runs, 5);
  EXPECT_TRUE(out.partial) << "4 of 5 runs";
  EXPECT_TRUE(out.shard.empty()) << "0/1 is the whole campaign, not one shard of several";
  EXPECT_EQ(out.design_sha256, "abc");
  EXPECT_EQ(out.gains_source, "tuned");
  ASSERT_EQ(out.per_controller.size(), 1u);
  const ControllerSummary& pc = out.per_controller[0];
  EXPECT_EQ(pc.status_counts[static_cast<std::size_t>(RunStatus::ok)], 2);
  EXPECT_EQ(pc.status_counts[static_cast<std::size_t>(RunStatus::saturated)], 1);
  EXPECT_EQ(pc.status_counts[static_cast<std::size_t>(RunStatus::diverged)], 1);
  ASSERT_EQ(pc.metrics.size(), sim::metric_fields().size());
  const MetricSummary& m = pc.metrics[index_of(kPeak)];
  EXPECT_EQ(m.name, kPeak);
  EXPECT_EQ(m.statistics.count, 4);
  EXPECT_EQ(m.statistics.mean, (1.0 + 3.0 + 0.5 + 1.5) / 4.0);
  EXPECT_EQ(m.statistics.max, 3.0);
  ASSERT_EQ(out.requirements.size(), 1u);
  const RequirementSummary& r = out.requirements[0];
  EXPECT_EQ(r.verdict.runs, 4);
  EXPECT_EQ(r.verdict.passes, 2);
  // 2 of 4: the one-sided 95 % upper bound p_U solves P(Bin(4, p) <= 2) = 0.05, i.e.
  // 4p³(1 − p) + p⁴ = 0.95, p_U ≈ 0.902 < 0.99: shown violated.
  EXPECT_NEAR(r.verdict.upper_bound, 0.902, 0.001);
  EXPECT_EQ(r.verdict.verdict, "FAIL");
  // Worst first: the diverged run (no value), then the largest peak.
  ASSERT_EQ(r.worst_runs.size(), 2u);
  EXPECT_EQ(r.worst_runs[0].run, 2);
  EXPECT_TRUE(std::isnan(r.worst_runs[0].value));
  EXPECT_EQ(r.worst_runs[1].run, 1);
  EXPECT_EQ(r.worst_runs[1].value, 3.0);
  EXPECT_EQ(out.dispersions.size(), static_cast<std::size_t>(kParameters));

  // One shard of several is partial and says which; runs out of order are refused.
  h.shard = "1/3";
  VectorSource again(records);
  EXPECT_EQ(summarise(again, s, h, dir_.string()).shard, "1/3");
  std::swap(records[0], records[1]);
  VectorSource swapped(records);
  EXPECT_THROW((void)summarise(swapped, s, h, dir_.string()), Error);
}

// ---- the JSONL form -------------------------------------------------------------------------

bool same_value(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.run, b.run);
  ASSERT_EQ(a.drawn.has_value(), b.drawn.has_value());
  if (a.drawn) {
    EXPECT_EQ(*a.drawn, *b.drawn);
  }
  EXPECT_EQ(a.trim, b.trim);
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    const ControllerResult &x = a.results[i], &y = b.results[i];
    EXPECT_EQ(x.controller, y.controller) << i;
    EXPECT_EQ(x.status, y.status) << i;
    EXPECT_EQ(x.reason, y.reason) << i;
    EXPECT_EQ(x.requirements, y.requirements) << i;
    ASSERT_EQ(x.metrics.has_value(), y.metrics.has_value()) << i;
    if (!x.metrics) continue;
    ASSERT_EQ(x.metrics->size(), y.metrics->size());
    for (std::size_t m = 0; m < x.metrics->size(); ++m) {
      EXPECT_TRUE(same_value((*x.metrics)[m], (*y.metrics)[m]))
          << sim::metric_names()[m] << ": " << (*x.metrics)[m] << " vs " << (*y.metrics)[m];
    }
  }
}

// Every field set: every parameter drawn (values that need all 17 digits, a negative zero), the
// trim, results of every status, undefined (NaN) metrics, verdicts both ways, a reason with
// characters JSON escapes.
RunRecord full_record() {
  RunRecord r;
  r.run = 123456;
  std::array<std::optional<double>, kParameters> drawn;
  for (int p = 0; p < kParameters; ++p) drawn[p] = 0.1 * (p + 1) + 1e-17 * p;
  drawn[3] = -0.0;
  drawn[4] = 1e300;
  r.drawn = drawn;
  r.trim = "converged_inaccurate";
  const RunStatus statuses[] = {RunStatus::ok, RunStatus::saturated, RunStatus::unstable,
                                RunStatus::diverged};
  const ControllerKind kinds[] = {ControllerKind::l1andi, ControllerKind::ndi, ControllerKind::andi,
                                  ControllerKind::mrac};
  for (int i = 0; i < 4; ++i) {
    ControllerResult c;
    c.controller = kinds[i];
    c.status = statuses[i];
    c.reason = i == 0 ? "" : "reason \"" + std::to_string(i) + "\"\ttab \u00e9";
    MetricValues m(sim::metric_fields().size());
    for (std::size_t k = 0; k < m.size(); ++k) {
      m[k] = (k + static_cast<std::size_t>(i)) % 5 == 0 ? kNaN : 1.0 / 3.0 * static_cast<double>(k);
    }
    c.metrics = m;
    c.requirements = std::map<std::string, bool>{{"R-1", i % 2 == 0}, {"R/2~x", true}};
    r.results.push_back(c);
  }
  ControllerResult t;
  t.controller = ControllerKind::l1;
  t.status = RunStatus::trim_failed;
  t.reason = "trim: infeasible";
  r.results.push_back(t);
  return r;
}

const std::string kHeaderLine = "{\"header\":{\"runs\":1}}\n";

RunRecord read_back(const std::string& line) {
  report::RunLogReader log = report::RunLogReader::from_text(kHeaderLine + line + "\n", "r.jsonl");
  RunRecord r;
  std::string text;
  EXPECT_TRUE(log.next(r, text));
  EXPECT_EQ(text, line);
  return r;
}

TEST(CampaignJsonl, ARecordWrittenAndReadBackIsTheSameRecord) {
  const RunRecord r = full_record();
  const std::string line = report::run_record_json(r).dump();
  const RunRecord back = read_back(line);
  expect_same(r, back);
  // And the line written again is the same bytes.
  EXPECT_EQ(report::run_record_json(back).dump(), line);
  // NaN is null on the line, a status by its name, a trim failure without metrics.
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_TRUE(
      j.at("results").at(0).at("metrics").at("p").at("peak_abs_error_after_event").is_null());
  EXPECT_EQ(j.at("results").at(2).at("status"), "unstable");
  EXPECT_EQ(j.at("results").at(3).at("status"), "diverged");
  EXPECT_FALSE(j.at("results").at(4).contains("metrics"));
  EXPECT_FALSE(j.at("results").at(4).contains("requirements"));
  EXPECT_EQ(j.at("case").at("cg_offset_x_m").dump(), "-0.0");
}

TEST(CampaignJsonl, ARecordWithoutCaseOrTrimStaysWithout) {
  RunRecord r;
  r.run = 0;
  ControllerResult c;
  c.controller = ControllerKind::ndi;
  c.status = RunStatus::ok;
  r.results.push_back(c);
  const std::string line = report::run_record_json(r).dump();
  EXPECT_EQ(line,
            "{\"results\":[{\"controller\":\"ndi\",\"reason\":\"\",\"status\":\"ok\"}],"
            "\"run\":0}");
  expect_same(r, read_back(line));
}

TEST(CampaignJsonl, TheHeaderHasEveryIdentityField) {
  CampaignHeader h;
  h.tool = "l1andi 9";
  h.design_sha256 = "d";
  h.gains_hash = "g";
  h.identity = {"tuned", {{"/mass_kg", "9000.5"}, {"/campaign/scenario", "\"x\""}}};
  h.seed = 18446744073709551615ull;
  h.runs = 7;
  h.scenario = "s";
  h.controllers = {ControllerKind::l1andi, ControllerKind::mrac};
  h.reference_system = true;
  h.sensor_noise = "n";
  EXPECT_EQ(report::campaign_header_json(h).dump(),
            "{\"controllers\":[\"l1andi\",\"mrac\"],\"design_sha256\":\"d\",\"gains\":{\"hash\":"
            "\"g\",\"source\":\"tuned\"},\"log_format\":2,\"overrides\":[{\"pointer\":\"/mass_kg\","
            "\"value\":9000.5},{\"pointer\":\"/campaign/scenario\",\"value\":\"x\"}],"
            "\"reference_system\":true,\"runs\":7,\"scenario\":\"s\",\"seed\":"
            "18446744073709551615,\"sensor_noise\":\"n\",\"tool\":\"l1andi 9\"}");
  h.shard = "1/2";
  EXPECT_EQ(report::campaign_header_json(h).at("shard"), "1/2");
}

}  // namespace
}  // namespace l1andi::campaign
