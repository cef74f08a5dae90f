// Fuzz target: the campaign log reader (runs.jsonl) of `campaign --resume` and `merge`.
// Contract: InputError for a log without a header or with a malformed complete line; otherwise
// every accepted run line has the structure the statistics rely on (checked again here by
// reading it as the statistics do), and the accepted bytes end at a line boundary.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/report/run_log.hpp"
#include "l1andi/design/json_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace l1andi;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const report::RunLog log = report::parse_run_log(text, "runs.jsonl");
    fuzz::check(log.good_bytes <= text.size(), "accepted bytes within the file");
    fuzz::check(log.good_bytes > 0 && text[log.good_bytes - 1] == '\n',
                "accepted bytes end with a newline");
    fuzz::check(log.runs.size() == log.run_index.size(), "one index per run line");
    for (const std::string& line : log.runs) {
      // What summarise() does with each line; must not throw after the reader accepted it.
      const nlohmann::json j = nlohmann::json::parse(line);
      (void)j.at("run").get<long>();
      for (const nlohmann::json& r : j.at("results")) {
        (void)r.at("controller").get<std::string>();
        (void)r.at("status").get<std::string>();
        if (r.contains("requirements")) {
          for (const auto& [id, v] : r.at("requirements").items()) (void)v.get<bool>();
        }
      }
      // The typed record the summary reads, and its line again: must not throw either.
      (void)report::run_record_json(report::run_record_from_json(j)).dump();
    }
  } catch (const design::InputError&) {
  }
  return 0;
}
