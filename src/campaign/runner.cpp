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
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/campaign/statistics.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/core/sha256.hpp"
#include "l1andi/core/version.hpp"

namespace l1andi::campaign {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string errno_text(int e) { return std::strerror(e); }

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

RunRecord fly_run(const CaseFlyer& flyer, const CampaignSettings& s, long run) {
  const Case k = draw_case(s.spec.dispersions, s.spec.seed, run);
  return make_record(k, flyer.fly(k), s);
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

CampaignHeader campaign_header(const CampaignSettings& s, const std::string& design_sha256,
                               const control::RateControllerParams& gains,
                               const CampaignIdentity& id) {
  CampaignHeader h;
  h.log_format = kLogFormat;
  h.tool = std::string("l1andi ") + kVersion;
  h.design_sha256 = design_sha256;
  h.identity = id;
  h.gains_hash = gains_sha256(gains);
  h.seed = s.spec.seed;
  h.runs = s.spec.runs;
  h.scenario = s.spec.scenario;
  h.controllers = s.spec.controllers;
  h.reference_system = s.spec.reference_system;
  h.sensor_noise = kSensorNoiseGenerator;
  return h;
}

std::vector<DispersionRow> dispersion_table(const CampaignSettings& s) {
  std::vector<DispersionRow> table;
  for (int k = 0; k < kParameters; ++k) {
    const auto& dist = s.spec.dispersions.of[static_cast<std::size_t>(k)];
    table.push_back(
        {parameter_name(static_cast<Parameter>(k)), parameter_unit(static_cast<Parameter>(k)),
         s.nominal[static_cast<std::size_t>(k)], dist ? dist->describe() : std::string("nominal"),
         dist ? dist->source : std::string("the design")});
  }
  return table;
}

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

long shard_run_count(long runs, int shard_index, int shard_count) {
  return runs > shard_index ? (runs - 1 - shard_index) / shard_count + 1 : 0;
}

void run_campaign(const CaseFlyer& flyer, const CampaignSettings& s, const RunnerOptions& o,
                  RunSink& sink) {
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw Error("shard", "expected K/N with 0 <= K < N");
  }
  // This shard's runs: shard_index, shard_index + shard_count, … below runs (no list kept).
  const auto shard_runs =
      static_cast<std::size_t>(shard_run_count(s.spec.runs, o.shard_index, o.shard_count));
  const auto shard_run = [&](std::size_t k) {
    return o.shard_index + static_cast<long>(k) * o.shard_count;
  };
  const auto done = static_cast<std::size_t>(std::max(0L, o.completed));
  if (done > shard_runs) {
    throw Error("shard", "holds " + std::to_string(done) + " runs, the shard has " +
                             std::to_string(shard_runs));
  }

  // Workers fly runs in any order; this thread hands them to the sink in run order.
  // Run todo(i) = shard_run(done + i); a worker waits while it is more than `window` runs
  // ahead of the writer, so at most `window` finished records are held (memory flat in N).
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
  std::map<std::size_t, RunRecord> finished;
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
          RunRecord record = fly_run(flyer, s, shard_run(done + i));
          std::lock_guard<std::mutex> lock(mutex);
          finished[i] = std::move(record);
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
    RunRecord item;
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
      sink.write(item);
    } catch (...) {  // the first failed write ends the campaign (no run after a gap)
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      break;
    }
    ++progress.done;
    if (has_failure(item)) ++progress.failures;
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
  sink.finish();
}

CampaignSummary summarise(RunSource& runs, const CampaignSettings& s, const CampaignHeader& logged,
                          const std::string& spill_dir) {
  // One streaming pass over the records (one in memory at a time) counts statuses and
  // requirement passes, keeps the worst runs, and spills the metric values; the statistics then
  // replay the spilled values. Memory: O(metrics × controllers + worst runs), not O(runs).
  const CampaignSpec& c = s.spec;
  const std::size_t metric_count = sim::metric_fields().size();
  struct PerController {
    std::array<long, 5> status{};
    std::vector<std::int64_t> series;  // metric index → series of the statistics (-1: none)
  };
  std::map<control::ControllerKind, PerController> per;
  struct ReqAcc {
    long runs = 0, passes = 0;
    WorstRuns worst;
  };
  std::map<std::pair<std::string, control::ControllerKind>, ReqAcc> reqs;
  ScratchRecords records(spill_dir);
  std::uint32_t series_count = 0;
  long previous = -1, count = 0;
  RunRecord record;
  while (runs.next(record)) {
    const long run = record.run;
    if (run <= previous) {
      throw Error("summary",
                  runs.name() + ": runs are not in increasing order at run " + std::to_string(run));
    }
    previous = run;
    ++count;
    for (const ControllerResult& r : record.results) {
      PerController& pc = per[r.controller];
      ++pc.status[static_cast<std::size_t>(r.status)];
      if (r.metrics) {
        if (pc.series.empty()) pc.series.assign(metric_count, -1);
        for (std::size_t m = 0; m < metric_count && m < r.metrics->size(); ++m) {
          if (pc.series[m] < 0) pc.series[m] = series_count++;
          records.add(static_cast<std::uint32_t>(pc.series[m]), (*r.metrics)[m]);
        }
      }
      for (const Requirement& q : c.requirements) {
        if (!applies(q, r.controller)) continue;
        ReqAcc& acc =
            reqs.try_emplace(
                    {q.id, r.controller},
                    ReqAcc{0, 0, WorstRuns(static_cast<std::size_t>(std::max(0, c.worst_runs)))})
                .first->second;
        ++acc.runs;
        bool ok = false;
        if (r.requirements) {
          const auto found = r.requirements->find(q.id);
          ok = found != r.requirements->end() && found->second;
        }
        if (ok) ++acc.passes;
        const double v = r.metrics ? metric_value(*r.metrics, q.metric) : kNaN;
        // Badness: failures to fly first, then the metric's distance past the limit's side.
        const double bad = (failed_to_fly(r.status) || !std::isfinite(v))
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

  CampaignSummary out;
  for (control::ControllerKind k : c.controllers) {
    const PerController& pc = per[k];
    ControllerSummary cs;
    cs.controller = k;
    cs.status_counts = pc.status;
    for (std::size_t m = 0; m < pc.series.size(); ++m) {
      if (pc.series[m] < 0) continue;
      cs.metrics.push_back(
          {sim::metric_fields()[m].name, stats.result(static_cast<std::size_t>(pc.series[m]))});
    }
    out.per_controller.push_back(std::move(cs));
  }
  for (const Requirement& q : c.requirements) {
    for (control::ControllerKind k : c.controllers) {
      if (!applies(q, k)) continue;
      const auto found = reqs.find({q.id, k});
      const long n = found == reqs.end() ? 0 : found->second.runs;
      const long passes = found == reqs.end() ? 0 : found->second.passes;
      RequirementSummary rs;
      rs.requirement = q;
      rs.controller = k;
      rs.verdict = requirement_verdict(n, passes, q.probability, q.confidence);
      if (found != reqs.end()) {
        for (const auto& [b, run] : found->second.worst.list()) {
          rs.worst_runs.push_back({run, std::isinf(b) ? kNaN : (q.at_most ? b : -b)});
        }
      }
      out.requirements.push_back(std::move(rs));
    }
  }
  // The log's identity (checked against the campaign by resume and merge) and its share of the
  // campaign: one shard's log, or fewer runs than the campaign has, is partial.
  int shard_index = 0, shard_count = 1;
  const bool one_shard =
      parse_shard_text(logged.shard, shard_index, shard_count) && shard_count > 1;
  out.runs = count;
  out.campaign_runs = c.runs;
  out.partial = one_shard || count < c.runs;
  out.seed = c.seed;
  out.scenario = c.scenario;
  out.design_sha256 = logged.design_sha256;
  out.gains_source = logged.identity.gains_source;
  out.gains_hash = logged.gains_hash;
  out.dispersions = dispersion_table(s);
  if (one_shard) out.shard = logged.shard;
  return out;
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

}  // namespace l1andi::campaign
