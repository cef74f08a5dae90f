#pragma once
// Running the built l1andi program (L1ANDI_CLI_PATH) in a child process whose environment a test
// sets: standard output and error to given files (or /dev/full), a file-size limit
// (RLIMIT_FSIZE, with SIGXFSZ ignored, so that a write past it fails with EFBIG as on a full
// disk), a umask; started and left running (to be signalled) or waited for. Header-only.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace l1andi::testing {

struct ChildOptions {
  std::string out = "/dev/null";  ///< standard output (a path: created or truncated)
  std::string err = "/dev/null";  ///< standard error
  long fsize_limit = -1;          ///< RLIMIT_FSIZE in bytes, or -1 for none
  mode_t umask_bits = 022;
  bool ignore_hangup = false;  ///< start with SIGHUP ignored, as nohup does
};

struct ChildStatus {
  bool signalled = false;  ///< ended by a signal (its number in `signal`)
  int signal = 0;
  int exit_code = -1;  ///< when not signalled
};

/// Starts `l1andi ARGS` and returns its PID. SIGINT, SIGTERM and SIGHUP (unless ignore_hangup)
/// have their default actions and are unblocked in the child, whatever the test runner's are.
inline pid_t start_cli(const std::vector<std::string>& args, const ChildOptions& o = {}) {
  std::vector<std::string> a = {L1ANDI_CLI_PATH};
  a.insert(a.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int out = open(o.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = open(o.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0 || err < 0) _exit(126);
  dup2(out, 1);
  dup2(err, 2);
  umask(o.umask_bits);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGHUP, o.ignore_hangup ? SIG_IGN : SIG_DFL);
  if (o.fsize_limit >= 0) {
    signal(SIGXFSZ, SIG_IGN);  // inherited by exec: write() fails with EFBIG instead
    const rlimit lim{static_cast<rlim_t>(o.fsize_limit), static_cast<rlim_t>(o.fsize_limit)};
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  execv(argv[0], argv.data());
  _exit(127);
}

inline ChildStatus wait_cli(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  ChildStatus s;
  s.signalled = WIFSIGNALED(status);
  s.signal = s.signalled ? WTERMSIG(status) : 0;
  s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return s;
}

inline ChildStatus run_cli(const std::vector<std::string>& args, const ChildOptions& o = {}) {
  return wait_cli(start_cli(args, o));
}

}  // namespace l1andi::testing
