#pragma once
// What a campaign produces, as plain data (docs/campaigns.md): one record per run, the campaign's
// identity (the header of its log) and the summary. No file format here: report/campaign_json.hpp
// writes and reads them as runs.jsonl and summary.json.
//
// A run's metrics are the typed metric table (sim/metric_table.hpp): one value per field of
// sim::metric_fields(), in that order, NaN where a metric is undefined or not finite (what the
// log writes as null, so a record read back from its line is the record written).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "l1andi/campaign/dispersion.hpp"
#include "l1andi/campaign/statistics.hpp"
#include "l1andi/control/rate_controller.hpp"
#include "l1andi/sim/metric_table.hpp"

namespace l1andi::campaign {

/// The outcome of one controller's run: the simulator's statuses, and trim_failed for a case
/// that does not trim (nothing flown).
enum class RunStatus { ok, saturated, unstable, diverged, trim_failed };
/// "ok", "saturated", "unstable", "diverged", "trim_failed".
const char* to_string(RunStatus s);
/// The status named `name`; std::nullopt for any other text.
std::optional<RunStatus> run_status(const std::string& name);
/// The campaign status of a simulator status.
RunStatus run_status(sim::RunStatus s);
/// Diverged, unstable and untrimmed runs fail every requirement.
bool failed_to_fly(RunStatus s);

/// One value per sim::metric_fields() entry (same order); NaN where undefined.
using MetricValues = std::vector<double>;
/// The values of a flown run's metrics (non-finite values are NaN).
MetricValues metric_values(const sim::ScenarioMetrics& m);
/// The value of metric `name` (NaN when undefined or when the table has no such name).
double metric_value(const MetricValues& v, const std::string& name);

/// One controller's result in a run.
struct ControllerResult {
  control::ControllerKind controller = control::ControllerKind::l1andi;
  RunStatus status = RunStatus::ok;
  std::string reason;
  std::optional<MetricValues> metrics;  ///< absent when nothing was flown (trim_failed)
  /// Requirement id → passed, for the requirements that apply to the controller; absent when
  /// nothing was flown.
  std::optional<std::map<std::string, bool>> requirements;
};

/// One run of a campaign: its index, the drawn case, the trim and each controller's result.
struct RunRecord {
  long run = 0;
  /// The drawn value of every dispersed parameter (absent: the design's value). Absent only in a
  /// record read from a log line without "case".
  std::optional<std::array<std::optional<double>, kParameters>> drawn;
  /// The trim's status ("converged", …) or "failed"; absent only in a record read from a log line
  /// without "trim".
  std::optional<std::string> trim;
  std::vector<ControllerResult> results;
};

/// True when the case did not trim or a controller's status is not ok (the progress line's
/// failures).
bool has_failure(const RunRecord& r);

/// A --set override as the header records it: the pointer and the value as JSON text.
struct OverrideText {
  std::string pointer, value;
  bool operator==(const OverrideText&) const = default;
};

/// What identifies a campaign beyond its design's document and its spec.
struct CampaignIdentity {
  /// Which gains the design's rate controller carries: "design" (its document's) or "tuned"
  /// (replaced by the caller: `run` flies the tuner's gains). Stated with their hash.
  std::string gains_source = "design";
  /// The --set overrides applied to the document, in order (recorded; merge re-applies them).
  std::vector<OverrideText> overrides;
};

/// The version of the runs.jsonl format, "log_format" in its header (logs of other versions
/// are refused by --resume and merge, saying so).
inline constexpr int kLogFormat = 2;

/// The campaign's identity, line 1 of its log: everything that changes the runs (resume and
/// merge compare all of it and name the first field that differs).
struct CampaignHeader {
  int log_format = kLogFormat;
  std::string tool;           ///< "l1andi VERSION"
  std::string design_sha256;  ///< of the resolved design document (overrides applied)
  CampaignIdentity identity;
  std::string gains_hash;  ///< gains_sha256 of the flown gains
  std::uint64_t seed = 0;
  long runs = 0;
  std::string scenario;
  std::vector<control::ControllerKind> controllers;
  bool reference_system = false;
  std::string sensor_noise;  ///< the sensor-noise generator (random.hpp)
  std::string shard;         ///< "K/N", "merged", or empty (not recorded)
};

/// One row of the dispersion table: parameter, unit, nominal (the design's value, NaN when it
/// has none), distribution ("nominal" when not dispersed) and source.
struct DispersionRow {
  std::string parameter, unit;
  double nominal = 0.0;
  std::string distribution, source;
};

/// Statistics of one metric of one controller over the runs.
struct MetricSummary {
  std::string name;  ///< the metric's name in sim::metric_fields()
  SampleStatistics statistics;
};

struct ControllerSummary {
  control::ControllerKind controller = control::ControllerKind::l1andi;
  /// Runs per status, indexed by RunStatus.
  std::array<long, 5> status_counts{};
  std::vector<MetricSummary> metrics;  ///< the metrics its runs have, in table order
};

/// A run among the worst of a requirement: its index and the metric's value (NaN when the run
/// failed to fly or the metric is undefined).
struct WorstRun {
  long run = 0;
  double value = 0.0;
};

/// One requirement's verdict for one controller.
struct RequirementSummary {
  Requirement requirement;
  control::ControllerKind controller = control::ControllerKind::l1andi;
  RequirementVerdict verdict;
  std::vector<WorstRun> worst_runs;  ///< worst first
};

/// The statistics of a campaign's log.
struct CampaignSummary {
  long runs = 0;           ///< the runs in the log
  long campaign_runs = 0;  ///< the campaign's
  bool partial = false;    ///< one shard's log, or fewer runs than the campaign has
  std::uint64_t seed = 0;
  std::string scenario;
  std::string design_sha256;             ///< from the log's header
  std::string gains_source, gains_hash;  ///< from the log's header
  std::vector<DispersionRow> dispersions;
  std::vector<ControllerSummary> per_controller;  ///< the campaign's controllers, in order
  std::vector<RequirementSummary> requirements;   ///< requirement by requirement, per controller
  std::string shard;  ///< "K/N" for one shard's log of several, else empty
};

}  // namespace l1andi::campaign
