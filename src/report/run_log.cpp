#include "l1andi/report/run_log.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "l1andi/control/rate_controller.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/campaign_json.hpp"

namespace l1andi::report {
namespace {

// A campaign log grows by ~2 KiB per run and controller: 1 GiB holds ~100 000 five-controller
// runs, ten times the largest campaign measured in docs/performance.md (10 000 runs).
constexpr std::uintmax_t kMaxRunLogBytes = std::uintmax_t{1} << 30;

// The checks of one complete run line; `where` = "line N".
void check_run_line(const nlohmann::json& j, const std::string& name, const std::string& where) {
  auto bad = [&](const std::string& pointer, const std::string& what) {
    throw design::InputError(name, pointer, where + ": " + what);
  };
  if (!j.is_object()) bad("", std::string("expected a run object, got ") + j.type_name());
  if (!j.contains("run") || !j.at("run").is_number_integer() || j.at("run").get<long>() < 0) {
    bad("/run", "expected the run index, an integer >= 0");
  }
  if (!j.contains("results") || !j.at("results").is_array()) {
    bad("/results", "expected an array of per-controller results");
  }
  const nlohmann::json& results = j.at("results");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const nlohmann::json& r = results[i];
    const std::string p = "/results/" + std::to_string(i);
    if (!r.is_object()) bad(p, std::string("expected an object, got ") + r.type_name());
    if (!r.contains("controller") || !r.at("controller").is_string()) {
      bad(p + "/controller", "expected a controller name");
    }
    try {
      (void)control::controller_kind(r.at("controller").get<std::string>());
    } catch (const Error& e) {
      bad(p + "/controller", e.what());
    }
    const nlohmann::json* status = r.contains("status") ? &r.at("status") : nullptr;
    if (status == nullptr || !status->is_string() ||
        (*status != "ok" && *status != "saturated" && *status != "unstable" &&
         *status != "diverged" && *status != "trim_failed")) {
      bad(p + "/status", "expected ok, saturated, unstable, diverged or trim_failed");
    }
    if (r.contains("metrics") && !r.at("metrics").is_object()) {
      bad(p + "/metrics", "expected an object of metrics");
    }
    if (r.contains("requirements")) {
      const nlohmann::json& q = r.at("requirements");
      if (!q.is_object()) bad(p + "/requirements", "expected an object of verdicts");
      for (const auto& [id, v] : q.items()) {
        if (!v.is_boolean()) {
          bad(p + "/requirements/" + design::escape_pointer_token(id), "expected true or false");
        }
      }
    }
  }
}

}  // namespace

RunLogReader::RunLogReader(std::unique_ptr<std::istream> in, std::string name)
    : in_(std::move(in)), name_(std::move(name)) {
  std::string line;
  nlohmann::json j;
  if (!read_json_line(line, j)) {
    throw design::InputError(name_, "", "no campaign header (empty or torn file)");
  }
  if (!j.is_object() || !j.contains("header")) {
    throw design::InputError(name_, "", "line 1 is not a campaign header");
  }
  header_ = j.at("header");
}

RunLogReader RunLogReader::open_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw design::InputError(path, "", "is a directory, expected a campaign log");
  }
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) {
    throw design::InputError(path, "",
                             std::string("cannot read the campaign log: ") + std::strerror(errno));
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxRunLogBytes) {
    throw design::InputError(path, "",
                             "campaign log is " + std::to_string(size) +
                                 " bytes, expected at most 1 GiB");
  }
  return RunLogReader(std::move(in), path);
}

RunLogReader RunLogReader::from_text(const std::string& text, const std::string& name) {
  return RunLogReader(std::make_unique<std::istringstream>(text), name);
}

bool RunLogReader::read_json_line(std::string& line, nlohmann::json& j) {
  // The header (line 1) is always read with end_log: a log without one is refused by the caller.
  const BadLinePolicy policy = line_number_ == 0 ? BadLinePolicy::end_log : policy_;
  while (!ended_) {
    if (!std::getline(*in_, line)) {  // the end (after a newline)
      if (in_->bad()) {
        throw design::InputError(name_, "", std::string("cannot read the campaign log: ") +
                                                std::strerror(errno));
      }
      ended_ = true;
      return false;
    }
    ++line_number_;
    const std::string where = "line " + std::to_string(line_number_);
    if (in_->eof()) {  // a torn last line (no newline): an interrupted append
      ended_ = true;
      if (policy == BadLinePolicy::refuse) {
        throw design::InputError(name_, "",
                                 where +
                                     ": torn last line (no newline): the campaign that wrote "
                                     "it was interrupted");
      }
      if (policy == BadLinePolicy::skip) dropped_.push_back(where + ": torn last line, dropped");
      return false;
    }
    try {
      j = design::parse_json_text(line, name_);
    } catch (const design::InputError& e) {
      if (policy == BadLinePolicy::refuse) {
        throw design::InputError(name_, "", where + ": not a JSON line (corrupt): " + e.message());
      }
      if (policy == BadLinePolicy::skip) {
        dropped_.push_back(where + ": not a JSON line (corrupt), skipped");
        continue;
      }
      ended_ = true;  // everything from here is dropped (the policy of --resume)
      return false;
    }
    good_bytes_ += line.size() + 1;
    return true;
  }
  return false;
}

bool RunLogReader::next(nlohmann::json& run, std::string& text) {
  if (!read_json_line(text, run)) return false;
  check_run_line(run, name_, "line " + std::to_string(line_number_));
  return true;
}

bool RunLogReader::next(campaign::RunRecord& run, std::string& text) {
  nlohmann::json j;
  if (!next(j, text)) return false;
  run = run_record_from_json(j);
  return true;
}

RunLog parse_run_log(const std::string& text, const std::string& name) {
  RunLogReader reader = RunLogReader::from_text(text, name);
  RunLog out;
  out.header = reader.header();
  nlohmann::json j;
  std::string line;
  while (reader.next(j, line)) {
    out.runs.push_back(line);
    out.run_index.push_back(j.at("run").get<long>());
  }
  out.good_bytes = reader.good_bytes();
  return out;
}

}  // namespace l1andi::report
