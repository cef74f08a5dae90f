#pragma once
// Reading a campaign log (runs.jsonl) back, for --resume, merge and the statistics. The log is
// outside data: a user may hand any file to `merge`, and a killed campaign leaves a torn line.
// So every line is checked for the structure the statistics rely on before it is used:
//   line 1   {"header": {...}}                                   (compared by the caller)
//   line k   {"run": integer >= 0, "results": [{"controller": known name, "status": one of
//            ok|saturated|diverged|trim_failed, "metrics": object (optional), "requirements":
//            object of booleans (optional), ...}], ...}
// A torn last line (no newline) or a line that is not JSON ends the log there (`good_bytes` says
// where); a complete JSON line of the wrong shape is an InputError naming the line and pointer.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace l1andi::campaign {

struct RunLog {
  nlohmann::json header;          ///< the value of line 1's "header"
  std::vector<std::string> runs;  ///< the run lines, in file order, each checked as above
  std::vector<long> run_index;    ///< their "run" values
  std::uintmax_t good_bytes = 0;  ///< length of the file up to the last accepted line
};

/// Reads the log at `path`; throws design::InputError when it cannot be read, has no header,
/// or holds a malformed complete line.
RunLog read_run_log(const std::string& path);

/// The same from the text of a log; `name` stands for the file in messages.
RunLog parse_run_log(const std::string& text, const std::string& name);

/// The same rules, streaming: calls on_run with each accepted run line (parsed, checked), in
/// file order, holding one line in memory at a time (the campaign summary: memory independent
/// of the number of runs); returns the header. Throws as read_run_log.
nlohmann::json for_each_run(const std::string& path,
                            const std::function<void(const nlohmann::json& run)>& on_run);

}  // namespace l1andi::campaign
