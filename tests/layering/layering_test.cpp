// The layers of docs/architecture.md, read off the include graph: a module may include only the
// modules below it, and only `design` (reading), `report` (writing) and `cli` include nlohmann.
// The few places that still break a rule are listed below by (module, what it includes); the test
// fails on any other violation, and also when a listed one has gone (so the list only shrinks).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Lowest first (docs/architecture.md).
const std::vector<std::string> kOrder = {"core",   "lti",      "airframe", "control", "analysis",
                                         "sim",    "tune",     "campaign", "design",  "app",
                                         "report", "job",      "cli"};
const std::set<std::string> kJsonModules = {"design", "report", "cli"};

// What remains of the main job's use of JSON as its data model: the job assembles its report as
// JSON.
const std::set<std::pair<std::string, std::string>> kKnownViolations = {{"job", "nlohmann"}};

int rank_of(const std::string& m) {
  const auto it = std::find(kOrder.begin(), kOrder.end(), m);
  return it == kOrder.end() ? -1 : static_cast<int>(it - kOrder.begin());
}

// Every (module, included module or "nlohmann") pair that breaks a rule, with one file as witness.
std::map<std::pair<std::string, std::string>, std::string> violations() {
  const fs::path root(L1ANDI_SOURCE_DIR);
  const std::regex project(R"(^\s*#\s*include\s*[<"]l1andi/(\w+)/)");
  const std::regex json(R"(^\s*#\s*include\s*[<"]nlohmann/)");
  std::map<std::pair<std::string, std::string>, std::string> out;
  for (const fs::path& base : {root / "include" / "l1andi", root / "src"}) {
    for (const fs::directory_entry& mod : fs::directory_iterator(base)) {
      if (!mod.is_directory()) continue;
      const std::string m = mod.path().filename().string();
      EXPECT_GE(rank_of(m), 0) << "module '" << m << "' is not in the layer order";
      for (const fs::directory_entry& f : fs::recursive_directory_iterator(mod.path())) {
        if (!f.is_regular_file()) continue;
        std::ifstream in(f.path());
        std::string line;
        std::smatch hit;
        while (std::getline(in, line)) {
          if (std::regex_search(line, hit, project) && rank_of(hit[1]) > rank_of(m)) {
            out.emplace(std::make_pair(m, hit[1].str()), f.path().string());
          }
          if (std::regex_search(line, json) && !kJsonModules.count(m)) {
            out.emplace(std::make_pair(m, std::string("nlohmann")), f.path().string());
          }
        }
      }
    }
  }
  return out;
}

TEST(Layering, NoModuleIncludesAHigherOneAndOnlyDesignReportAndCliIncludeJson) {
  const auto found = violations();
  for (const auto& [pair, file] : found) {
    EXPECT_TRUE(kKnownViolations.count(pair))
        << file << ": module '" << pair.first << "' includes '" << pair.second
        << "', which its layer may not (docs/architecture.md)";
  }
  for (const auto& pair : kKnownViolations) {
    EXPECT_TRUE(found.count(pair)) << "'" << pair.first << "' no longer includes '" << pair.second
                                   << "': remove it from kKnownViolations";
  }
}

}  // namespace
