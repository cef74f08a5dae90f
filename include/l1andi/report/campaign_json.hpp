#pragma once
// The JSON forms of a campaign's typed results (campaign/results.hpp): the lines of runs.jsonl,
// its header, and summary.json; and back, for --resume and merge. Non-finite values are null
// (a record's NaN metrics), so a record written and read back is the same record, and a line
// read and written again is the same bytes (nlohmann::json: keys in order, shortest round-trip
// numbers).
//
//   header  {"header": {"log_format", "tool", "design_sha256", "gains": {"source", "hash"},
//            "overrides": [{"pointer", "value"}], "seed", "runs", "scenario", "controllers",
//            "reference_system", "sensor_noise", "shard"}}
//   run     {"run", "case": {PARAMETER: value}, "trim", "results": [{"controller", "status",
//            "reason", "metrics": {…}, "requirements": {ID: passed}}]} (a trim failure: no
//            metrics, no requirements)

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "l1andi/campaign/results.hpp"
#include "l1andi/design/design_file.hpp"

namespace l1andi::report {

/// A run's line of runs.jsonl (without the newline: dump() it).
nlohmann::json run_record_json(const campaign::RunRecord& r);
/// The record of a run line that RunLogReader has checked (run_log.hpp): metrics by the names of
/// sim::metric_fields() (a missing or non-number leaf is NaN; other leaves are not read), the
/// case by parameter name.
campaign::RunRecord run_record_from_json(const nlohmann::json& line);

/// The value of line 1's "header" (with "shard" when h.shard is set).
nlohmann::json campaign_header_json(const campaign::CampaignHeader& h);
/// summary.json (its value; written with dump(2)).
nlohmann::json campaign_summary_json(const campaign::CampaignSummary& s);

/// The overrides as the header records them (pointer, value as JSON text).
std::vector<campaign::OverrideText> override_texts(const std::vector<design::Override>& o);

/// A log's header that is not of this log format (older programs wrote none) is refused:
/// InputError naming `path` and /header/log_format, saying so.
void check_log_format(const nlohmann::json& h, const std::string& path);
/// Compares a log's header with the expected one: an InputError naming the log, /header/FIELD of
/// the first field that differs, and every field that differs with both values (an older log
/// format is said so first). `mine` names the expected side ("this campaign").
void check_header(const nlohmann::json& logged, const nlohmann::json& expected,
                  const std::string& path, const std::string& mine);

/// What a log's header records of its campaign (`merge` takes these from its shards), checked:
/// InputError naming the log and /header/FIELD for a missing or malformed field or an older
/// log format.
struct LoggedCampaign {
  long runs = 0;
  std::uint64_t seed = 0;
  std::vector<control::ControllerKind> controllers;
  std::string gains_source = "design";
  std::vector<design::Override> overrides;
  int shard_index = 0, shard_count = 1;  ///< "K/N"; a merged log is refused
};
LoggedCampaign read_logged_campaign(const std::string& runs_jsonl);

}  // namespace l1andi::report
