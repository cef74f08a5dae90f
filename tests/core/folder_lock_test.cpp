// The output-folder lock: a second holder is refused at once naming the first one's PID; the
// lock file holds the holder's PID and is removed on release; a stale file (holder gone) is
// taken over.
#include "l1andi/core/folder_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "l1andi/core/error.hpp"
#include "support/temp_dir.hpp"

namespace l1andi {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FolderLockTest : public testing::TempDirTest {};

TEST_F(FolderLockTest, ASecondHolderIsRefusedNamingTheFirstOnesPid) {
  const std::string folder = (dir_ / "out").string();
  const FolderLock held(folder);  // creates the folder
  EXPECT_EQ(read_text(dir_ / "out" / ".lock"), std::to_string(::getpid()) + "\n");
  try {
    const FolderLock second(folder);
    ADD_FAILURE() << "a second lock on the folder was granted";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "output");
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(folder + ": in use by another l1andi process (PID " +
                          std::to_string(::getpid()) + ", lock file " + held.path() + ")",
                      0),
              0u)
        << m;
  }
  // The refused attempt left the holder's lock and its file alone.
  EXPECT_EQ(read_text(dir_ / "out" / ".lock"), std::to_string(::getpid()) + "\n");
}

TEST_F(FolderLockTest, ReleaseRemovesTheLockFileAndTheFolderCanBeLockedAgain) {
  const std::string folder = (dir_ / "out").string();
  std::optional<FolderLock> first;
  first.emplace(folder);
  std::ofstream(dir_ / "out" / "result.txt") << "kept";
  first.reset();
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".lock"));
  EXPECT_EQ(read_text(dir_ / "out" / "result.txt"), "kept");
  const FolderLock again(folder);
  EXPECT_TRUE(fs::exists(dir_ / "out" / ".lock"));
}

// A job refused before writing anything (bad input) leaves no empty folder behind; folders that
// existed before the lock stay.
TEST_F(FolderLockTest, FoldersTheLockCreatedAreRemovedWhenStillEmpty) {
  std::optional<FolderLock> lock;
  lock.emplace((dir_ / "a" / "b").string());
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  lock.reset();
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  fs::create_directories(dir_ / "kept");
  lock.emplace((dir_ / "kept").string());
  lock.reset();
  EXPECT_TRUE(fs::is_directory(dir_ / "kept"));
}

// A killed holder leaves its file (the kernel drops the lock): the next holder takes it over.
TEST_F(FolderLockTest, AStaleLockFileIsTakenOver) {
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / ".lock") << "4194999\n";
  const FolderLock lock((dir_ / "out").string());
  EXPECT_EQ(read_text(dir_ / "out" / ".lock"), std::to_string(::getpid()) + "\n");
}

TEST_F(FolderLockTest, AFolderThatCannotBeCreatedIsAnOutputErrorNamingIt) {
  std::ofstream(dir_ / "file") << "x";  // a regular file where a parent folder should be
  const std::string folder = (dir_ / "file" / "out").string();
  try {
    const FolderLock lock(folder);
    ADD_FAILURE() << "locked a folder under a regular file";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "output");
    EXPECT_EQ(std::string(e.what()).rfind(folder + ": cannot create the folder: ", 0), 0u)
        << e.what();
  }
}

// A reader of a folder (merge reading a shard) is refused while a holder writes it, naming the
// holder's PID, and reads it otherwise: no lock file, a stale one, a released lock. It creates
// nothing in the folder.
TEST_F(FolderLockTest, AReaderIsRefusedOnlyWhileAHolderHasTheFolder) {
  const std::string folder = (dir_ / "shard").string();
  fs::create_directories(folder);
  EXPECT_NO_THROW(refuse_if_locked(folder, "wait"));
  EXPECT_FALSE(fs::exists(dir_ / "shard" / ".lock"));
  std::ofstream(dir_ / "shard" / ".lock") << "4194999\n";  // stale: no process holds it
  EXPECT_NO_THROW(refuse_if_locked(folder, "wait"));
  {
    const FolderLock held(folder);
    try {
      refuse_if_locked(folder, "wait for it to end");
      ADD_FAILURE() << "a folder held by a FolderLock was not refused";
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), "output");
      EXPECT_EQ(std::string(e.what()),
                folder + ": in use by another l1andi process (PID " + std::to_string(::getpid()) +
                    ", lock file " + held.path() + "): wait for it to end");
    }
  }
  EXPECT_NO_THROW(refuse_if_locked(folder, "wait"));
}

}  // namespace
}  // namespace l1andi
