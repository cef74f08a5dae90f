// Extreme schema-valid values: every numeric leaf of the design schema (its minimum, maximum and
// exclusive bounds), at each bound, just inside it and beyond it, flown by the program. Every
// outcome is exit 0 or 1 with a JSON document on stdout, or exit 2 with one line on stderr;
// never a signal, never exit 3 (internal error), never a hang.
//
// The leaves come from designs/schema/design.schema.json walked alongside the shipped design
// designs/rcam_cruise.json, so a new key is covered without editing this test: a key present in
// the design, or absent but settable (its parent objects need no other key). Repeated keys (the
// scenarios, commands, requirements, vector components, the actuator channels and dispersions
// that share one definition) form one group, of which one instance is flown, chosen by a hash of
// the group's name (deterministic; a different instance per group). Values per leaf:
//   inclusive bound b:  b, b ± δ inside, b ∓ δ beyond    (δ = 1e-9 max(1, |b|); b = 0: 1e-300)
//   exclusive bound b:  b (beyond), b ± δ inside, b ∓ δ beyond
//   no lower bound: −1e300, no upper bound: 1e300 (and 0 when there is neither)
//   integers: b, b ± 1; without a bound 2^31 and 2^64 (beyond 32- and 64-bit) or −2^63 − 1.
// The command by section: /campaign → `campaign --runs 2`; /tuning → `tune --max-evaluations 10`;
// /scenarios/NAME → `simulate --scenario NAME --controller all` (linearises every loop); the
// design-level sections (airframe, mass, flight condition, CG, actuators, controller) →
// `simulate` of a scenario (by the same hash) and `campaign --runs 1` (a dispersed case, whose
// controller keeps the design's nominal model); others → `trim`. Scenarios are shortened to 1 s
// with every event at t = 0 (as tests/cli/run_cli_test.cpp's short_job), except the value under
// test; a scenario's duration at its bound flies at a 10 ms controller step (an hour in 0.36 M
// steps). The CLI flags --runs and --max-evaluations keep campaigns and tuning short; the design
// values they override are still validated. About 80 groups and 300 cases, 20-40 s on 2 cores
// (ctest runs the groups in parallel); each case has a 60 s limit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/child.hpp"
#include "support/cli.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = L1ANDI_SOURCE_DIR;
const std::string kDesign = (kSource / "designs" / "rcam_cruise.json").string();

json load(const fs::path& p) { return json::parse(testing::slurp(p)); }

std::string escape_token(const std::string& k) {
  std::string out;
  for (char c : k) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

struct Leaf {
  std::string pointer;             ///< the instance, e.g. /scenarios/rate_commands/duration_s
  std::string group;               ///< repeated parts as '*', e.g. /scenarios/*/duration_s
  std::string set_pointer;         ///< what --set writes: the leaf, or its first absent ancestor
  std::vector<std::string> below;  ///< the keys from set_pointer down to the leaf (absent ones)
  /// For each absent object of `below` but the leaf: its required keys with an enum, as
  /// "\"KEY\":VALUE," texts (the enum's first value), so that the object is valid.
  std::vector<std::string> fills;
  bool integer = false;
  std::optional<double> min, max;
  bool exclusive_min = false, exclusive_max = false;
};

class SchemaWalk {
 public:
  explicit SchemaWalk(const json& schema) : schema_(schema) {}

  std::vector<Leaf> leaves(const json& design) {
    out_.clear();
    walk(schema_, &design, "", "", "", {});
    return out_;
  }

 private:
  const json& resolve(const json& n) const {
    const json* p = &n;
    while (p->contains("$ref")) {
      p = &schema_.at(json::json_pointer(p->at("$ref").get<std::string>().substr(1)));
    }
    return *p;
  }

  // doc: the design's value here, or nullptr when absent (then absent_at is the first absent
  // ancestor and below the keys from it down to here).
  void walk(const json& node, const json* doc, const std::string& pointer, const std::string& group,
            const std::string& absent_at, const std::vector<std::string>& below,
            const std::vector<std::string>& fills = {}) {
    const json& n = resolve(node);
    const std::string type = n.contains("type") && n.at("type").is_string() ? n.at("type") : "";
    if (type == "number" || type == "integer") {
      Leaf l;
      l.pointer = pointer;
      l.group = group;
      l.set_pointer = doc != nullptr ? pointer : absent_at;
      l.below = below;
      l.fills = fills;
      l.integer = type == "integer";
      if (n.contains("minimum")) l.min = n.at("minimum").get<double>();
      if (n.contains("exclusiveMinimum")) {
        l.min = n.at("exclusiveMinimum").get<double>();
        l.exclusive_min = true;
      }
      if (n.contains("maximum")) l.max = n.at("maximum").get<double>();
      if (n.contains("exclusiveMaximum")) {
        l.max = n.at("exclusiveMaximum").get<double>();
        l.exclusive_max = true;
      }
      out_.push_back(l);
      return;
    }
    if (n.contains("properties")) {
      const json& props = n.at("properties");
      // An absent object is built with its required keys: possible when each is an enum.
      std::string fill;
      if (doc == nullptr && n.contains("required")) {
        for (const json& k : n.at("required")) {
          const std::string key = k.get<std::string>();
          if (!props.contains(key) || !resolve(props.at(key)).contains("enum")) return;
          fill += json(key).dump() + ":" + resolve(props.at(key)).at("enum").at(0).dump() + ",";
        }
      }
      // Properties that are all one object definition (the actuator channels, the
      // dispersions) are instances of one kind: one group.
      std::set<std::string> refs;
      bool all_refs = props.size() > 1;
      for (const auto& [k, sub] : props.items()) {
        all_refs = all_refs && sub.contains("$ref");
        if (sub.contains("$ref")) refs.insert(sub.at("$ref").get<std::string>());
      }
      const bool shared = all_refs && refs.size() == 1 &&
                          resolve(props.begin().value()).value("type", "") == "object";
      for (const auto& [k, sub] : props.items()) {
        const std::string p = pointer + "/" + escape_token(k);
        const std::string g = group + "/" + (shared ? std::string("*") : escape_token(k));
        if (doc != nullptr && doc->is_object() && doc->contains(k)) {
          walk(sub, &doc->at(k), p, g, "", {});
        } else if (doc != nullptr && !doc->is_object()) {
          continue;
        } else {
          std::vector<std::string> b = below, f = fills;
          b.push_back(k);
          if (doc == nullptr) f.push_back(fill);  // this absent object's required keys
          walk(sub, nullptr, p, g, doc != nullptr ? p : absent_at, b, f);
        }
      }
    }
    if (doc != nullptr && doc->is_object() && n.contains("additionalProperties") &&
        n.at("additionalProperties").is_object()) {
      for (const auto& [k, v] : doc->items()) {
        if (n.contains("properties") && n.at("properties").contains(k)) continue;
        walk(n.at("additionalProperties"), &v, pointer + "/" + escape_token(k), group + "/*", "",
             {});
      }
    }
    if (doc != nullptr && doc->is_array() && n.contains("items") && n.at("items").is_object()) {
      for (std::size_t i = 0; i < doc->size(); ++i) {
        walk(n.at("items"), &doc->at(i), pointer + "/" + std::to_string(i), group + "/*", "", {});
      }
    }
  }

  const json& schema_;
  std::vector<Leaf> out_;
};

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// One leaf per group, by the hash of the group's name.
std::vector<Leaf> sampled_leaves() {
  const json schema = load(kSource / "designs" / "schema" / "design.schema.json");
  const json design = load(kDesign);
  std::map<std::string, std::vector<Leaf>> groups;
  for (const Leaf& l : SchemaWalk(schema).leaves(design)) groups[l.group].push_back(l);
  std::vector<Leaf> out;
  for (auto& [g, ls] : groups) out.push_back(ls[fnv1a(g) % ls.size()]);
  return out;
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The values to fly for a leaf, as JSON texts.
std::vector<std::string> values_of(const Leaf& l) {
  std::vector<std::string> v;
  auto add = [&](const std::string& s) {
    if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
  };
  if (l.integer) {
    auto integer = [](double x) { return std::to_string(static_cast<long long>(x)); };
    if (l.min) {
      const double b = *l.min + (l.exclusive_min ? 1 : 0);
      add(integer(b));
      add(integer(b + 1));
      add(integer(b - 1));
    } else {
      add("-9223372036854775809");  // below any 64-bit integer
    }
    if (l.max) {
      const double b = *l.max - (l.exclusive_max ? 1 : 0);
      add(integer(b));
      add(integer(b - 1));
      add(integer(b + 1));
    } else {
      add("2147483648");            // beyond 32 bits
      add("18446744073709551616");  // beyond 64 bits
    }
    return v;
  }
  auto delta = [](double b) { return b == 0.0 ? 1e-300 : 1e-9 * std::max(1.0, std::abs(b)); };
  if (l.min) {
    add(number_text(*l.min));
    add(number_text(*l.min + delta(*l.min)));
    add(number_text(*l.min - delta(*l.min)));
  } else {
    add("-1e300");
  }
  if (l.max) {
    add(number_text(*l.max));
    add(number_text(*l.max - delta(*l.max)));
    add(number_text(*l.max + delta(*l.max)));
  } else {
    add("1e300");
  }
  if (!l.min && !l.max) add("0");
  return v;
}

// "--set" of the value at the leaf: the value itself, or the objects down to it from its first
// absent ancestor.
std::string set_argument(const Leaf& l, const std::string& value) {
  if (l.below.empty()) return l.set_pointer + "=" + value;
  // below[0] is the absent object at set_pointer, fills[i] the required keys of below[i].
  std::string text = value;
  for (std::size_t i = l.below.size(); i-- > 1;) {
    text = "{" + l.fills[i - 1] + json(l.below[i]).dump() + ":" + text + "}";
  }
  return l.set_pointer + "=" + text;
}

bool under(const std::string& pointer, const std::string& prefix) {
  return pointer == prefix || pointer.rfind(prefix + "/", 0) == 0;
}

// Short scenarios (every event at t = 0, 1 s), except what the leaf sets.
std::vector<std::string> short_settings(const Leaf& l) {
  static const json design = load(kDesign);
  std::vector<std::string> sets;
  auto add = [&](const std::string& pointer, const std::string& value) {
    if (under(pointer, l.set_pointer) || under(l.set_pointer, pointer)) return;
    sets.push_back(pointer + "=" + value);
  };
  for (const auto& [name, s] : design.at("scenarios").items()) {
    const std::string p = "/scenarios/" + name;
    add(p + "/duration_s", "1");
    add(p + "/metrics_event_s", "0");
    if (s.contains("cg_shift")) add(p + "/cg_shift/time_s", "0");
    if (s.contains("commands")) {
      for (std::size_t i = 0; i < s.at("commands").size(); ++i) {
        add(p + "/commands/" + std::to_string(i) + "/start_s", "0");
      }
    }
  }
  add("/campaign/dispersions/shift_time_s", R"({"uniform":{"min":0,"max":1}})");
  // A scenario's duration at its bound: an hour at a 10 ms controller step.
  if (l.group == "/scenarios/*/duration_s") add("/controller/rate/sample_time_s", "0.01");
  return sets;
}

// The commands for a leaf's value (argument lists without the program).
std::vector<std::vector<std::string>> commands_for(const Leaf& l, const std::string& value,
                                                   const fs::path& dir) {
  static const json design = load(kDesign);
  std::vector<std::string> sets;
  for (const std::string& s : short_settings(l)) {
    sets.push_back("--set");
    sets.push_back(s);
  }
  sets.push_back("--set");
  sets.push_back(set_argument(l, value));
  const std::string section = l.pointer.substr(1, l.pointer.find('/', 1) - 1);
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), sets.begin(), sets.end());
    return a;
  };
  std::vector<std::string> scenarios;
  for (const auto& [name, s] : design.at("scenarios").items()) scenarios.push_back(name);
  const std::string campaign_dir = (dir / "campaign").string();
  if (section == "campaign") {
    return {with({"campaign", kDesign, "-o", campaign_dir, "--runs", "2", "--threads", "1"})};
  }
  if (section == "tuning") return {with({"tune", kDesign, "--max-evaluations", "10"})};
  if (section == "scenarios") {
    const std::string name = l.pointer.substr(11, l.pointer.find('/', 11) - 11);
    return {with({"simulate", kDesign, "--scenario", name, "--controller", "all"})};
  }
  static const std::set<std::string> design_level = {"airframe", "mass",      "flight_condition",
                                                     "cg",       "actuators", "controller"};
  if (design_level.count(section)) {
    const std::string& name = scenarios[fnv1a(l.group) % scenarios.size()];
    return {with({"simulate", kDesign, "--scenario", name, "--controller", "all"}),
            with({"campaign", kDesign, "-o", campaign_dir, "--runs", "1", "--threads", "1"})};
  }
  return {with({"trim", kDesign})};
}

struct Outcome {
  bool timed_out = false;
  testing::ChildStatus status;
  std::string out, err;
};

Outcome run_with_limit(const std::vector<std::string>& args, const fs::path& dir) {
  testing::ChildOptions o;
  o.out = (dir / "stdout.txt").string();
  o.err = (dir / "stderr.txt").string();
  const pid_t pid = testing::start_cli(args, o);
  Outcome r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.status.signalled = WIFSIGNALED(status);
  r.status.signal = r.status.signalled ? WTERMSIG(status) : 0;
  r.status.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::slurp(o.out);
  r.err = testing::slurp(o.err);
  return r;
}

std::string command_line(const std::vector<std::string>& args) {
  std::string s = "l1andi";
  for (const std::string& a : args) s += " " + testing::quote(a);
  return s;
}

void PrintTo(const Leaf& l, std::ostream* os) { *os << l.pointer; }

class ExtremeValue : public testing::TempDirTest, public ::testing::WithParamInterface<Leaf> {};

TEST_P(ExtremeValue, EndsWithAnOutcomeOrAMessageNeverACrash) {
  const Leaf& leaf = GetParam();
  for (const std::string& value : values_of(leaf)) {
    for (const std::vector<std::string>& args : commands_for(leaf, value, dir_)) {
      fs::remove_all(dir_ / "campaign");
      const Outcome r = run_with_limit(args, dir_);
      const std::string what = leaf.pointer + " = " + value + ": " + command_line(args);
      ASSERT_FALSE(r.timed_out) << "no end within 60 s: " << what;
      ASSERT_FALSE(r.status.signalled) << "signal " << r.status.signal << ": " << what << "\n"
                                       << r.err;
      const int code = r.status.exit_code;
      EXPECT_TRUE(code == 0 || code == 1 || code == 2) << "exit " << code << ": " << what << "\n"
                                                       << r.err;
      EXPECT_EQ(r.err.find("internal error"), std::string::npos) << what << "\n" << r.err;
      if (code == 2) {
        EXPECT_EQ(r.out, "") << what;
        // One error line; plausibility warnings (an extreme value is often one) may precede it.
        std::size_t errors = 0;
        std::istringstream lines(r.err);
        for (std::string line; std::getline(lines, line);) {
          errors += line.rfind("l1andi: warning: ", 0) == 0 ? 0 : 1;
        }
        EXPECT_EQ(errors, 1u) << what << "\n" << r.err;
      } else if (code == 0 || code == 1) {
        EXPECT_TRUE(json::accept(r.out)) << "stdout is no JSON document: " << what << "\n"
                                         << r.out.substr(0, 400);
      }
    }
  }
}

std::string test_name(const ::testing::TestParamInfo<Leaf>& info) {
  std::string n;
  for (char c : info.param.group) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  n = n.substr(n.find_first_not_of('_'));
  return n.empty() ? "root" : n;
}

INSTANTIATE_TEST_SUITE_P(SchemaLeaves, ExtremeValue, ::testing::ValuesIn(sampled_leaves()),
                         test_name);

// The walk finds the leaves this file promises (so that a broken walk cannot pass vacuously):
// numbers and integers, bounded and not, present and absent in the design, from every section.
TEST(ExtremeValueCoverage, TheSchemaWalkReachesEverySectionAndKindOfLeaf) {
  const std::vector<Leaf> leaves = sampled_leaves();
  std::set<std::string> groups;
  std::size_t cases = 0;
  for (const Leaf& l : leaves) {
    groups.insert(l.group);
    cases += values_of(l).size();
  }
  for (const char* g :
       {"/mass/mass_kg", "/controller/rate/K_D", "/controller/rate/Gamma",
        "/controller/rate/omega_rad_s/*", "/controller/rate/sample_time_s",
        "/flight_condition/altitude_m", "/scenarios/*/duration_s", "/scenarios/*/plant_step_s",
        "/scenarios/*/log_every", "/scenarios/*/commands/*/amplitude",
        "/actuators/channels/*/rate_limit", "/tuning/max_evaluations",
        "/tuning/uncertainty/rate_levels", "/campaign/runs", "/campaign/dispersions/*/normal/sd",
        "/campaign/requirements/*/confidence"}) {
    EXPECT_TRUE(groups.count(g)) << g;
  }
  EXPECT_GE(leaves.size(), 60u);
  std::cout << leaves.size() << " groups of numeric leaves, " << cases << " values\n";
}

}  // namespace
}  // namespace l1andi
