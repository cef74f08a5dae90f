// Faults of the environment around a campaign, as a user meets them: a write to runs.jsonl that
// fails (a file-size limit: write() fails with EFBIG, as on a full disk), an output folder
// another process holds, and an unusable temporary directory. Each ends at once with exit 2 and
// one line naming the file and the reason; nothing claims a result over missing runs; --resume
// afterwards finishes the campaign byte for byte.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;
using nlohmann::json;

const std::string kCruise = (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
// The shipped campaign cut short as in campaign_cli_test.cpp (NDI fails REQ-RATE-3: exit 1).
const std::string kShort =
    " --controller l1andi --controller ndi --runs 4"
    " --set /scenarios/cg_shift_wings_level/duration_s=3"
    " --set /scenarios/cg_shift_wings_level/reference_system=false"
    " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
    " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'";

bool have(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

class CampaignFaults : public l1andi::testing::CliTest {
 protected:
  // `l1andi ARGS` run through /bin/sh with a prefix (environment, prlimit, unshare …).
  RunResult run_with(const std::string& prefix, const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = prefix + " " + quote(L1ANDI_CLI_PATH) + " " + args + " >" +
                            quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  std::string campaign(const fs::path& dir) const {
    return "campaign " + quote(kCruise) + kShort + " --threads 2 -o " + quote(dir.string());
  }
};

// The log's writes fail once it would exceed a file-size limit (RLIMIT_FSIZE with SIGXFSZ
// ignored: write() fails with EFBIG) in the middle of run 1's line. Before, the failure went
// unnoticed: the campaign flew on and wrote a summary over the runs that fit.
TEST_F(CampaignFaults, AFailedAppendEndsTheCampaignNamingTheFileAndErrno) {
  if (!have("prlimit")) GTEST_SKIP() << "prlimit (util-linux) not installed";
  const fs::path whole = dir_ / "whole", cut = dir_ / "cut";
  ASSERT_EQ(run(campaign(whole)).exit_code, 1);
  const std::string log = slurp(whole / "runs.jsonl");
  // Header and run 0 fit; run 1's line is cut in half.
  const std::size_t run1 = log.find('\n', log.find('\n') + 1) + 1;
  const std::size_t limit = run1 + (log.find('\n', run1) - run1) / 2;
  const RunResult r =
      run_with("trap '' XFSZ; exec prlimit --fsize=" + std::to_string(limit), campaign(cut));
  const std::string file = (cut / "runs.jsonl").string();
  expect_bad_input(r, file, "", "cannot append run 1: File too large");
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(cut / "summary.json")) << "no summary over the runs that fit";
  EXPECT_EQ(slurp(cut / "runs.jsonl"), log.substr(0, limit));
  // Once the space is there again, --resume drops the torn line and finishes byte for byte.
  const RunResult resumed = run(campaign(cut) + " --resume");
  EXPECT_EQ(resumed.exit_code, 1) << resumed.err;
  EXPECT_EQ(slurp(cut / "runs.jsonl"), log);
  EXPECT_EQ(slurp(cut / "summary.json"), slurp(whole / "summary.json"));
  EXPECT_FALSE(fs::exists(cut / ".lock"));
}

// Another process holds the folder (here: this test, with the PID it wrote into the lock
// file): campaign --resume, merge into it and run into it are refused at once, naming the PID,
// and the folder's files are left as they were. Before, a --resume beside a running campaign
// appended the same runs a second time.
TEST_F(CampaignFaults, AFolderInUseIsRefusedNamingTheHoldersPid) {
  const fs::path dir = dir_ / "busy";
  ASSERT_EQ(run(campaign(dir)).exit_code, 1);
  const std::string log = slurp(dir / "runs.jsonl"), summary = slurp(dir / "summary.json");
  const std::string lock = (dir / ".lock").string();
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::write(fd, (pid + "\n").data(), pid.size() + 1), static_cast<ssize_t>(pid.size() + 1));
  const std::string busy =
      dir.string() + ": in use by another l1andi process (PID " + pid + ", lock file " + lock + ")";
  expect_bad_input(run(campaign(dir) + " --resume"), dir.string(), "", busy);
  expect_bad_input(run("merge " + quote(kCruise) + " " + quote(dir.string()) + " -o " +
                       quote(dir.string() + "/..") + "/busy"),
                   "-o", "", "is one of the shard folders");
  const fs::path shard = dir_ / "shard";
  ASSERT_EQ(run("campaign " + quote(kCruise) + kShort + " --shard 0/1 -o " + quote(shard.string()))
                .exit_code,
            1);
  expect_bad_input(
      run("merge " + quote(kCruise) + " " + quote(shard.string()) + " -o " + quote(dir.string())),
      dir.string(), "", busy);
  expect_bad_input(run("run " + quote(kCruise) + " --skip-tune --runs 3 -o " + quote(dir.string())),
                   dir.string(), "", busy);
  // A shard folder still being written is not read by merge (it would read a torn log).
  const fs::path merged = dir_ / "merged";
  expect_bad_input(
      run("merge " + quote(kCruise) + " " + quote(dir.string()) + " -o " + quote(merged.string())),
      dir.string(), "", busy);
  EXPECT_FALSE(fs::exists(merged));
  EXPECT_EQ(slurp(dir / "runs.jsonl"), log);
  EXPECT_EQ(slurp(dir / "summary.json"), summary);
  ::close(fd);
  // Released: the folder is usable again.
  EXPECT_EQ(run(campaign(dir) + " --resume").exit_code, 1);
  EXPECT_EQ(slurp(dir / "runs.jsonl"), log);
}

// The verdict line names requirement ids from the design: an ESC sequence and a right-to-left
// override in an id reach the terminal inert (\x1b, \u202e), not raw.
TEST_F(CampaignFaults, TheVerdictLineIsInert) {
  const fs::path dir = dir_ / "v";
  const RunResult r = run(
      "campaign " + quote(kCruise) +
      " --controller l1andi --runs 4"
      " --set /scenarios/cg_shift_wings_level/duration_s=3"
      " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
      " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'"
      " --set '/campaign/requirements=[{\"id\":\"R\\u001b[31m\\u202eX\","
      "\"metric\":\"/p/peak_abs_error_after_event\",\"max\":0,"
      "\"probability\":0.99,\"confidence\":0.95}]' -o " +
      quote(dir.string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("\u202e"), std::string::npos) << r.err;  // the raw bytes E2 80 AE
  EXPECT_NE(r.err.find("R\\x1b[31m\\u202eX (l1andi)"), std::string::npos) << r.err;
}

// TMPDIR is honoured and checked before any run is flown: an unusable one is exit 2 at once,
// naming it, with nothing written. Before, the statistics' spill file ignored TMPDIR.
TEST_F(CampaignFaults, AnUnusableTmpdirIsRefusedBeforeAnyRun) {
  const fs::path dir = dir_ / "c", missing = dir_ / "no-such-folder";
  const RunResult r = run_with("TMPDIR=" + quote(missing.string()), campaign(dir));
  expect_bad_input(r, missing.string() + " (TMPDIR)", "",
                   "cannot create the summary's spill file: No such file or directory");
  EXPECT_FALSE(fs::exists(dir / "runs.jsonl"));
  expect_bad_input(run_with("TMPDIR=" + quote(missing.string()), "run " + quote(kCruise) +
                                                                     " --skip-tune --runs 3 -o " +
                                                                     quote((dir_ / "r").string())),
                   missing.string() + " (TMPDIR)", "", "cannot create the summary's spill file");
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// Without TMPDIR the spill goes next to the output: a read-only /tmp (a private mount
// namespace, as root) no longer fails the campaign after all its runs with exit 3.
TEST_F(CampaignFaults, AReadOnlyTmpIsNotUsedWithoutTmpdir) {
  if (::geteuid() != 0 || !have("unshare") || std::system("unshare -m true >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "needs root and unshare -m (a private mount namespace)";
  }
  const auto under_tmp = [](const std::string& p) {
    return fs::weakly_canonical(p).string().rfind("/tmp/", 0) == 0;
  };
  if (under_tmp(L1ANDI_CLI_PATH) || under_tmp(kCruise)) {
    GTEST_SKIP() << "the program or the design lies below /tmp, which the test covers";
  }
  const fs::path whole = dir_ / "whole";
  ASSERT_EQ(run(campaign(whole)).exit_code, 1);
  // The output folder is reached through the working directory, which stays reachable after
  // /tmp (where this test's folder may be) is covered by a read-only tmpfs.
  const RunResult r = run_with("cd " + quote(dir_.string()) +
                                   " && env -u TMPDIR unshare -m sh -c 'mount -t tmpfs -o "
                                   "ro,size=64k tmpfs /tmp && exec \"$@\"' sh",
                               "campaign " + quote(kCruise) + kShort + " --threads 2 -o ro-tmp");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(slurp(dir_ / "ro-tmp" / "summary.json"), slurp(whole / "summary.json"));
}

// A folder where summary.json must go is refused before any run is flown (not after them all):
// exit 2 naming it, and the log has no run line.
TEST_F(CampaignFaults, ASummaryThatCannotBeWrittenIsRefusedBeforeTheRuns) {
  const fs::path dir = dir_ / "c";
  fs::create_directories(dir / "summary.json");
  const RunResult r = run(campaign(dir));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "summary.json").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs.jsonl") &&
               l1andi::testing::count_lines(slurp(dir / "runs.jsonl")) > 1);
}

}  // namespace
