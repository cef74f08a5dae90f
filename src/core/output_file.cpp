#include "l1andi/core/output_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <streambuf>
#include <thread>

#include "l1andi/core/error.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;

struct ProtectedInput {
  dev_t dev;
  ino_t ino;
  std::string path;
};

// The temporaries not yet renamed and the protected inputs. Every temporary is created, renamed
// and removed with `mutex` held, so the interruption thread, which takes `mutex` and keeps it
// until the process ends, sees every temporary that exists. Never destroyed: the interruption
// thread may use it while static objects are destroyed at exit.
struct Registry {
  std::mutex mutex;
  std::vector<std::string> temporaries;
  std::vector<ProtectedInput> inputs;
};

Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

void forget_temporary(Registry& r, const std::string& tmp) {
  for (std::size_t i = 0; i < r.temporaries.size(); ++i) {
    if (r.temporaries[i] == tmp) {
      r.temporaries.erase(r.temporaries.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

const char* file_type(mode_t m) {
  if (S_ISCHR(m)) return "character device";
  if (S_ISBLK(m)) return "block device";
  if (S_ISFIFO(m)) return "FIFO (named pipe)";
  if (S_ISSOCK(m)) return "socket";
  return "special file";
}

struct Destination {
  bool exists = false;
  mode_t mode = 0;
  uid_t uid = 0;
  gid_t gid = 0;
  std::string dir, name;
};

// The output's path as it is now: refuses every destination but a new name or a regular file
// that is not a protected input (see check_output_file). `locked`: the caller holds the
// registry's mutex.
Destination inspect(const std::string& path, bool check_folder, bool locked = false) {
  if (path.empty()) throw Error("output", "an output file name is empty");
  if (path.back() == '/') {
    throw Error("output", path + ": is a folder name, expected a file name for the output");
  }
  const fs::path p(path);
  Destination d;
  d.name = p.filename().string();
  d.dir = p.has_parent_path() ? p.parent_path().string() : std::string(".");
  if (d.name == "." || d.name == "..") {
    throw Error("output", path + ": is a folder name, expected a file name for the output");
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      throw Error("output", path + ": is a folder, expected a file name for the output");
    }
    if (S_ISLNK(st.st_mode)) {
      throw Error("output", path +
                                ": is a symbolic link: refusing to replace it with a file (give "
                                "the path of the file it points to, or remove the link)");
    }
    if (!S_ISREG(st.st_mode)) {
      throw Error("output", path + ": is a " + file_type(st.st_mode) +
                                ": refusing to replace it (an output replaces only a regular "
                                "file)");
    }
    Registry& r = registry();
    std::unique_lock<std::mutex> lock(r.mutex, std::defer_lock);
    if (!locked) lock.lock();
    for (const ProtectedInput& in : r.inputs) {
      // Still the input: a removed input's inode number may have been given to a new file.
      struct stat now {};
      if (in.dev == st.st_dev && in.ino == st.st_ino && ::stat(in.path.c_str(), &now) == 0 &&
          now.st_dev == in.dev && now.st_ino == in.ino) {
        throw Error("output", path + ": is the input file " + in.path +
                                  ": refusing to overwrite an input (choose another output)");
      }
    }
    d.exists = true;
    d.mode = st.st_mode & 07777;
    d.uid = st.st_uid;
    d.gid = st.st_gid;
  } else if (const int err = errno; err != ENOENT) {
    throw Error("output", system_error_text(path, "cannot inspect the output path", err));
  }
  if (!check_folder) return d;
  struct stat ds {};
  if (::stat(d.dir.c_str(), &ds) != 0) {
    const int err = errno;
    throw Error("output", system_error_text(path, "cannot use the folder '" + d.dir + "'", err));
  }
  if (!S_ISDIR(ds.st_mode)) throw Error("output", path + ": '" + d.dir + "' is not a folder");
  if (::faccessat(AT_FDCWD, d.dir.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
    const int err = errno;
    throw Error("output",
                system_error_text(path, "cannot write in the folder '" + d.dir + "'", err));
  }
  return d;
}

// A stream buffer on a file descriptor that keeps the errno of the first failed write.
class FdBuf : public std::streambuf {
 public:
  FdBuf() { setp(buf_, buf_ + sizeof buf_); }
  void attach(int fd) { fd_ = fd; }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    if (error_ != 0) return false;
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    setp(buf_, buf_ + sizeof buf_);
    return true;
  }

  char buf_[1 << 16];
  int fd_ = -1;
  int error_ = 0;
};

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "signal " + std::to_string(sig);
  }
}

}  // namespace

std::string system_error_text(const std::string& path, const std::string& operation, int err) {
  return path + ": " + operation + ": " + std::strerror(err);
}

void protect_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.inputs.push_back({st.st_dev, st.st_ino, path});
}

void check_output_file(const std::string& path) { (void)inspect(path, true); }

void check_output_folder(const std::string& path) {
  if (path.empty()) throw Error("output", "an output folder name is empty");
  fs::path p(path);
  for (;;) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) {
        throw Error("output", p.string() == path
                                  ? path + ": is not a folder (expected a folder for the outputs)"
                                  : path + ": '" + p.string() + "' is not a folder");
      }
      if (::faccessat(AT_FDCWD, p.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
        const int err = errno;
        throw Error("output", system_error_text(
                                  path, "cannot write in the folder '" + p.string() + "'", err));
      }
      return;
    }
    if (const int err = errno; err != ENOENT) {
      throw Error("output", system_error_text(path, "cannot inspect '" + p.string() + "'", err));
    }
    // Not there yet: it will be created in its parent.
    fs::path parent = p.lexically_normal();
    if (parent.has_filename()) {
      parent = parent.parent_path();
    } else {
      parent = parent.parent_path().parent_path();  // "a/b/" names b
    }
    p = parent.empty() ? fs::path(".") : parent;
  }
}

struct OutputFile::Impl {
  std::string path, tmp;
  Destination dest;
  int fd = -1;
  bool finished = false, committed = false;
  FdBuf buf;
  std::ostream os{&buf};

  // `operation` is a literal, so that the caller's errno is read before anything allocates.
  [[noreturn]] void fail(const char* operation, int err) const {
    throw Error("output",
                system_error_text(path, std::string(operation) + " (temporary " + tmp + ")", err));
  }

  // Completes the temporary: the buffered text written, the replaced file's mode (and owner),
  // on disk (fsync), closed. Every step checked.
  void finish() {
    if (finished) return;
    os.flush();
    if (buf.error() != 0) fail("cannot write the output", buf.error());
    if (!os) fail("cannot write the output", EIO);
    if (dest.exists) {
      // As root, keep the replaced file's owner (a user's file stays theirs); chown first: it
      // clears the set-user-ID bits that fchmod then restores.
      if (::geteuid() == 0 && (dest.uid != ::geteuid() || dest.gid != ::getegid())) {
        if (::fchown(fd, dest.uid, dest.gid) != 0) fail("cannot keep the owner of the file", errno);
      }
      if (::fchmod(fd, dest.mode) != 0) fail("cannot keep the permissions of the file", errno);
    }
    if (::fsync(fd) != 0 && errno != EINVAL) fail("cannot write the output to disk", errno);
    const int rc = ::close(fd);
    fd = -1;
    if (rc != 0) fail("cannot close the output", errno);
    finished = true;
  }

  // The rename, with the registry's mutex held by the caller.
  void publish_locked() {
    (void)inspect(path, false, true);  // the destination may have changed since the check
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      throw Error("output", system_error_text(
                                path, "cannot rename the temporary " + tmp + " into place", err));
    }
    committed = true;
    forget_temporary(registry(), tmp);
  }
};

OutputFile::OutputFile(std::string path) : impl_(std::make_unique<Impl>()) {
  Impl& f = *impl_;
  f.path = std::move(path);
  f.dest = inspect(f.path, true);
  const std::string base =
      (fs::path(f.dest.dir) / ("." + f.dest.name + ".tmp." + std::to_string(::getpid()))).string();
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  // A stale temporary of another process with this PID (another PID namespace, or a killed
  // process whose PID came back) is not ours to remove: take the next free name.
  for (int k = 0;; ++k) {
    f.tmp = k == 0 ? base : base + "." + std::to_string(k);
    f.fd = ::open(f.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (f.fd >= 0) break;
    const int err = errno;
    if (err != EEXIST || k == 99) {
      throw Error("output",
                  system_error_text(f.path, "cannot create the temporary file " + f.tmp, err));
    }
  }
  r.temporaries.push_back(f.tmp);
  f.buf.attach(f.fd);
}

OutputFile::~OutputFile() {
  if (!impl_ || impl_->committed) return;
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (impl_->fd >= 0) ::close(impl_->fd);
  ::unlink(impl_->tmp.c_str());
  forget_temporary(r, impl_->tmp);
}

std::ostream& OutputFile::stream() { return impl_->os; }

void OutputFile::write(std::string_view text) {
  impl_->os.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!impl_->os) {
    impl_->fail("cannot write the output", impl_->buf.error() != 0 ? impl_->buf.error() : EIO);
  }
}

void OutputFile::commit() {
  impl_->finish();
  std::lock_guard<std::mutex> lock(registry().mutex);
  impl_->publish_locked();
}

const std::string& OutputFile::path() const { return impl_->path; }
const std::string& OutputFile::temporary_path() const { return impl_->tmp; }

OutputFile& OutputGroup::add(const std::string& path) {
  files_.push_back(std::make_unique<OutputFile>(path));
  return *files_.back();
}

void OutputGroup::finish() {
  for (const std::unique_ptr<OutputFile>& f : files_) f->impl_->finish();
}

void OutputGroup::commit() {
  for (const std::unique_ptr<OutputFile>& f : files_) f->impl_->finish();
  std::lock_guard<std::mutex> lock(registry().mutex);
  for (const std::unique_ptr<OutputFile>& f : files_) f->impl_->publish_locked();
}

void write_output_file(const std::string& path, std::string_view text) {
  OutputFile f(path);
  f.write(text);
  f.commit();
}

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

void write_stdout(std::string_view text) {
  std::cout.flush();  // anything printed before, in order
  std::fflush(stdout);
  if (!write_all(STDOUT_FILENO, text.data(), text.size())) {
    const int err = errno;
    throw Error("output", std::string("l1andi: standard output: write failed: ") +
                              std::strerror(err) + " (the output is incomplete)");
  }
}

namespace {
FdBuf* stdout_buf = nullptr;  // std::cout's buffer after guard_standard_streams()
}  // namespace

void guard_standard_streams() {
  // A closed standard descriptor would be reused by the first file opened (a temporary would
  // receive what is printed): hold 0, 1 and 2 on /dev/null opened the wrong way round, so that
  // using one still fails (EBADF) as it would have.
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
      const int n = ::open("/dev/null", fd == 0 ? O_WRONLY : O_RDONLY);
      if (n >= 0 && n != fd) {
        ::dup2(n, fd);
        ::close(n);
      }
    }
  }
  if (stdout_buf == nullptr) {
    stdout_buf = new FdBuf;  // never destroyed: std::cout flushes it at exit
    stdout_buf->attach(STDOUT_FILENO);
    std::cout.rdbuf(stdout_buf);
  }
}

int flush_stdout() {
  std::cout.flush();
  if (stdout_buf != nullptr && stdout_buf->error() != 0) return stdout_buf->error();
  if (std::cout.bad()) return -1;
  errno = 0;
  const int rc = std::fflush(stdout);
  const int err = errno;
  if (rc != 0) return err != 0 ? err : -1;
  if (std::ferror(stdout)) return -1;
  return 0;
}

void handle_interrupts(const char* program) {
  // Only the signals not ignored at the start are blocked and waited for: Linux keeps a blocked
  // signal pending even when its action is to ignore it, so blocking one that nohup (or a shell's
  // disown) ignores would make sigwait receive it and end the program.
  sigset_t set;
  sigemptyset(&set);
  int handled = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (sigaction(sig, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaddset(&set, sig);
    ++handled;
  }
  if (handled == 0) return;
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  const std::string prog = program;
  try {
    std::thread([set, prog] {
      int sig = 0;
      while (sigwait(&set, &sig) != 0) {
      }
      // Keeps the mutex until _exit: no temporary is created or renamed any more.
      Registry& r = registry();
      r.mutex.lock();
      for (const std::string& t : r.temporaries) ::unlink(t.c_str());
      const std::string text = prog + ": interrupted by " + signal_name(sig) +
                               ": temporary files removed, exit " + std::to_string(128 + sig) +
                               "\n";
      if (::write(STDERR_FILENO, text.data(), text.size()) < 0) {
        // nothing more can be said
      }
      ::_exit(128 + sig);
    }).detach();
  } catch (const std::exception&) {
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);  // no thread: the signals' default actions
  }
}

}  // namespace l1andi
