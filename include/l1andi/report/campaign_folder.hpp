#pragma once
// A campaign folder (docs/campaigns.md): the runner (campaign/campaign.hpp) wired to the JSONL
// writer of runs.jsonl, its resume and merge, and summary.json.
//
// Files of a campaign folder:
//   runs.jsonl    line 1 {"header": {...}} (the campaign's identity, campaign_json.hpp), then one
//                 line per run, appended run by run as the runner hands the records to the
//                 JsonlRunWriter, every write checked (the first failure ends the campaign with
//                 an Error naming the file and errno);
//   summary.json  the statistics of runs.jsonl read back (written atomically at the end);
//   .lock         while a process works in the folder (core/folder_lock.hpp).
// Resume: the header must equal this campaign's (the first field that differs is named); a
// torn last line (no newline, or not JSON) is dropped; the campaign continues with the shard's
// first run not in the file.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/report/run_log.hpp"

namespace l1andi::report {

/// runs.jsonl opened for appending: each record one line, every write checked: the first
/// failure throws Error("output", …) naming the file, the run and strerror (the complete lines
/// before it stay; a partly written line is a torn last line, which --resume drops).
class JsonlRunWriter : public campaign::RunSink {
 public:
  explicit JsonlRunWriter(std::string path);
  ~JsonlRunWriter() override;
  JsonlRunWriter(const JsonlRunWriter&) = delete;
  JsonlRunWriter& operator=(const JsonlRunWriter&) = delete;
  void write(const campaign::RunRecord& r) override;
  /// Closes the file (a failure throws Error("output", …)).
  void finish() override;

 private:
  std::string path_;
  int fd_ = -1;
};

/// The records of a log, typed (RunLogReader, default policy: a torn tail ends the log).
class JsonlRunReader : public campaign::RunSource {
 public:
  explicit JsonlRunReader(const std::string& path);
  bool next(campaign::RunRecord& r) override;
  std::string name() const override { return path_; }
  const nlohmann::json& header() const { return log_.header(); }

 private:
  std::string path_;
  RunLogReader log_;
};

struct FolderOptions {
  std::string out_dir;
  int threads = 0;                       ///< 0: all hardware threads
  int shard_index = 0, shard_count = 1;  ///< runs i with i mod count = index
  bool resume = false;
  std::function<void(const campaign::Progress&)> progress;  ///< called from the writing thread
};

/// Flies the campaign's shard into o.out_dir: locks it for the whole job, checks the spill
/// location, writes (or, with resume, checks and continues) runs.jsonl, flies the shard's runs
/// not yet in it through `flyer`, then writes summary.json (its statistics read back from
/// runs.jsonl); returns the summary. `header`: the campaign's (campaign_header, no shard).
/// Bad use (an existing runs.jsonl without --resume, a header that differs, naming the field)
/// throws InputError; a folder in use, a failed write or a full spill location throws
/// Error("output", …) naming the file, the operation and strerror.
nlohmann::json fly_campaign_folder(const campaign::CaseFlyer& flyer,
                                   const campaign::CampaignSettings& s,
                                   const campaign::CampaignHeader& header, const FolderOptions& o);

struct MergeOptions {
  /// Merge what there is: missing shards, incomplete shards and corrupt lines are left out
  /// (each reported through `note`) instead of refused; the summary says "partial": true when
  /// runs are missing.
  bool partial = false;
  std::function<void(const std::string&)> note;
};

/// Combines shard folders into out_dir (runs.jsonl in run order + summary.json): the same
/// result as one unsharded campaign. Locks out_dir. `header`: the campaign merged (no shard).
/// Throws InputError naming the file (and the header field or line) for a shard of another
/// campaign, of an older log format, a run twice or out of place, and — unless partial — a
/// missing shard, an incomplete shard or a corrupt line.
nlohmann::json merge_campaigns(const std::vector<std::string>& dirs, const std::string& out_dir,
                               const campaign::CampaignSettings& s,
                               const campaign::CampaignHeader& header, const MergeOptions& m = {});

}  // namespace l1andi::report
