#include "l1andi/campaign/run_log.hpp"

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "l1andi/control/rate_controller.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"

namespace l1andi::campaign {
namespace {

// A campaign log grows by ~2 KiB per run and controller: 1 GiB holds ~100 000 five-controller
// runs, ten times the largest campaign the README plans for (10 000 runs).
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
        (*status != "ok" && *status != "saturated" && *status != "diverged" &&
         *status != "trim_failed")) {
      bad(p + "/status", "expected ok, saturated, diverged or trim_failed");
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

// One complete line of a log (without its newline), line_number counting from 1. Returns false
// when the line is not JSON (torn or corrupt: the log ends before it); otherwise stores line 1's
// header or checks a run line and hands it to on_run.
bool take_line(const std::string& line, long line_number, const std::string& name,
               nlohmann::json& header, const std::function<void(nlohmann::json&&)>& on_run) {
  nlohmann::json j;
  try {
    j = design::parse_json_text(line, name);
  } catch (const design::InputError&) {
    return false;  // torn or corrupt: everything from here is dropped (the policy of --resume)
  }
  if (line_number == 1) {
    if (!j.is_object() || !j.contains("header")) {
      throw design::InputError(name, "", "line 1 is not a campaign header");
    }
    header = j.at("header");
  } else {
    check_run_line(j, name, "line " + std::to_string(line_number));
    on_run(std::move(j));
  }
  return true;
}

}  // namespace

RunLog parse_run_log(const std::string& text, const std::string& name) {
  RunLog out;
  std::size_t begin = 0;
  long line_number = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // torn last line: no newline
    const std::string line = text.substr(begin, end - begin);
    const bool taken = take_line(line, ++line_number, name, out.header, [&](nlohmann::json&& j) {
      out.runs.push_back(line);
      out.run_index.push_back(j.at("run").get<long>());
    });
    if (!taken) break;
    begin = end + 1;
    out.good_bytes = begin;
  }
  if (line_number == 0 || out.header.is_null()) {
    throw design::InputError(name, "", "no campaign header (empty or torn file)");
  }
  return out;
}

nlohmann::json for_each_run(const std::string& path,
                            const std::function<void(const nlohmann::json& run)>& on_run) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw design::InputError(path, "", "is a directory, expected a campaign log");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw design::InputError(path, "", "cannot read the campaign log");
  nlohmann::json header;
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // torn last line: no newline
    if (!take_line(line, ++line_number, path, header,
                   [&](nlohmann::json&& j) { on_run(j); })) {
      break;
    }
  }
  if (in.bad()) throw design::InputError(path, "", "cannot read the campaign log");
  if (header.is_null()) throw design::InputError(path, "", "no campaign header (empty or torn file)");
  return header;
}

RunLog read_run_log(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw design::InputError(path, "", "is a directory, expected a campaign log");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw design::InputError(path, "", "cannot read the campaign log");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxRunLogBytes) {
    throw design::InputError(path, "",
                             "campaign log is " + std::to_string(size) +
                                 " bytes, expected at most 1 GiB");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw design::InputError(path, "", "cannot read the campaign log");
  return parse_run_log(buffer.str(), path);
}

}  // namespace l1andi::campaign
