#pragma once
// Reading a campaign log (runs.jsonl) back, for --resume, merge and the statistics (the records
// come back typed: campaign/results.hpp). The log is
// outside data: a user may hand any file to `merge`, and a killed campaign leaves a torn line.
// So every line is checked for the structure the statistics rely on before it is used:
//   line 1   {"header": {...}}                                   (compared by the caller)
//   line k   {"run": integer >= 0, "results": [{"controller": known name, "status": one of
//            ok|saturated|diverged|trim_failed, "metrics": object (optional), "requirements":
//            object of booleans (optional), ...}], ...}
// By default (resume, summaries) a torn last line (no newline) or a line that is not JSON ends the
// log there (`good_bytes` says where); `merge` refuses them, naming the line, or with --partial
// skips a corrupt line and drops a torn one (BadLinePolicy). A complete JSON line of the wrong
// shape is always an InputError naming the line and pointer.

#include <cstdint>
#include <istream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "l1andi/campaign/results.hpp"

namespace l1andi::report {

struct RunLog {
  nlohmann::json header;          ///< the value of line 1's "header"
  std::vector<std::string> runs;  ///< the run lines, in file order, each checked as above
  std::vector<long> run_index;    ///< their "run" values
  std::uintmax_t good_bytes = 0;  ///< length of the file up to the last accepted line
};

/// Reads a log one line at a time (memory independent of its length): the header on
/// construction, then each accepted run line.
/// What a reader does with a torn last line or a complete line that is not JSON.
enum class BadLinePolicy {
  end_log,  ///< the log ends before it (what --resume truncates and flies again)
  refuse,   ///< InputError(file, "", "line N: …")
  skip,     ///< a corrupt line is skipped, a torn last line dropped; both listed in dropped()
};

class RunLogReader {
 public:
  /// The log in the file at `path`: throws design::InputError when it cannot be read, is over
  /// 1 GiB, or has no header.
  static RunLogReader open_file(const std::string& path);
  /// The same from the text of a log; `name` stands for the file in messages.
  static RunLogReader from_text(const std::string& text, const std::string& name);

  /// The value of line 1's "header".
  const nlohmann::json& header() const { return header_; }
  /// The next run line, parsed into `run` (checked as above; a malformed complete line throws
  /// design::InputError) and as text into `text`; false at the end of the log (end of file, a
  /// torn last line, or a line that is not JSON).
  bool next(nlohmann::json& run, std::string& text);
  /// The same, read into a typed record (run_record_from_json, campaign_json.hpp).
  bool next(campaign::RunRecord& run, std::string& text);
  /// Length of the log up to the end of the last accepted line (where a torn tail starts).
  std::uintmax_t good_bytes() const { return good_bytes_; }
  /// The number of the last line read (1: the header), for messages.
  long line_number() const { return line_number_; }
  /// The policy for the lines after the header (default BadLinePolicy::end_log).
  void set_bad_line_policy(BadLinePolicy p) { policy_ = p; }
  /// Under BadLinePolicy::skip: the lines left out, "line N: why", in file order.
  const std::vector<std::string>& dropped() const { return dropped_; }

 private:
  RunLogReader(std::unique_ptr<std::istream> in, std::string name);
  bool read_json_line(std::string& line, nlohmann::json& j);

  std::unique_ptr<std::istream> in_;
  std::string name_;
  nlohmann::json header_;
  long line_number_ = 0;
  std::uintmax_t good_bytes_ = 0;
  bool ended_ = false;
  BadLinePolicy policy_ = BadLinePolicy::end_log;
  std::vector<std::string> dropped_;
};

/// All of a log given as text (the fuzz target and tests); `name` stands for the file in
/// messages. Throws as RunLogReader.
RunLog parse_run_log(const std::string& text, const std::string& name);

}  // namespace l1andi::report
