#include "l1andi/report/campaign_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include "l1andi/core/error.hpp"
#include "l1andi/core/folder_lock.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/report/json_results.hpp"

namespace l1andi::report {
namespace {

namespace fs = std::filesystem;

constexpr const char* kResumeHint =
    " (the runs before it are in the log: once the cause is fixed, the same command with "
    "--resume continues the campaign)";

// A JSON value for a message: its text, cut at 160 characters.
std::string shown(const nlohmann::json& v) {
  const std::string t = v.dump();
  return t.size() <= 160 ? t : t.substr(0, 157) + "...";
}

// The summary of the log at `path` (its records read back), as summary.json holds it; the
// values spill next to the log (or to $TMPDIR).
nlohmann::json summarise_log(const std::string& path, const campaign::CampaignSettings& s,
                             const campaign::CampaignHeader& logged) {
  JsonlRunReader runs(path);
  return campaign_summary_json(
      campaign::summarise(runs, s, logged, fs::path(path).parent_path().string()));
}

}  // namespace

JsonlRunWriter::JsonlRunWriter(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    throw Error("output",
                path_ + ": cannot open the campaign log for appending: " + std::strerror(e));
  }
}

JsonlRunWriter::~JsonlRunWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JsonlRunWriter::write(const campaign::RunRecord& r) {
  const std::string text = run_record_json(r).dump() + "\n";
  if (!write_all(fd_, text.data(), text.size())) {
    const int e = errno;
    throw Error("output", path_ + ": cannot append run " + std::to_string(r.run) + ": " +
                              std::strerror(e) + kResumeHint);
  }
}

void JsonlRunWriter::finish() {
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    throw Error("output",
                path_ + ": closing the campaign log failed: " + std::strerror(e) + kResumeHint);
  }
}

JsonlRunReader::JsonlRunReader(const std::string& path)
    : path_(path), log_(RunLogReader::open_file(path)) {}

bool JsonlRunReader::next(campaign::RunRecord& r) {
  std::string text;
  return log_.next(r, text);
}

nlohmann::json fly_campaign_folder(const campaign::CaseFlyer& flyer,
                                   const campaign::CampaignSettings& s,
                                   const campaign::CampaignHeader& campaign_header,
                                   const FolderOptions& o) {
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw design::InputError("--shard", "", "expected K/N with 0 <= K < N");
  }
  const FolderLock folder_lock(o.out_dir);    // creates the folder; one process per folder
  campaign::check_spill_location(o.out_dir);  // before the work, not after it
  check_output_file((fs::path(o.out_dir) / "summary.json").string());  // e.g. not a folder
  const std::string path = (fs::path(o.out_dir) / "runs.jsonl").string();
  campaign::CampaignHeader typed = campaign_header;
  typed.shard = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  const nlohmann::json header = campaign_header_json(typed);
  const auto shard_runs = static_cast<std::size_t>(
      campaign::shard_run_count(s.spec.runs, o.shard_index, o.shard_count));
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
      campaign::RunRecord r;
      std::string text;
      while (log.next(r, text)) {
        if (done >= shard_runs || r.run != shard_run(done)) {
          throw design::InputError(path, "", "unexpected run " + std::to_string(r.run));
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
    write_file_atomically(path, nlohmann::json{{"header", header}}.dump() + "\n");
  }
  {
    JsonlRunWriter out(path);
    campaign::RunnerOptions ro;
    ro.threads = o.threads;
    ro.shard_index = o.shard_index;
    ro.shard_count = o.shard_count;
    ro.completed = static_cast<long>(done);
    ro.progress = o.progress;
    campaign::run_campaign(flyer, s, ro, out);
  }

  const nlohmann::json summary = summarise_log(path, s, typed);
  if (summary.at("runs") != static_cast<long>(shard_runs)) {  // never a verdict over fewer runs
    throw Error("summary", path + ": holds " + summary.at("runs").dump() + " runs, expected " +
                               std::to_string(shard_runs));
  }
  write_file_atomically((fs::path(o.out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

nlohmann::json merge_campaigns(const std::vector<std::string>& dirs, const std::string& out_dir,
                               const campaign::CampaignSettings& s,
                               const campaign::CampaignHeader& header, const MergeOptions& m) {
  // A k-way merge by run index of the shard logs (each in increasing run order, as the runner
  // writes them), one line per shard in memory: memory independent of the number of runs. The
  // lines are copied as they are (a line read and written again is the same bytes anyway).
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
  campaign::check_spill_location(out_dir);
  check_output_file((fs::path(out_dir) / "summary.json").string());
  const campaign::CampaignSpec& c = s.spec;
  const nlohmann::json expected = campaign_header_json(header);
  struct Shard {
    Shard(std::string p, RunLogReader r) : path(std::move(p)), log(std::move(r)) {}
    std::string path, name;  // name: "K/N"
    RunLogReader log;
    int k = 0, n = 1;
    long expected_runs = 0, seen = 0, next_run = 0;  // next_run: the next run of the shard
    campaign::RunRecord run;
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
    if (!shard.is_string() || !campaign::parse_shard_text(shard.get<std::string>(), s.k, s.n)) {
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
    const long run = s.run.run;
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
  nlohmann::json merged_header = expected;
  merged_header["shard"] = "merged";
  const std::string path = (fs::path(out_dir) / "runs.jsonl").string();
  write_file_atomically(path, [&](std::ostream& out) {
    out << nlohmann::json{{"header", merged_header}}.dump() << "\n";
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
  campaign::CampaignHeader merged = header;
  merged.shard = "merged";
  const nlohmann::json summary = summarise_log(path, s, merged);
  write_file_atomically((fs::path(out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  if (m.note) {
    for (const std::string& note : notes) m.note(note);
  }
  return summary;
}

}  // namespace l1andi::report
