#pragma once
// Running the built l1andi program as a user does (header-only; no project dependencies): the
// exit code, stdout and stderr of one run, and the bad-input contract of the CLI.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

namespace l1andi::testing {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Single-quotes for /bin/sh.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::size_t count_lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

/// A TempDirTest that runs `l1andi ARGS` (L1ANDI_CLI_PATH) with stdout and stderr redirected to
/// files of the test folder.
class CliTest : public TempDirTest {
 protected:
  RunResult run(const std::string& args) const {
    const std::filesystem::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = quote(L1ANDI_CLI_PATH) + " " + args + " >" + quote(out.string()) +
                            " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
  }
};

/// The contract for bad input: exit 2, nothing on stdout, exactly one line on stderr of the form
/// "FILE: POINTER: message" (or "FILE: message" without a pointer).
inline void expect_bad_input(const RunResult& r, const std::string& file,
                             const std::string& pointer, const std::string& message_part = "") {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
  const std::string head = pointer.empty() ? file + ": " : file + ": " + pointer + ": ";
  EXPECT_EQ(r.err.rfind(head, 0), 0u) << "expected stderr to start with \"" << head
                                       << "\", got: " << r.err;
  if (!message_part.empty()) {
    EXPECT_NE(r.err.find(message_part), std::string::npos)
        << "expected \"" << message_part << "\" in: " << r.err;
  }
}

}  // namespace l1andi::testing
