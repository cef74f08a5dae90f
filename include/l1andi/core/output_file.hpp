#pragma once
// Output files and the process's interruptions (README "Error policy", "Files"). Every file the
// program writes goes through OutputFile:
//  - the destination is checked first: a new name in an existing folder, or a regular file, which
//    is replaced keeping its permission bits (and, as root, its owner). A folder, a symbolic link,
//    a device, a FIFO or a socket is refused, and so is a file this process read as input (the
//    same device and inode under any spelling of its path: protect_input_file);
//  - the content goes to a temporary `.NAME.tmp.PID` in the same folder; every write, the flush,
//    the fsync and the close are checked, and the temporary is renamed over the destination only
//    when complete, so a reader never sees half a file. An OutputFile that is not committed (an
//    exception, an error) removes its temporary;
//  - with handle_interrupts(), SIGINT, SIGTERM and SIGHUP remove every temporary not yet renamed
//    and end the process with 128 + the signal's number (130, 143, 129); an OutputGroup renames
//    its files as one unit: such a signal waits until all of them are in place.
// Every system error names the file, the operation and strerror(errno): Error("output", "PATH:
// OPERATION: REASON"), which the CLI reports as bad usage (exit 2).
#include <sys/types.h>

#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace l1andi {

/// "PATH: OPERATION: strerror(err)" — the text of every system error about a file.
std::string system_error_text(const std::string& path, const std::string& operation, int err);

/// Records `path` as an input of this process, by device and inode: no OutputFile replaces it,
/// whatever the spelling of the output's path (another relative path, a hard link), as long as
/// `path` still names that file (a removed input's inode number may be reused). A path that
/// cannot be inspected is ignored (reading it will fail and say why).
void protect_input_file(const std::string& path);

/// Checks that an output file may be written at `path`, before any work: the name is not empty
/// and does not end in '/', its folder exists and may be written in, and `path` either does not
/// exist or is a regular file that is not a protected input. Throws Error("output", …) naming the
/// path and the reason otherwise.
void check_output_file(const std::string& path);

/// Checks that `path` is a folder the program may write in, or does not exist yet (then the
/// nearest existing ancestor must be a folder that may be written in). A symbolic link to a
/// folder is a folder here. Throws Error("output", …) otherwise.
void check_output_folder(const std::string& path);

/// One output file, written to its temporary and renamed into place by commit().
class OutputFile {
 public:
  /// Checks the destination (check_output_file) and creates the temporary.
  explicit OutputFile(std::string path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Removes the temporary unless committed.
  ~OutputFile();

  /// The temporary's stream. A failed write leaves the stream bad; commit() then throws with the
  /// errno of the failure.
  std::ostream& stream();
  /// Writes `text`, throwing at once (with errno) if the write fails.
  void write(std::string_view text);
  /// Completes the temporary and renames it over the destination.
  void commit();

  const std::string& path() const;
  const std::string& temporary_path() const;

  struct Impl;

 private:
  friend class OutputGroup;
  std::unique_ptr<Impl> impl_;
};

/// Files published as one unit: each is written to its temporary; commit() completes every one
/// and then renames all of them while interruptions wait, so SIGINT, SIGTERM or SIGHUP never
/// leaves some of them renamed and the others not (a SIGKILL still can: a reader that must know
/// uses a manifest written last). If anything fails before the renames, no file is replaced.
class OutputGroup {
 public:
  /// Adds an output (checked and created as by OutputFile). A path may be added more than once
  /// (each has its own temporary): its versions are renamed in the order of add(), so the last
  /// one stays, e.g. a manifest that withdraws a claim before the files change and makes the new
  /// claim after them, all within one commit.
  OutputFile& add(const std::string& path);
  /// Completes every temporary (flush, mode, fsync, close), renaming none: what remains to do
  /// after it is quick, e.g. before writing a manifest that must come just before the renames.
  void finish();
  /// finish(), then every rename, in the order of add().
  void commit();
  bool empty() const { return files_.empty(); }

 private:
  std::vector<std::unique_ptr<OutputFile>> files_;
};

/// Writes all of `n` bytes to the file descriptor (EINTR and short writes retried); false with
/// errno set on failure (EIO for a write that wrote nothing).
bool write_all(int fd, const char* p, std::size_t n);

/// Writes `text` to `path` through an OutputFile.
void write_output_file(const std::string& path, std::string_view text);

/// Writes `text` to standard output (file descriptor 1), every byte, or throws Error("output",
/// "l1andi: standard output: write failed: REASON").
void write_stdout(std::string_view text);

/// Makes standard output's failures visible: std::cout writes to file descriptor 1 through a
/// buffer that keeps the errno of the first failed write (flush_stdout reports it), and a closed
/// descriptor 0, 1 or 2 is held on /dev/null opened the wrong way round, so that the first file
/// opened cannot take its number (and receive what is printed) while using it still fails. Call
/// it first in main().
void guard_standard_streams();

/// Flushes std::cout and C's stdout; returns 0 if everything printed reached file descriptor 1,
/// else the errno of the first failure, or -1 if that is not known.
int flush_stdout();

/// Makes SIGINT, SIGTERM and SIGHUP end the program cleanly. Call it first in main(), before any
/// thread starts (every thread inherits the blocked signals): a thread waits for them (sigwait)
/// and, on one, removes every temporary of an OutputFile not yet committed, prints "PROGRAM:
/// interrupted by SIGNAME: temporary files removed, exit CODE" on stderr and ends the process
/// with 128 + the signal's number. A signal ignored when the program starts (nohup, a background
/// job) stays ignored.
void handle_interrupts(const char* program);

}  // namespace l1andi
