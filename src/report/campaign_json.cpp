#include "l1andi/report/campaign_json.hpp"

#include <cmath>
#include <limits>

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/run_log.hpp"
#include "l1andi/sim/metric_table.hpp"

namespace l1andi::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// A JSON value for a message: its text, cut at 160 characters.
std::string shown(const nlohmann::json& v) {
  const std::string t = v.dump();
  return t.size() <= 160 ? t : t.substr(0, 157) + "...";
}

nlohmann::json statistics_json(const campaign::SampleStatistics& st) {
  return {{"count", st.count},
          {"undefined", st.undefined},
          {"mean", number(st.mean)},
          {"sd", number(st.sd)},
          {"min", number(st.min)},
          {"max", number(st.max)},
          {"p50", number(st.p50)},
          {"p95", number(st.p95)},
          {"p99", number(st.p99)},
          {"p95_upper_bound_95", number(st.p95_upper_bound)},
          {"p99_upper_bound_95", number(st.p99_upper_bound)}};
}

}  // namespace

nlohmann::json run_record_json(const campaign::RunRecord& r) {
  nlohmann::json line = {{"run", r.run}};
  if (r.drawn) {
    nlohmann::json drawn = nlohmann::json::object();
    for (int p = 0; p < campaign::kParameters; ++p) {
      const std::optional<double>& v = (*r.drawn)[static_cast<std::size_t>(p)];
      if (v) drawn[campaign::parameter_name(static_cast<campaign::Parameter>(p))] = *v;
    }
    line["case"] = drawn;
  }
  if (r.trim) line["trim"] = *r.trim;
  nlohmann::json results = nlohmann::json::array();
  for (const campaign::ControllerResult& c : r.results) {
    nlohmann::json j = {{"controller", control::to_string(c.controller)},
                        {"status", campaign::to_string(c.status)},
                        {"reason", c.reason}};
    if (c.metrics) {
      nlohmann::json metrics = nlohmann::json::object();
      const std::vector<sim::MetricField>& fields = sim::metric_fields();
      for (std::size_t m = 0; m < fields.size(); ++m) {
        metrics[nlohmann::json::json_pointer(fields[m].name)] =
            m < c.metrics->size() ? number((*c.metrics)[m]) : nlohmann::json();
      }
      j["metrics"] = metrics;
    }
    if (c.requirements) {
      nlohmann::json verdicts = nlohmann::json::object();
      for (const auto& [id, passed] : *c.requirements) verdicts[id] = passed;
      j["requirements"] = verdicts;
    }
    results.push_back(j);
  }
  line["results"] = results;
  return line;
}

campaign::RunRecord run_record_from_json(const nlohmann::json& line) {
  campaign::RunRecord r;
  r.run = line.at("run").get<long>();
  if (line.contains("case") && line.at("case").is_object()) {
    const nlohmann::json& k = line.at("case");
    std::array<std::optional<double>, campaign::kParameters> drawn;
    for (int p = 0; p < campaign::kParameters; ++p) {
      const char* name = campaign::parameter_name(static_cast<campaign::Parameter>(p));
      if (k.contains(name) && k.at(name).is_number()) {
        drawn[static_cast<std::size_t>(p)] = k.at(name).get<double>();
      }
    }
    r.drawn = drawn;
  }
  if (line.contains("trim") && line.at("trim").is_string()) {
    r.trim = line.at("trim").get<std::string>();
  }
  for (const nlohmann::json& j : line.at("results")) {
    campaign::ControllerResult c;
    c.controller = control::controller_kind(j.at("controller").get<std::string>());
    c.status = *campaign::run_status(j.at("status").get<std::string>());
    if (j.contains("reason") && j.at("reason").is_string()) {
      c.reason = j.at("reason").get<std::string>();
    }
    if (j.contains("metrics")) {
      const nlohmann::json& m = j.at("metrics");
      campaign::MetricValues values;
      for (const sim::MetricField& f : sim::metric_fields()) {
        const nlohmann::json::json_pointer ptr(f.name);
        values.push_back(m.contains(ptr) && m.at(ptr).is_number() ? m.at(ptr).get<double>() : kNaN);
      }
      c.metrics = std::move(values);
    }
    if (j.contains("requirements")) {
      std::map<std::string, bool> verdicts;
      for (const auto& [id, v] : j.at("requirements").items()) verdicts[id] = v.get<bool>();
      c.requirements = std::move(verdicts);
    }
    r.results.push_back(std::move(c));
  }
  return r;
}

nlohmann::json campaign_header_json(const campaign::CampaignHeader& h) {
  nlohmann::json kinds = nlohmann::json::array();
  for (control::ControllerKind k : h.controllers) kinds.push_back(control::to_string(k));
  nlohmann::json overrides = nlohmann::json::array();
  for (const campaign::OverrideText& o : h.identity.overrides) {
    overrides.push_back({{"pointer", o.pointer}, {"value", nlohmann::json::parse(o.value)}});
  }
  nlohmann::json j = {{"log_format", h.log_format},
                      {"tool", h.tool},
                      {"design_sha256", h.design_sha256},
                      {"gains", {{"source", h.identity.gains_source}, {"hash", h.gains_hash}}},
                      {"overrides", overrides},
                      {"seed", h.seed},
                      {"runs", h.runs},
                      {"scenario", h.scenario},
                      {"controllers", kinds},
                      {"reference_system", h.reference_system},
                      {"sensor_noise", h.sensor_noise}};
  if (!h.shard.empty()) j["shard"] = h.shard;
  return j;
}

nlohmann::json campaign_summary_json(const campaign::CampaignSummary& s) {
  nlohmann::json table = nlohmann::json::array();
  for (const campaign::DispersionRow& row : s.dispersions) {
    table.push_back({{"parameter", row.parameter},
                     {"unit", row.unit},
                     {"nominal", number(row.nominal)},
                     {"distribution", row.distribution},
                     {"source", row.source}});
  }
  nlohmann::json per_controller = nlohmann::json::object();
  for (const campaign::ControllerSummary& pc : s.per_controller) {
    nlohmann::json status = nlohmann::json::object();
    for (campaign::RunStatus st :
         {campaign::RunStatus::ok, campaign::RunStatus::saturated, campaign::RunStatus::unstable,
          campaign::RunStatus::diverged, campaign::RunStatus::trim_failed}) {
      status[campaign::to_string(st)] = pc.status_counts[static_cast<std::size_t>(st)];
    }
    nlohmann::json metrics = nlohmann::json::object();
    for (const campaign::MetricSummary& m : pc.metrics) {
      metrics[m.name] = statistics_json(m.statistics);
    }
    per_controller[control::to_string(pc.controller)] = {{"status_counts", status},
                                                         {"metrics", metrics}};
  }
  nlohmann::json requirements = nlohmann::json::array();
  for (const campaign::RequirementSummary& r : s.requirements) {
    const campaign::Requirement& q = r.requirement;
    const campaign::RequirementVerdict& v = r.verdict;
    nlohmann::json worst = nlohmann::json::array();
    for (const campaign::WorstRun& w : r.worst_runs) {
      worst.push_back({{"run", w.run}, {"value", number(w.value)}});
    }
    requirements.push_back({{"id", q.id},
                            {"text", q.text},
                            {"controller", control::to_string(r.controller)},
                            {"metric", q.metric},
                            {q.at_most ? "max" : "min", q.limit},
                            {"runs", v.runs},
                            {"pass_count", v.passes},
                            {"point_estimate", number(v.point_estimate)},
                            {"lower_bound", number(v.lower_bound)},
                            {"upper_bound", number(v.upper_bound)},
                            {"probability", q.probability},
                            {"confidence", q.confidence},
                            {"success_run_n", v.success_run_n},
                            {"verdict", v.verdict},
                            {"worst_runs", worst}});
  }
  nlohmann::json summary = {{"runs", s.runs},
                            {"campaign_runs", s.campaign_runs},
                            {"partial", s.partial},
                            {"seed", s.seed},
                            {"scenario", s.scenario},
                            {"design_sha256", s.design_sha256},
                            {"gains", {{"source", s.gains_source}, {"hash", s.gains_hash}}},
                            {"dispersions", table},
                            {"per_controller", per_controller},
                            {"requirements", requirements}};
  if (!s.shard.empty()) summary["shard"] = s.shard;
  return summary;
}

std::vector<campaign::OverrideText> override_texts(const std::vector<design::Override>& o) {
  std::vector<campaign::OverrideText> out;
  for (const design::Override& x : o) out.push_back({x.pointer, x.value.dump()});
  return out;
}

// A header of another log format (older programs wrote none) is refused, saying so.
void check_log_format(const nlohmann::json& h, const std::string& path) {
  using campaign::kLogFormat;
  if (h.is_object() && h.contains("log_format") && h.at("log_format") == kLogFormat) return;
  const std::string tool = h.is_object() && h.contains("tool") ? shown(h.at("tool")) : "l1andi";
  const std::string format = h.is_object() && h.contains("log_format")
                                 ? "log_format " + shown(h.at("log_format"))
                                 : "a header without log_format";
  throw design::InputError(
      path, "/header/log_format",
      "the log was written by " + tool + " in another format (" + format + "; this program " +
          "writes log_format " + std::to_string(kLogFormat) +
          ", whose header identifies the design by SHA-256 and states the flown gains): its "
          "runs cannot be continued or merged; fly the campaign into a new folder");
}

// Compares a log's header with the expected one: an InputError naming the log, /header/FIELD of
// the first field that differs, and every field that differs with both values (an older log
// format is said so first). `mine` names the expected side ("this campaign").
void check_header(const nlohmann::json& logged, const nlohmann::json& expected,
                  const std::string& path, const std::string& mine) {
  check_log_format(logged, path);
  std::string first, what;
  const auto differs = [&](const std::string& key, const std::string& text) {
    if (first.empty()) first = key;
    what += (what.empty() ? "" : "; ") + key + ": " + text;
  };
  for (const auto& [key, v] : expected.items()) {
    if (!logged.contains(key)) {
      differs(key, "not in the log, " + mine + " has " + shown(v));
    } else if (logged.at(key) != v) {
      std::string text = "the log has " + shown(logged.at(key)) + ", " + mine + " has " + shown(v);
      if (key == "gains" && logged.at(key).is_object() &&
          logged.at(key).value("source", "") != v.value("source", "")) {
        text += " (`run` flies the tuned gains, `campaign` and `merge` the design's)";
      }
      differs(key, text);
    }
  }
  for (const auto& [key, v] : logged.items()) {
    if (!expected.contains(key)) differs(key, "the log has " + shown(v) + ", " + mine + " none");
  }
  if (!first.empty()) {
    throw design::InputError(path, "/header/" + design::escape_pointer_token(first),
                             "the log is of another campaign: " + what);
  }
}

LoggedCampaign read_logged_campaign(const std::string& runs_jsonl) {
  const RunLogReader log = RunLogReader::open_file(runs_jsonl);
  const nlohmann::json& h = log.header();
  check_log_format(h, runs_jsonl);
  const auto bad = [&](const std::string& key, const std::string& what) {
    throw design::InputError(runs_jsonl, "/header/" + key, what);
  };
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!h.contains(key)) bad(key, "missing from the log's header");
    return h.at(key);
  };
  LoggedCampaign out;
  if (!field("runs").is_number_integer() || h.at("runs").get<long>() < 1) {
    bad("runs", "expected the number of runs, an integer >= 1");
  }
  out.runs = h.at("runs").get<long>();
  if (!field("seed").is_number_unsigned()) bad("seed", "expected the seed, an integer >= 0");
  out.seed = h.at("seed").get<std::uint64_t>();
  if (!field("controllers").is_array()) bad("controllers", "expected an array of names");
  for (const nlohmann::json& k : h.at("controllers")) {
    try {
      out.controllers.push_back(
          control::controller_kind(k.is_string() ? k.get<std::string>() : k.dump()));
    } catch (const Error& e) {
      bad("controllers", e.what());
    }
  }
  const nlohmann::json& gains = field("gains");
  if (!gains.is_object() || !gains.contains("source") ||
      (gains.at("source") != "design" && gains.at("source") != "tuned")) {
    bad("gains", "expected {\"source\": \"design\" or \"tuned\", \"hash\": …}");
  }
  out.gains_source = gains.at("source").get<std::string>();
  if (!field("overrides").is_array()) bad("overrides", "expected an array of overrides");
  for (const nlohmann::json& o : h.at("overrides")) {
    if (!o.is_object() || !o.contains("pointer") || !o.at("pointer").is_string() ||
        !o.contains("value")) {
      bad("overrides", "expected {\"pointer\": \"/json/pointer\", \"value\": …} entries");
    }
    out.overrides.push_back({o.at("pointer").get<std::string>(), o.at("value")});
  }
  const nlohmann::json& shard = field("shard");
  if (shard == "merged") {
    bad("shard", "a merged log, not a shard: merge the shard folders it was made from");
  }
  if (!shard.is_string() ||
      !campaign::parse_shard_text(shard.get<std::string>(), out.shard_index, out.shard_count)) {
    bad("shard", "expected K/N with 0 <= K < N, got " + shown(shard));
  }
  return out;
}

}  // namespace l1andi::report
