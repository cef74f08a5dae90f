// `l1andi run`: an interrupted run leaves no report; bad input is exit 2.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using l1andi::testing::expect_bad_input;
using l1andi::testing::quote;

const std::string kCruise =
    (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();

class RunCli : public l1andi::testing::CliTest {};

// Killed (SIGKILL) while the campaign runs: neither report.json nor report.html exists, and no
// temporary file is left where a reader would take it for a report.
TEST_F(RunCli, InterruptedRunLeavesNoReport) {
  const fs::path out = dir_ / "report";
  int err_pipe[2];
  ASSERT_EQ(pipe(err_pipe), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(err_pipe[1], 2);
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    close(err_pipe[0]);
    execl(L1ANDI_CLI_PATH, L1ANDI_CLI_PATH, "run", kCruise.c_str(), "--skip-tune", "--runs",
          "100000", "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(err_pipe[1]);
  std::string err;
  char buf[256];
  while (err.find("campaign") == std::string::npos) {
    const ssize_t n = read(err_pipe[0], buf, sizeof buf);
    if (n <= 0) break;
    err.append(buf, static_cast<std::size_t>(n));
  }
  ASSERT_NE(err.find("campaign"), std::string::npos) << err;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(err_pipe[0]);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(out / "report.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().rfind("report", 0), std::string::npos) << e.path();
  }
}

TEST_F(RunCli, UnknownDesignKeyIsBadInput) {
  expect_bad_input(run("run " + quote(kCruise) + " --skip-tune --set /colour=1 -o " +
                       quote((dir_ / "x").string())),
                   kCruise, "/colour");
}

}  // namespace
