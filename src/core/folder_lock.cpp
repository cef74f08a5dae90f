#include "l1andi/core/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "l1andi/core/error.hpp"

namespace l1andi {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// The holder's PID as written in the lock file ("unknown" when it has not written it yet).
std::string holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string pid;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid += buf[i];
  return pid.empty() ? "unknown" : pid;
}

}  // namespace

FolderLock::FolderLock(const std::string& folder)
    : path_((std::filesystem::path(folder) / ".lock").string()) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::path p(folder); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p.string());  // leaf first
    if (p == p.parent_path()) break;
  }
  try {
    fs::create_directories(folder, ec);
    if (ec) throw Error("output", folder + ": cannot create the folder: " + ec.message());
    lock(folder);
  } catch (...) {
    release();
    throw;
  }
}

void FolderLock::lock(const std::string& folder) {
  // Retry while the file we locked is no longer the one at path_ (its holder removed it between
  // our open and our flock); a handful of rounds at most, even under contention.
  for (int attempt = 0; fd_ < 0; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int e = errno;
      throw Error("output", path_ + ": cannot create the lock file: " + errno_text(e));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      if (e == EWOULDBLOCK) {
        const std::string pid = holder_pid(fd);
        ::close(fd);
        throw Error("output", folder + ": in use by another l1andi process (PID " + pid +
                                  ", lock file " + path_ +
                                  "): wait for it to end, or use another folder");
      }
      ::close(fd);
      if (e == EINTR) continue;
      throw Error("output", path_ + ": cannot lock the folder: " + errno_text(e));
    }
    struct stat locked {
    }, current{};
    if (::fstat(fd, &locked) == 0 && ::stat(path_.c_str(), &current) == 0 &&
        locked.st_dev == current.st_dev && locked.st_ino == current.st_ino) {
      fd_ = fd;
    } else {
      ::close(fd);
      if (attempt >= 100) {
        throw Error("output", path_ + ": cannot lock the folder: the lock file keeps changing");
      }
    }
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int e = errno;
    throw Error("output", path_ + ": cannot write the lock file: " + errno_text(e));
  }
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() {
  if (fd_ >= 0) {
    ::unlink(path_.c_str());  // before the unlock: see the header
    ::close(fd_);
    fd_ = -1;
  }
  for (const std::string& dir : created_) {
    if (::rmdir(dir.c_str()) != 0) break;  // not empty: the job wrote into it
  }
  created_.clear();
}

void refuse_if_locked(const std::string& folder, const std::string& purpose) {
  const std::string path = (std::filesystem::path(folder) / ".lock").string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // no lock file (no holder), or none that can be read: nothing to refuse
  int rc = 0;
  while ((rc = ::flock(fd, LOCK_SH | LOCK_NB)) != 0 && errno == EINTR) {
  }
  const int e = rc != 0 ? errno : 0;
  const std::string pid = holder_pid(fd);
  ::close(fd);  // releases the shared lock, if taken
  if (e == EWOULDBLOCK) {
    throw Error("output", folder + ": in use by another l1andi process (PID " + pid +
                              ", lock file " + path + "): " + purpose);
  }
}

}  // namespace l1andi
