// Files in and out: bounded reads, atomic single- and multi-file outputs, and the
// registry of temporary paths that a signal exit removes.
//
// Reads:  ReadFileBounded() opens without blocking (a FIFO with no writer is refused, not
//         waited on), accepts regular files only and stops at a size bound.
// Writes: WriteFileAtomic() / AtomicFile write to a temp file made with mkstemp
//         (O_CREAT|O_EXCL, mode 0600 until complete) in the target's folder and rename it
//         over the target when complete; OutputFolder builds a folder of files in a
//         fresh mkdtemp folder beside the target and swaps it in at the end
//         (renameat2 RENAME_EXCHANGE). An existing target that is not a regular file
//         (device, FIFO, socket, symbolic link, folder) is refused, never replaced.
//         "-" is standard output for the commands (cli::WriteOutput), not here.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace hrimpact {

/// Size bounds of the files the tool reads [bytes].
inline constexpr std::size_t kMaxSmallFileBytes = std::size_t{1} << 20;  ///< TOML, commands
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t{16} << 20;  ///< fit --json
inline constexpr std::size_t kMaxCsvFileBytes = std::size_t{512} << 20;  ///< measurements, sweeps

/// The whole content of `path`, which must be a regular file of at most `max_bytes`.
/// `what` names the expected content in messages ("a parameter file"). Throws InputError
/// "PATH: no such file" / "PATH: is a folder (expected WHAT)" / "PATH: is not a regular
/// file (a device, FIFO or socket; expected WHAT)" / "PATH: N bytes is too large for WHAT
/// (at most M MiB)" / "PATH: cannot be read (REASON)". Never blocks on a FIFO.
std::string ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string_view what);

/// A file too large to hold, read in pieces: the checks of ReadFileBounded (a regular
/// file, opened without blocking; messages name the path and `what`), without its bound.
class InputFile {
 public:
  InputFile(const std::string& path, std::string_view what);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  /// Up to `size` bytes into `buf`; 0 at the end of the file. Throws InputError on a
  /// read error.
  std::size_t Read(char* buf, std::size_t size);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// Writes `content` to `path` atomically (see AtomicFile). Throws InputError naming the
/// path on failure; the target is then as it was and no temp file remains.
void WriteFileAtomic(const std::string& path, std::string_view content);

/// A file written in pieces and published whole: the data go to an unnamed file in the
/// folder of `path` (O_TMPFILE; where the file system lacks it, a hidden temp file),
/// Commit() names it and renames it over `path`. Destroyed without Commit() (an
/// exception), at a signal exit or when the process is killed (SIGKILL too, with
/// O_TMPFILE), no file remains and `path` is as it was. Throws InputError.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void Write(std::string_view data);
  void Commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(const std::string& why);
  void WriteAll(const char* p, std::size_t n);
  bool LinkAnonymous();
  std::string path_, tmp_, dir_;
  int fd_ = -1;
  std::vector<char> buf_;
};

/// A folder of outputs published whole: files are written into a fresh folder beside
/// `dir` (mkdtemp, see path()); Commit() moves the entries of an existing `dir` that
/// the new folder lacks into it (files the tool did not write are kept) and exchanges
/// the two folders in one step, then removes the old one. Without Commit() the temp
/// folder is removed. `flag` names the option in messages. Throws InputError.
class OutputFolder {
 public:
  OutputFolder(const std::string& dir, std::string_view flag);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  /// The temp folder to write into.
  const std::string& path() const { return tmp_; }
  /// The final folder.
  const std::string& target() const { return dir_; }
  void Commit();

 private:
  std::string dir_, tmp_, flag_;
  bool committed_ = false;
};

/// Checks an output path before any work, as AtomicFile will when it writes: its folder
/// exists, its name fits the file system (NAME_MAX, PATH_MAX), and an existing target is
/// a regular file (not a folder, device, FIFO, socket or link). Throws InputError
/// "FLAG PATH: reason"; "-" (standard output) passes. For commands that write only after
/// long work (AtomicFile checks the same when it is made).
void CheckOutputPath(const std::string& output, std::string_view flag);

/// Refuses (InputError "FLAG PATH: is also an input (INPUT); give another output") an
/// output path that names the same file (device and inode) as one of `inputs` (a hard or
/// symbolic link to one too). Empty or "-": nothing to check.
void RefuseOutputIsInput(const std::string& output, std::string_view flag,
                         const std::vector<std::string>& inputs);

/// A lock file created with O_EXCL: of two processes that create the same path, exactly
/// one holds it (held()). Removed by the destructor and at a signal exit (a SIGKILL
/// leaves it behind). Throws InputError when it cannot be created for another reason
/// than existing already.
class LockFile {
 public:
  explicit LockFile(const std::string& path);
  ~LockFile();
  LockFile(const LockFile&) = delete;
  LockFile& operator=(const LockFile&) = delete;
  bool held() const { return !path_.empty(); }

 private:
  std::string path_;
};

/// Temporary paths owned by this process, removed at a signal exit.
namespace temps {
/// Held while a temp path is registered, published (renamed) or removed: a signal
/// exit takes it too, so a commit is either done or not started when the process ends.
std::mutex& Mutex();
/// Registers / forgets a temp file or folder (callers hold Mutex()).
void Add(const std::string& path);
void Forget(const std::string& path);
/// Child processes to terminate at a signal exit (gnuplot).
void AddChild(pid_t pid);
void ForgetChild(pid_t pid);
/// Terminates the children and removes every registered path (folders recursively).
/// Called by the signal exit with Mutex() held; never returns the lock.
void RemoveAllLocked();
}  // namespace temps

}  // namespace hrimpact
