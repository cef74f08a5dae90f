// SIGINT and SIGTERM (Ctrl-C, a batch scheduler's stop) end every command cleanly: the process
// exits with 130 or 143 (it is not killed by the signal), leaves no temporary `.NAME.tmp.PID`
// anywhere below its output folder, and every output is absent or complete (equal to an
// uninterrupted run's bytes where the command is deterministic); files published together (tune's
// -o and --history, simulate's CSVs, run's report.json and report.html) are all there or none;
// an interrupted campaign finishes with --resume with the uninterrupted run's bytes; and a second
// `run` into a folder interrupted while writing its report leaves the first report whole (it used
// to leave the second run's report.json beside the first run's report.html).
//
// Each command is run once to completion (the reference), then interrupted a few times (seeded
// std::mt19937_64, the seed printed with every failure; L1ANDI_KILL_SEED overrides it, as in
// kill_test.cpp): at random delays over its run time, and a random 0-1 ms after the first inotify
// event on an output or its temporary, i.e. just as it is being written. Against the program that
// did not handle the signals every test failed (killed by the signal, temporaries left, tune's
// pair and the CSVs split, the second run's report.json beside the first's report.html).
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "l1andi/job/main_job.hpp"
#include "support/child.hpp"
#include "support/cli.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::slurp;

const fs::path kSource = L1ANDI_SOURCE_DIR;
const std::string kCruise = (kSource / "designs" / "rcam_cruise.json").string();

std::uint64_t seed_base() {
  const char* s = std::getenv("L1ANDI_KILL_SEED");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : 20261213u;
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// `run` shortened as in kill_test.cpp (4-s scenarios, 3 runs, no tuning: exit 1).
std::vector<std::string> short_run() {
  std::vector<std::string> a = {"run",       kCruise, "--skip-tune", "--runs", "3",
                                "--threads", "1",     "-o",          "OUT"};
  for (const char* s :
       {"cg_shift_wings_level", "rate_commands", "attitude_commands", "rate_commands_saturating"}) {
    for (const char* set :
         {"/duration_s=4", "/cg_shift/time_s=2", "/metrics_event_s=2", "/commands=[]"}) {
      a = a + std::vector<std::string>{"--set", std::string("/scenarios/") + s + set};
    }
  }
  return a + std::vector<std::string>{
                 "--set", "/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}"};
}

// A campaign of scenario (a) cut to 3 s (shift between 1 and 2 s), one thread, L1-ANDI; the
// tests add controllers and the output folder.
std::vector<std::string> short_campaign(const std::string& runs) {
  return {"campaign",     kCruise,
          "--runs",       runs,
          "--threads",    "1",
          "--controller", "l1andi",
          "--set",        "/scenarios/cg_shift_wings_level/duration_s=3",
          "--set",        "/scenarios/cg_shift_wings_level/reference_system=false",
          "--set",        "/scenarios/cg_shift_wings_level/cg_shift/time_s=1.5",
          "--set",        "/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}"};
}

struct Output {
  std::string rel;         ///< below the output folder
  bool same_bytes = true;  ///< deterministic: a present file equals the reference
};

struct Outcome {
  testing::ChildStatus status;
  int sent = 0;  ///< the signal sent, 0 if the process ended first
  double seconds = 0.0;
  std::string err;
};

class InterruptAtRandomPoints : public testing::TempDirTest {
 protected:
  fs::path out() const { return dir_ / "out"; }

  // The CLI with `args` ("OUT" replaced by the output folder), sent `sig` `delay_s` after the
  // start or, with a `trigger`, `delay_s` after the first inotify event in the output folder on
  // that file or its temporary `.NAME.tmp.*`. sig 0: not sent.
  Outcome start(const std::vector<std::string>& args, int sig = 0, double delay_s = 0.0,
                const std::string& trigger = "") {
    std::vector<std::string> a;
    for (const std::string& s : args) {
      a.push_back(s == "OUT" || s.rfind("OUT/", 0) == 0 ? out().string() + s.substr(3) : s);
    }
    testing::ChildOptions o;
    o.err = (dir_ / "stderr.txt").string();
    o.ignore_hangup = ignore_hangup_;
    int watch = -1;
    if (!trigger.empty()) {
      watch = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
      EXPECT_GE(watch, 0);
      EXPECT_GE(inotify_add_watch(watch, out().c_str(), IN_CREATE | IN_MODIFY), 0);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = testing::start_cli(a, o);
    Outcome r;
    bool ended = false;
    int status = 0;
    if (sig != 0 && watch >= 0) {
      const std::string tmp = "." + trigger + ".tmp.";
      bool seen = false;
      while (!seen && !ended) {
        pollfd p{watch, POLLIN, 0};
        if (poll(&p, 1, 2) > 0) {
          alignas(inotify_event) char buf[4096];
          const ssize_t n = read(watch, buf, sizeof buf);
          for (ssize_t at = 0; at < n;) {
            const auto* ev = reinterpret_cast<const inotify_event*>(buf + at);
            const std::string name = ev->len > 0 ? std::string(ev->name) : std::string();
            seen = seen || name == trigger || name.rfind(tmp, 0) == 0;
            at += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
          }
        }
        ended = !seen && waitpid(pid, &status, WNOHANG) == pid;
      }
      if (seen) {
        const auto until =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(delay_s);
        while (std::chrono::steady_clock::now() < until) {
        }
      }
    } else if (sig != 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    }
    if (watch >= 0) close(watch);
    if (sig != 0 && !ended) {
      ended = waitpid(pid, &status, WNOHANG) == pid;
      if (!ended) {
        kill(pid, sig);  // an ended child stays a zombie until waited for: no PID reuse
        r.sent = sig;
      }
    }
    if (ended) {
      r.status.signalled = WIFSIGNALED(status);
      r.status.signal = r.status.signalled ? WTERMSIG(status) : 0;
      r.status.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    } else {
      r.status = testing::wait_cli(pid);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.err = slurp(o.err);
    return r;
  }

  // The reference: an uninterrupted run into a fresh folder, ending with `exit_code`.
  double reference(const std::vector<std::string>& args, const std::vector<Output>& outputs,
                   int exit_code) {
    fs::remove_all(out());
    fs::create_directories(out());
    const Outcome r = start(args);
    EXPECT_FALSE(r.status.signalled);
    EXPECT_EQ(r.status.exit_code, exit_code) << r.err;
    for (const Output& o : outputs) {
      EXPECT_TRUE(fs::exists(out() / o.rel)) << o.rel;
      reference_[o.rel] = slurp(out() / o.rel);
    }
    reference_exit_ = r.status.exit_code;
    reference_err_ = r.err;
    return r.seconds;
  }

  // After one interrupted (or not) run: the exit code, no temporaries, every output absent or
  // complete, each group all there or none.
  // A timed signal may come before main() has set up the handling (the dynamic loader takes
  // milliseconds): the signal's default action then ends the process, which has written nothing
  // yet (the output folder is empty). A triggered one comes while an output is being written.
  void check(const Outcome& r, const std::vector<Output>& outputs,
             const std::vector<std::vector<std::string>>& groups, bool triggered) {
    if (!triggered && r.status.signalled && r.status.signal == r.sent && fs::is_empty(out())) {
      ++before_main_;
      return;
    }
    EXPECT_FALSE(r.status.signalled) << "ended by signal " << r.status.signal << ": " << r.err;
    if (r.sent == 0 || r.status.exit_code == reference_exit_) {
      EXPECT_EQ(r.status.exit_code, reference_exit_) << r.err;
    } else {
      EXPECT_EQ(r.status.exit_code, 128 + r.sent) << r.err;
      const char* name = r.sent == SIGINT ? "SIGINT" : r.sent == SIGTERM ? "SIGTERM" : "SIGHUP";
      EXPECT_NE(r.err.find(std::string("interrupted by ") + name), std::string::npos)
          << r.err;
    }
    for (const auto& e : fs::recursive_directory_iterator(out())) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
          << e.path() << " left behind";
    }
    for (const Output& o : outputs) {
      const fs::path p = out() / o.rel;
      if (!fs::exists(p)) continue;
      const std::string text = slurp(p);
      if (o.same_bytes) {
        EXPECT_TRUE(text == reference_.at(o.rel)) << o.rel << " differs from the reference";
      } else if (p.extension() == ".json") {
        EXPECT_TRUE(!text.empty() && text.back() == '\n' && json::accept(text)) << o.rel;
      } else if (p.extension() == ".html") {
        EXPECT_TRUE(text.rfind("<!DOCTYPE html>", 0) == 0 && text.size() > 8 &&
                    text.compare(text.size() - 8, 8, "</html>\n") == 0)
            << o.rel;
      }
    }
    for (const std::vector<std::string>& g : groups) {
      std::size_t present = 0;
      for (const std::string& rel : g) present += fs::exists(out() / rel) ? 1 : 0;
      EXPECT_TRUE(present == 0 || present == g.size())
          << present << " of the " << g.size() << " files published together, from " << g.front();
    }
  }

  // `timed` interruptions stratified over [from_s, to_s] and `per_trigger` after the first write
  // of each trigger file, alternating SIGINT and SIGTERM, each into a fresh folder (or the one
  // `prepare` makes); `after` runs after each check.
  void interrupt_repeatedly(const std::vector<std::string>& args,
                            const std::vector<Output>& outputs,
                            const std::vector<std::vector<std::string>>& groups, int timed,
                            double from_s, double to_s, const std::vector<std::string>& triggers,
                            int per_trigger = 1, const std::function<void()>& after = {},
                            const std::function<void()>& prepare = {}) {
    std::uint64_t seed = seed_base() ^ 0xcbf29ce484222325ull;
    for (char c : std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())) {
      seed = (seed ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    }
    std::mt19937_64 rng(seed);
    std::vector<std::pair<double, std::string>> plan;
    for (int k = 0; k < timed; ++k) {
      const double a = from_s + (to_s - from_s) * k / timed,
                   b = from_s + (to_s - from_s) * (k + 1) / timed;
      plan.push_back({std::uniform_real_distribution<double>(a, b)(rng), ""});
    }
    for (const std::string& t : triggers) {
      for (int k = 0; k < per_trigger; ++k) {
        plan.push_back({std::uniform_real_distribution<double>(0.0, 1e-3)(rng), t});
      }
    }
    int k = 0;
    for (const auto& [delay, trigger] : plan) {
      const int sig = (k++ % 2 == 0) ? SIGINT : SIGTERM;
      SCOPED_TRACE(std::string(sig == SIGINT ? "SIGINT " : "SIGTERM ") + std::to_string(delay) +
                   " s after " + (trigger.empty() ? "the start" : "the first write of " + trigger) +
                   " (stream seed " + std::to_string(seed) +
                   "; rerun with L1ANDI_KILL_SEED=" + std::to_string(seed_base()) + ")");
      if (prepare) {
        prepare();
      } else {
        fs::remove_all(out());
        fs::create_directories(out());
      }
      const Outcome r = start(args, sig, delay, trigger);
      check(r, outputs, groups, !trigger.empty());
      if (!r.status.signalled) {
        ++(r.sent != 0 && r.status.exit_code == 128 + r.sent ? interrupted_ : finished_);
      }
      if (after) after();
    }
  }

  void TearDown() override {
    std::printf(
        "interrupt test: %d interrupted, %d ended before the signal, %d signalled before main()\n",
        interrupted_, finished_, before_main_);
    testing::TempDirTest::TearDown();
  }

  std::map<std::string, std::string> reference_;
  int reference_exit_ = -1;
  std::string reference_err_;
  int interrupted_ = 0, finished_ = 0, before_main_ = 0;
  bool ignore_hangup_ = false;  ///< start the commands as nohup does
};

TEST_F(InterruptAtRandomPoints, L1norm) {
  const std::vector<std::string> args = {
      "l1norm", (kSource / "designs/examples/h1_paper_shape.json").string(), "-o", "OUT/l1.json"};
  const std::vector<Output> outs = {{"l1.json"}};
  const double t = reference(args, outs, 0);
  interrupt_repeatedly(args, outs, {}, 2, 0.0, t, {"l1.json"}, 2);
}

TEST_F(InterruptAtRandomPoints, TuneWritesBothFilesOrNeither) {
  const std::vector<std::string> args = {
      "tune", kCruise,          "--max-evaluations", "100",
      "-o",   "OUT/tuned.json", "--history",         "OUT/history.json"};
  const std::vector<Output> outs = {{"tuned.json", false}, {"history.json"}};  // date_utc
  const double t = reference(args, outs, 0);
  interrupt_repeatedly(args, outs, {{"tuned.json", "history.json"}}, 2, 0.0, t,
                       {"tuned.json", "history.json"}, 2);
}

TEST_F(InterruptAtRandomPoints, SimulateWritesAllCsvsOrNone) {
  const std::vector<std::string> args = {
      "simulate",   kCruise,
      "--scenario", "cg_shift_wings_level",
      "--set",      "/scenarios/cg_shift_wings_level/duration_s=3",
      "--set",      "/scenarios/cg_shift_wings_level/cg_shift/time_s=1.5",
      "--set",      "/scenarios/cg_shift_wings_level/metrics_event_s=1.5",
      "-o",         "OUT"};
  std::vector<Output> outs;
  std::vector<std::string> group;
  for (const char* c : {"l1andi", "ndi", "andi", "l1", "mrac"}) {
    outs.push_back({std::string("cg_shift_wings_level_") + c + ".csv"});
    group.push_back(outs.back().rel);
  }
  const double t = reference(args, outs, 0);
  interrupt_repeatedly(args, outs, {group}, 2, 0.0, t,
                       {"cg_shift_wings_level_l1andi.csv", "cg_shift_wings_level_mrac.csv"}, 2);
}

// The campaign log is an append log: after an interruption --resume finishes the campaign with
// the uninterrupted run's bytes.
TEST_F(InterruptAtRandomPoints, CampaignResumesToTheSameBytes) {
  const std::vector<std::string> args =
      short_campaign("12") + std::vector<std::string>{"--controller", "ndi", "-o", "OUT"};
  const std::vector<Output> outs = {{"summary.json"}};
  const double t = reference(args, outs, 1);  // NDI fails REQ-RATE-3: exit 1
  const std::string log = slurp(out() / "runs.jsonl");
  const std::string summary = reference_.at("summary.json");
  interrupt_repeatedly(args, outs, {}, 3, 0.0, t, {"runs.jsonl", "summary.json"}, 1, [&] {
    const Outcome r = start(args + std::vector<std::string>{"--resume"});
    EXPECT_EQ(r.status.exit_code, reference_exit_) << "--resume: " << r.err;
    EXPECT_TRUE(slurp(out() / "runs.jsonl") == log) << "the resumed log differs";
    EXPECT_TRUE(slurp(out() / "summary.json") == summary) << "the resumed summary differs";
  });
}

// SIGHUP (the terminal closed) ends a command as SIGINT does, with 129 and no temporaries; a
// command started with SIGHUP ignored (nohup, a shell's disown) keeps it ignored and completes
// with the uninterrupted bytes. Blocking an ignored signal for sigwait would queue it (Linux keeps
// a blocked signal pending even when its action is to ignore it): the program ended with 129
// under nohup before the handling left ignored signals alone.
TEST_F(InterruptAtRandomPoints, HangupEndsTheCommandUnlessIgnoredAtStart) {
  const std::vector<std::string> args =
      short_campaign("8") + std::vector<std::string>{"-o", "OUT"};
  const std::vector<Output> outs = {{"summary.json"}};
  reference(args, outs, 0);  // L1-ANDI alone, 8 runs: no verdict FAIL
  const std::string summary = reference_.at("summary.json");

  fs::remove_all(out());
  fs::create_directories(out());
  const Outcome hung = start(args, SIGHUP, 1e-3, "runs.jsonl");  // once main() is running
  check(hung, outs, {}, true);
  EXPECT_EQ(hung.status.exit_code, 129) << hung.err;

  ignore_hangup_ = true;
  fs::remove_all(out());
  fs::create_directories(out());
  const Outcome ignored = start(args, SIGHUP, 1e-3, "runs.jsonl");
  EXPECT_EQ(ignored.sent, SIGHUP);
  EXPECT_FALSE(ignored.status.signalled);
  EXPECT_EQ(ignored.status.exit_code, reference_exit_) << ignored.err;
  EXPECT_TRUE(slurp(out() / "summary.json") == summary) << "the summary differs";
}

// report.json and report.html: both or neither, and the manifest's entry describes them.
void expect_consistent_report(const fs::path& out, bool interrupted_cleanly) {
  if (!fs::exists(out / "manifest.json")) return;
  const json m = json::parse(slurp(out / "manifest.json"));
  if (!m.contains("report")) {
    EXPECT_FALSE(interrupted_cleanly && fs::exists(out / "report.json"))
        << "a report pair without its manifest entry after SIGINT/SIGTERM";
    return;
  }
  for (const char* name : {"report.json", "report.html"}) {
    const std::string bytes = slurp(out / name);
    EXPECT_EQ(m.at("report").at(name).at("sha256"), job::sha256_hex(bytes))
        << name << " is not the file the manifest describes";
  }
}

TEST_F(InterruptAtRandomPoints, RunLeavesNoTemporaryAndAWholeReport) {
  const std::vector<std::string> args = short_run();
  const std::vector<Output> outs = {{"report.json", false},
                                    {"report.html", false},
                                    {"manifest.json", false},
                                    {"campaign/summary.json"}};
  const double t = reference(args, outs, 1);
  const std::size_t at = reference_err_.find("] report");
  ASSERT_NE(at, std::string::npos) << reference_err_;
  const double t_report = std::stod(reference_err_.substr(reference_err_.rfind('[', at) + 1));
  interrupt_repeatedly(args, outs, {{"report.json", "report.html"}}, 2, t_report, t,
                       {"report.html", "manifest.json"}, 1,
                       [&] { expect_consistent_report(out(), true); });
}

// A second run into the folder of a complete first one, interrupted in its report stage (on the
// first write of report.html's temporary, and at random points of the stage) by SIGINT or
// SIGTERM, and once by SIGKILL: report.json and report.html stay one run's (the first's, or the
// second's when it finished), which the manifest describes. A marker in each run's command line
// (--set /description=RUN-…) tells the runs apart in both files.
TEST_F(InterruptAtRandomPoints, ASecondRunKeepsTheReportFilesOneUnit) {
  const std::vector<std::string> first = short_run() +
                                         std::vector<std::string>{"--set", "/description=RUN-ONE"},
                                 second = short_run() +
                                          std::vector<std::string>{"--set", "/description=RUN-TWO"};
  const std::vector<Output> outs = {
      {"report.json", false}, {"report.html", false}, {"manifest.json", false}};
  const double t = reference(first, outs, 1);
  const fs::path saved = dir_ / "first";
  fs::copy(out(), saved, fs::copy_options::recursive);
  const std::size_t at = reference_err_.find("] report");
  ASSERT_NE(at, std::string::npos) << reference_err_;
  const double t_report = std::stod(reference_err_.substr(reference_err_.rfind('[', at) + 1));
  const auto restore = [&] {
    fs::remove_all(out());
    fs::copy(saved, out(), fs::copy_options::recursive);
  };
  const auto same_run = [&](bool clean) {
    const std::string j = slurp(out() / "report.json"), h = slurp(out() / "report.html");
    const bool one = j.find("RUN-ONE") != std::string::npos;
    EXPECT_NE(one, j.find("RUN-TWO") != std::string::npos) << "report.json of no run";
    EXPECT_EQ(h.find(one ? "RUN-ONE" : "RUN-TWO") != std::string::npos, true)
        << "report.html is not from the run of report.json (" << (one ? "RUN-ONE" : "RUN-TWO")
        << ")";
    expect_consistent_report(out(), clean);
  };
  interrupt_repeatedly(
      second, outs, {{"report.json", "report.html"}}, 2, t_report, t, {"report.html"}, 2,
      [&] { same_run(true); }, restore);
  // SIGKILL cannot be handled: the files stay one unit for the manifest (its report entry, when
  // there, describes both), and here, killed on report.html's temporary, the first run's pair.
  restore();
  const Outcome r = start(second, SIGKILL, 0.0005, "report.html");
  if (r.status.signalled) {
    EXPECT_NE(slurp(out() / "report.html").find("RUN-ONE"), std::string::npos);
    EXPECT_NE(slurp(out() / "report.json").find("RUN-ONE"), std::string::npos)
        << "the second run's report.json beside the first run's report.html";
  }
  same_run(false);
}

}  // namespace
}  // namespace l1andi
