#include "l1andi/campaign/results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "l1andi/campaign/campaign.hpp"

namespace l1andi::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::saturated:
      return "saturated";
    case RunStatus::unstable:
      return "unstable";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::trim_failed:
      return "trim_failed";
  }
  return "ok";
}

std::optional<RunStatus> run_status(const std::string& name) {
  for (RunStatus s : {RunStatus::ok, RunStatus::saturated, RunStatus::unstable, RunStatus::diverged,
                      RunStatus::trim_failed}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

RunStatus run_status(sim::RunStatus s) {
  switch (s) {
    case sim::RunStatus::ok:
      return RunStatus::ok;
    case sim::RunStatus::saturated:
      return RunStatus::saturated;
    case sim::RunStatus::unstable:
      return RunStatus::unstable;
    case sim::RunStatus::diverged:
      return RunStatus::diverged;
  }
  return RunStatus::ok;
}

bool failed_to_fly(RunStatus s) {
  return s == RunStatus::diverged || s == RunStatus::unstable || s == RunStatus::trim_failed;
}

MetricValues metric_values(const sim::ScenarioMetrics& m) {
  MetricValues v;
  v.reserve(sim::metric_fields().size());
  for (const sim::MetricField& f : sim::metric_fields()) {
    const double x = f.value(m);
    v.push_back(std::isfinite(x) ? x : kNaN);
  }
  return v;
}

double metric_value(const MetricValues& v, const std::string& name) {
  const std::vector<std::string>& names = sim::metric_names();
  const auto it = std::find(names.begin(), names.end(), name);
  const auto i = static_cast<std::size_t>(it - names.begin());
  return it == names.end() || i >= v.size() ? kNaN : v[i];
}

bool has_failure(const RunRecord& r) {
  bool failed = r.trim && *r.trim == "failed";
  for (const ControllerResult& c : r.results) failed = failed || c.status != RunStatus::ok;
  return failed;
}

bool applies(const Requirement& r, control::ControllerKind k) {
  return r.controllers.empty() ||
         std::find(r.controllers.begin(), r.controllers.end(), k) != r.controllers.end();
}

bool passes(const Requirement& r, RunStatus status, double value) {
  if (failed_to_fly(status) || !std::isfinite(value)) return false;
  return r.at_most ? value <= r.limit : value >= r.limit;
}

std::map<std::string, bool> judge(const std::vector<Requirement>& requirements,
                                  control::ControllerKind k, RunStatus status,
                                  const MetricValues& m) {
  std::map<std::string, bool> out;
  for (const Requirement& q : requirements) {
    if (applies(q, k)) out[q.id] = passes(q, status, metric_value(m, q.metric));
  }
  return out;
}

RunRecord make_record(const Case& k, const FlownCase& flown, const CampaignSettings& s) {
  RunRecord r;
  r.run = k.run;
  r.drawn = k.value;
  r.trim = flown.trim;
  for (const FlownController& f : flown.results) {
    ControllerResult c;
    c.controller = f.controller;
    c.status = f.status;
    c.reason = f.reason;
    if (f.status != RunStatus::trim_failed) {
      c.metrics = metric_values(f.metrics);
      c.requirements = judge(s.spec.requirements, f.controller, f.status, *c.metrics);
    }
    r.results.push_back(std::move(c));
  }
  return r;
}

}  // namespace l1andi::campaign
