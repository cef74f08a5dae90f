#pragma once
// An exclusive lock on an output folder for the whole of a job, so that two processes never
// write one folder at once (a `--resume` beside a running campaign would duplicate its runs).
//
// The lock is flock(2) on the file FOLDER/.lock, which holds the holder's PID (decimal, one
// line) for the message a refused process prints. The kernel releases it when the holder ends,
// however it ends; a lock file left by a killed holder is taken over (its PID is stale). A
// holder that ends normally removes the file (while still holding the lock; a process that
// opened the old file then finds it replaced or gone and opens the current one).
// Folders the lock created are removed again on release when they are still empty, so a job
// refused for bad input leaves no empty output folder behind. flock locks belong to open files,
// not processes: a second FolderLock on the same folder in the same process is refused as well.
#include <string>
#include <vector>

namespace l1andi {

class FolderLock {
 public:
  /// Creates `folder` (and its parents) when missing and locks it. Throws Error("output", …):
  /// "FOLDER: in use by another l1andi process (PID n, lock file FOLDER/.lock) …" when another
  /// holds it (at once, no waiting), or naming the operation and strerror(errno) when the
  /// folder or the lock file cannot be created.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The lock file's path (FOLDER/.lock).
  const std::string& path() const { return path_; }

 private:
  void lock(const std::string& folder);
  void release();

  std::string path_;
  int fd_ = -1;
  std::vector<std::string> created_;  ///< folders this lock created, leaf first
};

/// For a folder about to be read that another job may still be writing (merge reads shard
/// folders): throws Error("output", "FOLDER: in use by another l1andi process (PID n, …)") when a
/// FolderLock holds it at this moment, else returns. It takes no lock and creates nothing, so a
/// read-only folder can be read; a folder with no lock file has no holder. It is a check at one
/// moment: the reader still checks what it reads (a shard's runs against its header).
void refuse_if_locked(const std::string& folder, const std::string& purpose);

}  // namespace l1andi
