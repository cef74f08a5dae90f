// `mpirun -n 2 l1andi campaign … --mpi` (built and run only when CMake found MPI): the two ranks'
// shards merged by rank 0 give the summary (and the runs) of one unsharded campaign byte for
// byte, with the same exit code; a rank's bad input ends every rank (no hang) with exit 2 and
// the usual one-line message; --resume continues the shards.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::quote;
using l1andi::testing::RunResult;
using l1andi::testing::slurp;

const std::string kCruise = (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
// The shipped campaign cut short as in campaign_cli_test.cpp (NDI fails REQ-RATE-3: exit 1).
const std::string kShort =
    " --controller l1andi --controller ndi --runs 5"
    " --set /scenarios/cg_shift_wings_level/duration_s=3"
    " --set /scenarios/cg_shift_wings_level/reference_system=false"
    " --set /scenarios/cg_shift_wings_level/cg_shift/time_s=1.5"
    " --set '/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}'";

// The log without its header line (the merged header says shard "merged", one campaign "0/1").
std::string runs_of(const fs::path& log) {
  const std::string text = slurp(log);
  return text.substr(text.find('\n') + 1);
}

class CampaignMpi : public l1andi::testing::CliTest {
 protected:
  // `PREFIX l1andi ARGS` with stdout/stderr captured (PREFIX: mpiexec and its flags, or "").
  RunResult run_with(const std::string& prefix, const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = prefix + quote(L1ANDI_CLI_PATH) + " " + args + " >" +
                            quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  // Open MPI as root in a container: --allow-run-as-root, --oversubscribe for 2 ranks on any
  // core count, and no single-copy (CMA) transport, which containers often forbid.
  static std::string mpiexec(int ranks) {
    return "OMPI_MCA_btl_vader_single_copy_mechanism=none " + quote(L1ANDI_MPIEXEC) +
           " --allow-run-as-root --oversubscribe -n " + std::to_string(ranks) + " ";
  }
};

TEST_F(CampaignMpi, TwoRanksGiveTheSummaryOfOneCampaign) {
  const RunResult one = run_with("", "campaign " + quote(kCruise) + kShort + " --threads 1 -o " +
                                         quote((dir_ / "one").string()));
  ASSERT_EQ(one.exit_code, 1) << one.err;
  const RunResult mpi = run_with(mpiexec(2), "campaign " + quote(kCruise) + kShort + " --mpi -o " +
                                                 quote((dir_ / "mpi").string()));
  EXPECT_EQ(mpi.exit_code, 1) << mpi.err;
  EXPECT_EQ(mpi.out, one.out);  // rank 0 alone prints the summary
  EXPECT_EQ(slurp(dir_ / "mpi" / "summary.json"), slurp(dir_ / "one" / "summary.json"));
  EXPECT_EQ(runs_of(dir_ / "mpi" / "runs.jsonl"), runs_of(dir_ / "one" / "runs.jsonl"));
  EXPECT_TRUE(fs::exists(dir_ / "mpi" / "mpi" / "rank-1-of-2" / "runs.jsonl"));

  // Again without --resume: every rank finds the merged log; one message, exit 2, nothing
  // printed, the log untouched.
  const std::string merged = slurp(dir_ / "mpi" / "runs.jsonl");
  const RunResult again = run_with(mpiexec(2), "campaign " + quote(kCruise) + kShort +
                                                   " --mpi -o " + quote((dir_ / "mpi").string()));
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_EQ(again.out, "");
  const std::string message = "mpi/runs.jsonl: a campaign log exists";
  const std::size_t at = again.err.find(message);
  EXPECT_NE(at, std::string::npos) << again.err;
  EXPECT_EQ(again.err.find(message, at + 1), std::string::npos)
      << "only the first failing rank reports: " << again.err;
  EXPECT_EQ(slurp(dir_ / "mpi" / "runs.jsonl"), merged);

  // A shard's log without --resume (the merged log removed): the rank's own message.
  fs::remove(dir_ / "mpi" / "runs.jsonl");
  const RunResult shard = run_with(mpiexec(2), "campaign " + quote(kCruise) + kShort +
                                                   " --mpi -o " + quote((dir_ / "mpi").string()));
  EXPECT_EQ(shard.exit_code, 2) << shard.err;
  EXPECT_NE(shard.err.find("rank-0-of-2/runs.jsonl: a campaign log exists"), std::string::npos)
      << shard.err;
  EXPECT_EQ(shard.err.find("rank-1-of-2/runs.jsonl: a campaign log exists"), std::string::npos)
      << "only the first failing rank reports: " << shard.err;

  // With --resume the complete shards are continued (nothing to fly) and merged again.
  const RunResult resumed =
      run_with(mpiexec(2), "campaign " + quote(kCruise) + kShort + " --mpi --resume -o " +
                               quote((dir_ / "mpi").string()));
  EXPECT_EQ(resumed.exit_code, 1) << resumed.err;
  EXPECT_EQ(slurp(dir_ / "mpi" / "summary.json"), slurp(dir_ / "one" / "summary.json"));
}

TEST_F(CampaignMpi, ShardAndMpiTogetherAreBadInput) {
  const RunResult r =
      run_with(mpiexec(2), "campaign " + quote(kCruise) + kShort + " --mpi --shard 0/2 -o " +
                               quote((dir_ / "x").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("--shard: --mpi makes the shards"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x" / "runs.jsonl"));
}

}  // namespace
