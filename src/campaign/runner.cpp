#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>

#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/campaign/run_log.hpp"
#include "l1andi/campaign/statistics.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/folder_lock.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/core/sha256.hpp"
#include "l1andi/core/version.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"
#include "l1andi/report/json_results.hpp"
#include "l1andi/report/simulation_results.hpp"

namespace l1andi::campaign {
namespace {

namespace fs = std::filesystem;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> value_of(const Case& k, Parameter p) {
  return k.value[static_cast<std::size_t>(p)];
}

bool applies(const Requirement& r, control::ControllerKind k) {
  return r.controllers.empty() ||
         std::find(r.controllers.begin(), r.controllers.end(), k) != r.controllers.end();
}

// The metric's value in a run's metrics object (NaN when absent or null).
double metric_value(const nlohmann::json& metrics, const std::string& pointer) {
  const nlohmann::json::json_pointer ptr(pointer);
  if (!metrics.contains(ptr)) return kNaN;
  const nlohmann::json& v = metrics.at(ptr);
  return v.is_number() ? v.get<double>() : kNaN;
}

// A run passes a requirement when it stayed in the envelope and out of a sustained
// oscillation, the metric is defined and within the limit. Diverged, unstable and untrimmed runs
// fail every requirement (conservative).
bool passes(const Requirement& r, const std::string& status, double value) {
  if (status == "diverged" || status == "unstable" || status == "trim_failed" ||
      !std::isfinite(value)) {
    return false;
  }
  return r.at_most ? value <= r.limit : value >= r.limit;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Leaves (numbers and nulls) of a metrics object with their JSON pointers, in key order.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, double>>& out) {
  for (const auto& [key, v] : j.items()) {
    const std::string p = prefix + "/" + design::escape_pointer_token(key);
    if (v.is_object()) {
      flatten(v, p, out);
    } else if (v.is_number()) {
      out.emplace_back(p, v.get<double>());
    } else if (v.is_null()) {
      out.emplace_back(p, kNaN);
    }
  }
}

}  // namespace

std::vector<control::ControllerKind> campaign_controllers(const design::Design& d,
                                                          const CampaignSpec& c) {
  if (!c.controllers.empty()) return c.controllers;
  return design::find_scenario(d, c.scenario).controllers;
}

CaseSetup apply_case(const design::Design& d, const CampaignSpec& c, const Case& k) {
  CaseSetup cs{d, design::find_scenario(d, c.scenario)};
  design::Design& dd = cs.design;
  sim::SimConfig& sc = cs.scenario.config;
  sc.reference_system = sc.reference_system && c.reference_system;
  if (auto v = value_of(k, Parameter::mass_kg)) dd.mass_kg = *v;
  if (auto v = value_of(k, Parameter::inertia_scale)) {
    const auto model = design::make_airframe(dd);
    dd.inertia_cg_kg_m2 = Mat3(*v * design::mass_properties(dd, *model).J_cg);
  }
  const Parameter offsets[] = {Parameter::cg_offset_x_m, Parameter::cg_offset_y_m,
                               Parameter::cg_offset_z_m};
  const Parameter shifts[] = {Parameter::cg_shift_x_m, Parameter::cg_shift_y_m,
                              Parameter::cg_shift_z_m};
  for (int a = 0; a < 3; ++a) {
    if (auto v = value_of(k, offsets[a])) dd.cg.offset_m(a) = *v;
    if (auto v = value_of(k, shifts[a])) sc.cg_after_m(a) = *v;
  }
  if (auto v = value_of(k, Parameter::shift_time_s)) {
    // Metrics taken after the shift follow it (when the scenario took them from its shift time).
    if (cs.scenario.metrics_event_s == sc.shift_time_s) cs.scenario.metrics_event_s = *v;
    sc.shift_time_s = *v;
  }
  if (auto v = value_of(k, Parameter::shift_ramp_s)) sc.shift_ramp_s = std::max(0.0, *v);
  if (auto v = value_of(k, Parameter::actuator_bandwidth_rad_s)) {
    for (const char* name : {"aileron", "elevator", "rudder"}) {
      dd.actuator_channels[name].bandwidth_rad_s = *v;
    }
  }
  if (auto v = value_of(k, Parameter::input_delay_s)) sc.input_delay_s = std::max(0.0, *v);
  if (auto v = value_of(k, Parameter::rate_noise_sd_deg_s)) {
    sc.rate_noise_sd_rad_s = std::max(0.0, *v) * kDegToRad;
  }
  if (auto v = value_of(k, Parameter::angle_noise_sd_deg)) {
    sc.angle_noise_sd_rad = std::max(0.0, *v) * kDegToRad;
  }
  if (auto v = value_of(k, Parameter::command_scale)) {
    for (sim::CommandSegment& seg : sc.commands) seg.amplitude *= *v;
  }
  return cs;
}

nlohmann::json fly_run(const design::Design& d, const CampaignSpec& c, long run,
                       const RunObserver& observe) {
  const Case k = draw_case(c.dispersions, c.seed, run);
  nlohmann::json line = {{"run", run}};
  nlohmann::json drawn = nlohmann::json::object();
  for (int p = 0; p < kParameters; ++p) {
    if (k.value[static_cast<std::size_t>(p)]) {
      drawn[parameter_name(static_cast<Parameter>(p))] = *k.value[static_cast<std::size_t>(p)];
    }
  }
  line["case"] = drawn;
  CaseSetup cs = apply_case(d, c, k);
  const std::uint64_t seed = c.seed;
  // Noise channel c (0 … 7) of controller sample k is value c mod 4 of the ziggurat quad at
  // counter 2k + c/4, a pure function of (seed, run, k, c). The lambda keeps the last quad, so
  // the simulator's channel-by-channel calls compute each quad once (the rate loop's three rate
  // channels take one quad per sample).
  struct QuadCache {
    std::uint32_t index = 0;
    bool valid = false;
    std::array<double, 4> z{};
  };
  cs.scenario.config.standard_normal = [seed, run, cache = QuadCache{}](long sample,
                                                                        int channel) mutable {
    const auto index = static_cast<std::uint32_t>(sample * 2 + channel / 4);
    if (!cache.valid || cache.index != index) {
      cache.z = normal_quad_at(seed, static_cast<std::uint64_t>(run),
                               static_cast<std::uint32_t>(Purpose::sensor_noise), index);
      cache.index = index;
      cache.valid = true;
    }
    return cache.z[static_cast<std::size_t>(channel % 4)];
  };
  const std::vector<control::ControllerKind> kinds = campaign_controllers(d, c);
  nlohmann::json results = nlohmann::json::array();
  app::PreparedDesign p;
  try {
    p = app::prepare(cs.design);
  } catch (const design::InputError& e) {
    line["trim"] = "failed";
    for (control::ControllerKind kind : kinds) {
      results.push_back({{"controller", control::to_string(kind)},
                         {"status", "trim_failed"},
                         {"reason", e.message()}});
    }
    line["results"] = results;
    return line;
  }
  line["trim"] = airframe::to_string(p.trim.status);
  // The controller keeps the design's nominal mass and inertia (Δr = 0), not the case's.
  p.nominal = design::mass_properties(d, *p.model);
  p.nominal.cg_offset_m.setZero();
  for (control::ControllerKind kind : kinds) {
    const app::ScenarioRun r = app::run_scenario(cs.design, p, cs.scenario, kind, {}, false);
    if (observe) observe(kind, r.result);
    nlohmann::json metrics = report::scenario_run_json(r).at("metrics");
    metrics["prediction_error_over_bound35"] =
        r.bound35_deg_s ? number(r.metrics.max_prediction_error_deg_s / *r.bound35_deg_s)
                        : nlohmann::json();
    const std::string status = sim::to_string(r.result.status);
    nlohmann::json verdicts = nlohmann::json::object();
    for (const Requirement& q : c.requirements) {
      if (applies(q, kind)) verdicts[q.id] = passes(q, status, metric_value(metrics, q.metric));
    }
    results.push_back({{"controller", control::to_string(kind)},
                       {"status", status},
                       {"reason", r.result.reason},
                       {"metrics", metrics},
                       {"requirements", verdicts}});
  }
  line["results"] = results;
  return line;
}

std::string gains_sha256(const control::RateControllerParams& p) {
  const auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::string text = "K_D=" + num(p.K_D) + " Gamma=" + num(p.Gamma) + " Q=";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) text += (i > 0 || j > 0 ? "," : "") + num(p.Q(i, j));
  }
  text += " omega_rad_s=";
  for (int i = 0; i < 3; ++i) text += (i > 0 ? "," : "") + num(p.omega_rad_s(i));
  return sha256_hex(text);
}

nlohmann::json campaign_header(const design::Design& d, const CampaignSpec& c,
                               const CampaignIdentity& id) {
  nlohmann::json kinds = nlohmann::json::array();
  for (control::ControllerKind k : campaign_controllers(d, c)) kinds.push_back(to_string(k));
  nlohmann::json overrides = nlohmann::json::array();
  for (const design::Override& o : id.overrides) {
    overrides.push_back({{"pointer", o.pointer}, {"value", o.value}});
  }
  return {{"log_format", kLogFormat},
          {"tool", std::string("l1andi ") + kVersion},
          {"design_sha256", sha256_hex(d.resolved_json)},
          {"gains", {{"source", id.gains_source}, {"hash", gains_sha256(d.rate_controller)}}},
          {"overrides", overrides},
          {"seed", c.seed},
          {"runs", c.runs},
          {"scenario", c.scenario},
          {"controllers", kinds},
          {"reference_system", c.reference_system},
          {"sensor_noise", kSensorNoiseGenerator}};
}

nlohmann::json dispersion_table(const design::Design& d, const CampaignSpec& c) {
  const design::ScenarioSpec& s = design::find_scenario(d, c.scenario);
  const auto model = design::make_airframe(d);
  const airframe::ActuatorSet act = design::actuator_set(d, model->engines());
  const double nominal[kParameters] = {s.config.cg_after_m(0),
                                       s.config.cg_after_m(1),
                                       s.config.cg_after_m(2),
                                       d.cg.offset_m(0),
                                       d.cg.offset_m(1),
                                       d.cg.offset_m(2),
                                       s.config.shift_time_s < 1e29 ? s.config.shift_time_s : kNaN,
                                       s.config.shift_ramp_s,
                                       d.mass_kg,
                                       1.0,
                                       act.channels.at(0).bandwidth_rad_s,
                                       s.config.input_delay_s,
                                       s.config.rate_noise_sd_rad_s / kDegToRad,
                                       s.config.angle_noise_sd_rad / kDegToRad,
                                       1.0};
  nlohmann::json table = nlohmann::json::array();
  for (int k = 0; k < kParameters; ++k) {
    const auto& dist = c.dispersions.of[static_cast<std::size_t>(k)];
    table.push_back({{"parameter", parameter_name(static_cast<Parameter>(k))},
                     {"unit", parameter_unit(static_cast<Parameter>(k))},
                     {"nominal", number(nominal[k])},
                     {"distribution", dist ? dist->describe() : std::string("nominal")},
                     {"source", dist ? dist->source : std::string("the design")}});
  }
  return table;
}

namespace {

std::string errno_text(int e) { return std::strerror(e); }

// A JSON value for a message: its text, cut at 160 characters.
std::string shown(const nlohmann::json& v) {
  const std::string t = v.dump();
  return t.size() <= 160 ? t : t.substr(0, 157) + "...";
}

// "K/N" with 0 <= K < N (decimal digits only).
bool parse_shard_text(const std::string& s, int& k, int& n) {
  const std::size_t slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == s.size() || slash > 9 ||
      s.size() - slash - 1 > 9) {
    return false;
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i != slash && (s[i] < '0' || s[i] > '9')) return false;
  }
  k = std::stoi(s.substr(0, slash));
  n = std::stoi(s.substr(slash + 1));
  return n >= 1 && k < n;
}

// A header of another log format (older programs wrote none) is refused, saying so.
void check_log_format(const nlohmann::json& h, const std::string& path) {
  if (h.is_object() && h.contains("log_format") && h.at("log_format") == kLogFormat) return;
  const std::string tool = h.is_object() && h.contains("tool") ? shown(h.at("tool")) : "l1andi";
  const std::string format = h.is_object() && h.contains("log_format")
                                 ? "log_format " + shown(h.at("log_format"))
                                 : "a header without log_format";
  throw design::InputError(
      path, "/header/log_format",
      "the log was written by " + tool + " in another format (" + format + "; this program " +
          "writes log_format " + std::to_string(kLogFormat) +
          ", whose header identifies the design by SHA-256 and states the flown gains): its "
          "runs cannot be continued or merged; fly the campaign into a new folder");
}

// Compares a log's header with the expected one: an InputError naming the log, /header/FIELD of
// the first field that differs, and every field that differs with both values (an older log
// format is said so first). `mine` names the expected side ("this campaign").
void check_header(const nlohmann::json& logged, const nlohmann::json& expected,
                  const std::string& path, const std::string& mine) {
  check_log_format(logged, path);
  std::string first, what;
  const auto differs = [&](const std::string& key, const std::string& text) {
    if (first.empty()) first = key;
    what += (what.empty() ? "" : "; ") + key + ": " + text;
  };
  for (const auto& [key, v] : expected.items()) {
    if (!logged.contains(key)) {
      differs(key, "not in the log, " + mine + " has " + shown(v));
    } else if (logged.at(key) != v) {
      std::string text = "the log has " + shown(logged.at(key)) + ", " + mine + " has " + shown(v);
      if (key == "gains" && logged.at(key).is_object() &&
          logged.at(key).value("source", "") != v.value("source", "")) {
        text += " (`run` flies the tuned gains, `campaign` and `merge` the design's)";
      }
      differs(key, text);
    }
  }
  for (const auto& [key, v] : logged.items()) {
    if (!expected.contains(key)) differs(key, "the log has " + shown(v) + ", " + mine + " none");
  }
  if (!first.empty()) {
    throw design::InputError(path, "/header/" + design::escape_pointer_token(first),
                             "the log is of another campaign: " + what);
  }
}

// The summary's spill location: $TMPDIR when set, else the output folder.
struct SpillLocation {
  std::string dir, label;  // label: the folder for messages, "(TMPDIR)" added when from there
};
SpillLocation spill_location(const std::string& out_dir) {
  const char* t = std::getenv("TMPDIR");
  if (t != nullptr && *t != '\0') return {t, std::string(t) + " (TMPDIR)"};
  const std::string dir = out_dir.empty() ? "." : out_dir;
  return {dir, dir};
}

// An anonymous read-write file in the folder (O_TMPFILE; else mkstemp and unlink at once).
int open_spill_file(const SpillLocation& where) {
  int fd = ::open(where.dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
  int e = errno;
  if (e == EOPNOTSUPP || e == EISDIR || e == EINVAL) {  // no O_TMPFILE on this file system
    std::string name = (fs::path(where.dir) / ".l1andi-spill.XXXXXX").string();
    fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd >= 0) {
      ::unlink(name.c_str());
      return fd;
    }
    e = errno;
  }
  throw Error("output", where.label + ": cannot create the summary's spill file: " + errno_text(e));
}

// Writes all of `n` bytes (EINTR and short writes retried); false with errno set on failure.
bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// The metric values of a summary, spilled to an anonymous file (gone when closed) in the spill
// location as (series, value) records, so that the statistics can replay them in the passes
// they need while the memory stays independent of the number of runs.
class ScratchRecords {
 public:
  explicit ScratchRecords(const std::string& out_dir)
      : where_(spill_location(out_dir)), fd_(open_spill_file(where_)) {}
  ~ScratchRecords() { ::close(fd_); }
  ScratchRecords(const ScratchRecords&) = delete;
  ScratchRecords& operator=(const ScratchRecords&) = delete;

  void add(std::uint32_t series, double value) {
    buffer_.push_back({series, value});
    if (buffer_.size() == kChunk) flush();
  }
  /// Calls f(series, value) for every record, in the order they were added.
  template <class F>
  void replay(F&& f) {
    flush();
    if (::lseek(fd_, 0, SEEK_SET) != 0) fail("cannot rewind");
    std::vector<Record> chunk(kChunk);
    for (;;) {
      const ssize_t got = ::read(fd_, chunk.data(), kChunk * sizeof(Record));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) fail("cannot read back");
      if (got == 0) break;
      if (got % static_cast<ssize_t>(sizeof(Record)) != 0) {
        errno = EIO;
        fail("cannot read back");
      }
      const std::size_t records = static_cast<std::size_t>(got) / sizeof(Record);
      for (std::size_t i = 0; i < records; ++i) f(chunk[i].series, chunk[i].value);
    }
  }

 private:
  struct Record {
    std::uint32_t series;
    double value;
  };
  static constexpr std::size_t kChunk = 4096;
  [[noreturn]] void fail(const char* what) const {
    const int e = errno;
    throw Error("output", where_.label + ": " + what +
                              " the summary's spill file: " + errno_text(e) +
                              " (the campaign log is complete: once the cause is fixed, the same "
                              "command with --resume, or merge again, writes the summary)");
  }
  void flush() {
    if (buffer_.empty()) return;
    if (::lseek(fd_, 0, SEEK_END) < 0 ||
        !write_all(fd_, reinterpret_cast<const char*>(buffer_.data()),
                   buffer_.size() * sizeof(Record))) {
      fail("cannot write");
    }
    buffer_.clear();
  }
  SpillLocation where_;
  int fd_;
  std::vector<Record> buffer_;
};

// runs.jsonl opened for appending, every write checked: the first failure throws
// Error("output", …) naming the file, the run and strerror (the complete lines before it stay;
// a partly written line is a torn last line, which --resume drops).
class AppendFile {
 public:
  explicit AppendFile(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) {
      const int e = errno;
      throw Error("output",
                  path_ + ": cannot open the campaign log for appending: " + errno_text(e));
    }
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(const std::string& text, long run) {
    if (!write_all(fd_, text.data(), text.size())) {
      const int e = errno;
      throw Error("output", path_ + ": cannot append run " + std::to_string(run) + ": " +
                                errno_text(e) + kResumeHint);
    }
  }
  void close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      const int e = errno;
      throw Error("output",
                  path_ + ": closing the campaign log failed: " + errno_text(e) + kResumeHint);
    }
  }

 private:
  static constexpr const char* kResumeHint =
      " (the runs before it are in the log: once the cause is fixed, the same command with "
      "--resume continues the campaign)";
  std::string path_;
  int fd_ = -1;
};

// The `limit` worst (badness, run) pairs seen so far: larger badness first, then the lower run
// index (the order of a stable sort by badness over runs in increasing order).
class WorstRuns {
 public:
  explicit WorstRuns(std::size_t limit) : limit_(limit) {}
  void add(double badness, long run) {
    const auto worse = [](const std::pair<double, long>& a, const std::pair<double, long>& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    };
    const std::pair<double, long> e{badness, run};
    const auto at = std::upper_bound(list_.begin(), list_.end(), e, worse);
    if (static_cast<std::size_t>(at - list_.begin()) >= limit_) return;
    list_.insert(at, e);
    if (list_.size() > limit_) list_.pop_back();
  }
  const std::vector<std::pair<double, long>>& list() const { return list_; }

 private:
  std::size_t limit_;
  std::vector<std::pair<double, long>> list_;
};

}  // namespace

nlohmann::json summarise(const std::string& runs_jsonl, const design::Design& d,
                         const CampaignSpec& c) {
  // One streaming pass over the log (one line in memory at a time) counts statuses and
  // requirement passes, keeps the worst runs, and spills the metric values; the statistics then
  // replay the spilled values. Memory: O(metrics × controllers + worst runs), not O(runs).
  const std::vector<control::ControllerKind> kinds = campaign_controllers(d, c);
  struct PerController {
    std::map<std::string, long> status;
    std::vector<std::string> order;               // metric paths in first-seen order
    std::map<std::string, std::uint32_t> series;  // path → series index of the statistics
  };
  std::map<std::string, PerController> per;
  struct ReqAcc {
    long runs = 0, passes = 0;
    WorstRuns worst;
  };
  std::map<std::pair<std::string, std::string>, ReqAcc> reqs;  // (id, controller)
  RunLogReader log = RunLogReader::open_file(runs_jsonl);
  ScratchRecords records(fs::path(runs_jsonl).parent_path().string());
  std::uint32_t series_count = 0;
  long previous = -1, count = 0;
  nlohmann::json j;
  std::string line;
  while (log.next(j, line)) {
    const long run = j.at("run").get<long>();
    if (run <= previous) {
      throw design::InputError(runs_jsonl, "",
                               "runs are not in increasing order at run " + std::to_string(run));
    }
    previous = run;
    ++count;
    for (const nlohmann::json& r : j.at("results")) {
      const std::string ctl = r.at("controller").get<std::string>();
      const std::string status = r.at("status").get<std::string>();
      PerController& pc = per[ctl];
      ++pc.status[status];
      std::vector<std::pair<std::string, double>> leaves;
      if (r.contains("metrics")) flatten(r.at("metrics"), "", leaves);
      for (const auto& [path, v] : leaves) {
        auto [it, inserted] = pc.series.try_emplace(path, series_count);
        if (inserted) {
          pc.order.push_back(path);
          ++series_count;
        }
        records.add(it->second, v);
      }
      for (const Requirement& q : c.requirements) {
        if (!applies(q, control::controller_kind(ctl))) continue;
        ReqAcc& acc =
            reqs.try_emplace(
                    {q.id, ctl},
                    ReqAcc{0, 0, WorstRuns(static_cast<std::size_t>(std::max(0, c.worst_runs)))})
                .first->second;
        ++acc.runs;
        const bool ok = r.contains("requirements") && r.at("requirements").value(q.id, false);
        if (ok) ++acc.passes;
        const double v = r.contains("metrics") ? metric_value(r.at("metrics"), q.metric) : kNaN;
        // Badness: failures to fly first, then the metric's distance past the limit's side.
        const double bad = (status == "diverged" || status == "unstable" ||
                            status == "trim_failed" || !std::isfinite(v))
                               ? std::numeric_limits<double>::infinity()
                               : (q.at_most ? v : -v);
        acc.worst.add(bad, run);
      }
    }
  }
  StatisticsPasses stats(series_count);
  do {
    records.replay([&](std::uint32_t series, double v) { stats.add(series, v); });
  } while (stats.next_pass());

  nlohmann::json per_controller = nlohmann::json::object();
  for (control::ControllerKind k : kinds) {
    const std::string ctl = to_string(k);
    PerController& pc = per[ctl];
    nlohmann::json status = nlohmann::json::object();
    for (const char* s : {"ok", "saturated", "unstable", "diverged", "trim_failed"}) {
      status[s] = pc.status.count(s) ? pc.status.at(s) : 0;
    }
    nlohmann::json metrics = nlohmann::json::object();
    for (const std::string& path : pc.order) {
      const SampleStatistics st = stats.result(pc.series.at(path));
      metrics[path] = {{"count", st.count},
                       {"undefined", st.undefined},
                       {"mean", number(st.mean)},
                       {"sd", number(st.sd)},
                       {"min", number(st.min)},
                       {"max", number(st.max)},
                       {"p50", number(st.p50)},
                       {"p95", number(st.p95)},
                       {"p99", number(st.p99)},
                       {"p95_upper_bound_95", number(st.p95_upper_bound)},
                       {"p99_upper_bound_95", number(st.p99_upper_bound)}};
    }
    per_controller[ctl] = {{"status_counts", status}, {"metrics", metrics}};
  }

  nlohmann::json requirements = nlohmann::json::array();
  for (const Requirement& q : c.requirements) {
    for (control::ControllerKind k : kinds) {
      if (!applies(q, k)) continue;
      const auto found = reqs.find({q.id, to_string(k)});
      const long runs = found == reqs.end() ? 0 : found->second.runs;
      const long passes = found == reqs.end() ? 0 : found->second.passes;
      const RequirementVerdict v = requirement_verdict(runs, passes, q.probability, q.confidence);
      nlohmann::json worst = nlohmann::json::array();
      if (found != reqs.end()) {
        for (const auto& [b, run] : found->second.worst.list()) {
          worst.push_back(
              {{"run", run},
               {"value", std::isinf(b) ? nlohmann::json() : number(q.at_most ? b : -b)}});
        }
      }
      requirements.push_back({{"id", q.id},
                              {"text", q.text},
                              {"controller", to_string(k)},
                              {"metric", q.metric},
                              {q.at_most ? "max" : "min", q.limit},
                              {"runs", v.runs},
                              {"pass_count", v.passes},
                              {"point_estimate", number(v.point_estimate)},
                              {"lower_bound", number(v.lower_bound)},
                              {"upper_bound", number(v.upper_bound)},
                              {"probability", q.probability},
                              {"confidence", q.confidence},
                              {"success_run_n", v.success_run_n},
                              {"verdict", v.verdict},
                              {"worst_runs", worst}});
    }
  }
  // The log's identity (checked against the campaign by resume and merge) and its share of the
  // campaign: one shard's log, or fewer runs than the campaign has, is partial.
  const nlohmann::json& h = log.header();
  const auto logged = [&](const char* key) {
    return h.is_object() && h.contains(key) ? h.at(key) : nlohmann::json();
  };
  const nlohmann::json shard = logged("shard");
  int shard_index = 0, shard_count = 1;
  const bool one_shard = shard.is_string() &&
                         parse_shard_text(shard.get<std::string>(), shard_index, shard_count) &&
                         shard_count > 1;
  nlohmann::json summary = {{"runs", count},
                            {"campaign_runs", c.runs},
                            {"partial", one_shard || count < c.runs},
                            {"seed", c.seed},
                            {"scenario", c.scenario},
                            {"design_sha256", logged("design_sha256")},
                            {"gains", logged("gains")},
                            {"dispersions", dispersion_table(d, c)},
                            {"per_controller", per_controller},
                            {"requirements", requirements}};
  if (one_shard) summary["shard"] = shard;
  return summary;
}

std::string spill_directory(const std::string& out_dir) { return spill_location(out_dir).dir; }

void check_spill_location(const std::string& out_dir) {
  const SpillLocation where = spill_location(out_dir);
  const int fd = open_spill_file(where);
  // Bytes written: a full file system has no block for them, so it fails here, not after the
  // runs.
  const std::vector<char> block(512, '\0');
  const bool written = write_all(fd, block.data(), block.size());
  const int e = errno;
  ::close(fd);
  if (!written) {
    throw Error("output",
                where.label + ": cannot write the summary's spill file: " + errno_text(e));
  }
}

LoggedCampaign read_logged_campaign(const std::string& runs_jsonl) {
  const RunLogReader log = RunLogReader::open_file(runs_jsonl);
  const nlohmann::json& h = log.header();
  check_log_format(h, runs_jsonl);
  const auto bad = [&](const std::string& key, const std::string& what) {
    throw design::InputError(runs_jsonl, "/header/" + key, what);
  };
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!h.contains(key)) bad(key, "missing from the log's header");
    return h.at(key);
  };
  LoggedCampaign out;
  if (!field("runs").is_number_integer() || h.at("runs").get<long>() < 1) {
    bad("runs", "expected the number of runs, an integer >= 1");
  }
  out.runs = h.at("runs").get<long>();
  if (!field("seed").is_number_unsigned()) bad("seed", "expected the seed, an integer >= 0");
  out.seed = h.at("seed").get<std::uint64_t>();
  if (!field("controllers").is_array()) bad("controllers", "expected an array of names");
  for (const nlohmann::json& k : h.at("controllers")) {
    try {
      out.controllers.push_back(
          control::controller_kind(k.is_string() ? k.get<std::string>() : k.dump()));
    } catch (const Error& e) {
      bad("controllers", e.what());
    }
  }
  const nlohmann::json& gains = field("gains");
  if (!gains.is_object() || !gains.contains("source") ||
      (gains.at("source") != "design" && gains.at("source") != "tuned")) {
    bad("gains", "expected {\"source\": \"design\" or \"tuned\", \"hash\": …}");
  }
  out.identity.gains_source = gains.at("source").get<std::string>();
  if (!field("overrides").is_array()) bad("overrides", "expected an array of overrides");
  for (const nlohmann::json& o : h.at("overrides")) {
    if (!o.is_object() || !o.contains("pointer") || !o.at("pointer").is_string() ||
        !o.contains("value")) {
      bad("overrides", "expected {\"pointer\": \"/json/pointer\", \"value\": …} entries");
    }
    out.identity.overrides.push_back({o.at("pointer").get<std::string>(), o.at("value")});
  }
  const nlohmann::json& shard = field("shard");
  if (shard == "merged") {
    bad("shard", "a merged log, not a shard: merge the shard folders it was made from");
  }
  if (!shard.is_string() ||
      !parse_shard_text(shard.get<std::string>(), out.shard_index, out.shard_count)) {
    bad("shard", "expected K/N with 0 <= K < N, got " + shown(shard));
  }
  return out;
}

nlohmann::json run_campaign(const design::Design& d, const CampaignSpec& c,
                            const CampaignOptions& o) {
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw design::InputError("--shard", "", "expected K/N with 0 <= K < N");
  }
  const FolderLock folder_lock(o.out_dir);  // creates the folder; one process per folder
  check_spill_location(o.out_dir);          // before the work, not after it
  check_output_file((fs::path(o.out_dir) / "summary.json").string());  // e.g. not a folder
  const std::string path = (fs::path(o.out_dir) / "runs.jsonl").string();
  nlohmann::json header = campaign_header(d, c, o.identity);
  header["shard"] = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  // This shard's runs: shard_index, shard_index + shard_count, … below c.runs (no list kept).
  const std::size_t shard_runs =
      c.runs > o.shard_index
          ? static_cast<std::size_t>((c.runs - 1 - o.shard_index) / o.shard_count + 1)
          : 0;
  const auto shard_run = [&](std::size_t k) {
    return o.shard_index + static_cast<long>(k) * o.shard_count;
  };

  std::size_t done = 0;
  if (fs::exists(path)) {
    if (!o.resume) {
      throw design::InputError(path, "", "a campaign log exists: use --resume, or another -o");
    }
    std::uintmax_t good_bytes = 0;
    {
      RunLogReader log = RunLogReader::open_file(path);
      check_header(log.header(), header, path, "this campaign");
      nlohmann::json j;
      std::string text;
      while (log.next(j, text)) {
        const long run = j.at("run").get<long>();
        if (done >= shard_runs || run != shard_run(done)) {
          throw design::InputError(path, "", "unexpected run " + std::to_string(run));
        }
        ++done;
      }
      good_bytes = log.good_bytes();
    }
    std::error_code ec;
    fs::resize_file(path, good_bytes, ec);  // drop a torn last line
    if (ec) {
      throw Error("output", path + ": cannot drop the torn last line (truncate): " + ec.message());
    }
  } else {
    // The header line is written atomically (temporary file, then rename): a kill at any point
    // leaves either no log or one with a complete header, which --resume continues.
    report::write_file_atomically(path, nlohmann::json{{"header", header}}.dump() + "\n");
  }
  AppendFile out(path);

  // Workers fly runs in any order; this thread writes them in run order.
  // Run todo(i) = shard_run(done + i); a worker waits while it is more than `window` runs
  // ahead of the writer, so at most `window` finished lines are held (memory flat in N).
  const std::size_t todo = shard_runs - done;
  const int threads = std::max(
      1, std::min<int>(
             o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()),
             static_cast<int>(std::max<std::size_t>(todo, 1))));
  const std::size_t window = 64 * static_cast<std::size_t>(threads);
  std::size_t written = 0;  // guarded by mutex
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable ready;
  std::map<std::size_t, std::pair<std::string, bool>> finished;  // line, failed
  std::exception_ptr error;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (std::size_t i; !stop && (i = next++) < todo;) {
        {
          std::unique_lock<std::mutex> lock(mutex);
          ready.wait(lock, [&] { return i < written + window || stop; });
        }
        try {
          const nlohmann::json line = fly_run(d, c, shard_run(done + i));
          bool failed = line.at("trim") == "failed";
          for (const nlohmann::json& r : line.at("results"))
            failed = failed || r.at("status") != "ok";
          std::lock_guard<std::mutex> lock(mutex);
          finished[i] = {line.dump(), failed};
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
          stop = true;
        }
        ready.notify_all();
      }
    });
  }
  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  progress.total = static_cast<long>(shard_runs);
  progress.done = static_cast<long>(done);
  for (std::size_t i = 0; i < todo; ++i) {
    std::pair<std::string, bool> item;
    {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait(lock, [&] { return finished.count(i) > 0 || error; });
      if (error && !finished.count(i)) break;
      item = std::move(finished.at(i));
      finished.erase(i);
      ++written;
    }
    ready.notify_all();  // a worker may wait for the window to move
    try {
      out.append(item.first + "\n", shard_run(done + i));
    } catch (...) {  // the first failed write ends the campaign (no run after a gap)
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      break;
    }
    ++progress.done;
    if (item.second) ++progress.failures;
    progress.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.progress) o.progress(progress);
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
  }
  ready.notify_all();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  out.close();

  const nlohmann::json summary = summarise(path, d, c);
  if (summary.at("runs") != static_cast<long>(shard_runs)) {  // never a verdict over fewer runs
    throw Error("summary", path + ": holds " + summary.at("runs").dump() + " runs, expected " +
                               std::to_string(shard_runs));
  }
  report::write_file_atomically((fs::path(o.out_dir) / "summary.json").string(),
                                summary.dump(2) + "\n");
  return summary;
}

nlohmann::json merge_campaigns(const std::vector<std::string>& dirs, const std::string& out_dir,
                               const design::Design& d, const CampaignSpec& c,
                               const MergeOptions& m) {
  // A k-way merge by run index of the shard logs (each in increasing run order, as the runner
  // writes them), one line per shard in memory: memory independent of the number of runs.
  if (dirs.empty()) throw design::InputError("DIRS", "", "no shard folder given");
  std::error_code ec;
  for (const std::string& dir : dirs) {
    if (fs::exists(out_dir, ec) && fs::equivalent(dir, out_dir, ec)) {
      throw design::InputError("-o", "",
                               out_dir +
                                   " is one of the shard folders: merge into "
                                   "another folder");
    }
  }
  for (const std::string& dir : dirs) {
    refuse_if_locked(dir, "a shard still being written cannot be merged; wait for it to end");
  }
  const FolderLock folder_lock(out_dir);
  check_spill_location(out_dir);
  check_output_file((fs::path(out_dir) / "summary.json").string());
  const nlohmann::json expected = campaign_header(d, c, m.identity);
  struct Shard {
    Shard(std::string p, RunLogReader r) : path(std::move(p)), log(std::move(r)) {}
    std::string path, name;  // name: "K/N"
    RunLogReader log;
    int k = 0, n = 1;
    long expected_runs = 0, seen = 0, next_run = 0;  // next_run: the next run of the shard
    nlohmann::json run;
    std::string text;
    bool has = false;
    long index = -1;
  };
  std::vector<Shard> shards;
  std::map<int, std::string> given;  // shard index → its log
  std::vector<std::string> notes;
  for (const std::string& dir : dirs) {
    const std::string path = (fs::path(dir) / "runs.jsonl").string();
    Shard s(path, RunLogReader::open_file(path));
    s.log.set_bad_line_policy(m.partial ? BadLinePolicy::skip : BadLinePolicy::refuse);
    nlohmann::json h = s.log.header();
    check_log_format(h, path);
    const nlohmann::json shard = h.is_object() && h.contains("shard") ? h.at("shard") : nullptr;
    if (shard == "merged") {
      throw design::InputError(path, "/header/shard",
                               "a merged log, not a shard: merge the shard folders it was made "
                               "from");
    }
    if (!shard.is_string() || !parse_shard_text(shard.get<std::string>(), s.k, s.n)) {
      throw design::InputError(path, "/header/shard",
                               "expected the shard K/N with 0 <= K < N, got " + shown(shard));
    }
    s.name = shard.get<std::string>();
    h.erase("shard");
    check_header(h, expected, path, "the campaign merged");
    if (!shards.empty() && s.n != shards.front().n) {
      throw design::InputError(path, "/header/shard",
                               "shard " + s.name + " is one of " + std::to_string(s.n) +
                                   " shards, " + shards.front().path + " one of " +
                                   std::to_string(shards.front().n));
    }
    if (given.count(s.k)) {
      throw design::InputError(path, "/header/shard",
                               "shard " + s.name + " is given twice (also " + given[s.k] + ")");
    }
    given[s.k] = path;
    s.expected_runs = s.k < c.runs ? (c.runs - 1 - s.k) / s.n + 1 : 0;
    s.next_run = s.k;
    shards.push_back(std::move(s));
  }
  const int n = shards.front().n;
  std::string missing, present;
  for (int k = 0; k < n; ++k) {
    std::string& list = given.count(k) ? present : missing;
    list += (list.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(n);
  }
  if (!missing.empty()) {
    if (!m.partial) {
      throw design::InputError("DIRS", "",
                               "shard " + missing +
                                   " of this campaign missing (the folders "
                                   "given hold shard " +
                                   present +
                                   "): give every shard's folder, or --partial to merge these");
    }
    notes.push_back("shard " + missing + " missing: its runs are left out");
  }

  // Reads the shard's next run; every run must be the shard's next (i = k, k + n, … below the
  // campaign's runs), except that --partial lets runs be missing.
  const auto advance = [&](Shard& s) {
    s.has = s.log.next(s.run, s.text);
    if (!s.has) return;
    const long run = s.run.at("run").get<long>();
    const std::string where =
        "line " + std::to_string(s.log.line_number()) + ": run " + std::to_string(run);
    if (run % n != s.k || run >= c.runs) {
      throw design::InputError(s.path, "/run",
                               where + " is not one of shard " + s.name + "'s runs (i mod " +
                                   std::to_string(n) + " = " + std::to_string(s.k) + ", i < " +
                                   std::to_string(c.runs) + ")");
    }
    if (run < s.next_run) {
      throw design::InputError(s.path, "/run", where + " is out of order or twice");
    }
    if (run > s.next_run && !m.partial) {
      throw design::InputError(s.path, "/run",
                               where + " follows a gap: run " + std::to_string(s.next_run) +
                                   " is missing (merge with --partial to leave it out)");
    }
    s.index = run;
    s.next_run = run + n;
    ++s.seen;
  };
  for (Shard& s : shards) advance(s);
  nlohmann::json header = expected;
  header["shard"] = "merged";
  const std::string path = (fs::path(out_dir) / "runs.jsonl").string();
  report::write_file_atomically(path, [&](std::ostream& out) {
    out << nlohmann::json{{"header", header}}.dump() << "\n";
    for (;;) {
      Shard* next = nullptr;
      for (Shard& s : shards) {
        if (s.has && (next == nullptr || s.index < next->index)) next = &s;
      }
      if (next == nullptr) break;
      out << next->text << "\n";
      advance(*next);
    }
    for (const Shard& s : shards) {
      for (const std::string& line : s.log.dropped()) notes.push_back(s.path + ": " + line);
      if (s.seen == s.expected_runs) continue;
      const std::string counts =
          std::to_string(s.seen) + " of its " + std::to_string(s.expected_runs) + " runs";
      if (!m.partial) {
        throw design::InputError(s.path, "",
                                 "shard " + s.name + " is incomplete: " + counts +
                                     " (the first missing is run " + std::to_string(s.next_run) +
                                     "): finish it with `l1andi campaign … --shard " + s.name +
                                     " --resume` in its folder, or merge with --partial");
      }
      notes.push_back(s.path + ": shard " + s.name + " has " + counts);
    }
  });
  const nlohmann::json summary = summarise(path, d, c);
  report::write_file_atomically((fs::path(out_dir) / "summary.json").string(),
                                summary.dump(2) + "\n");
  if (m.note) {
    for (const std::string& note : notes) m.note(note);
  }
  return summary;
}

}  // namespace l1andi::campaign
