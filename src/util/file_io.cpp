// Bounded reads, atomic outputs and the temp-path registry (hrimpact/util/file_io.hpp).
#include "hrimpact/util/file_io.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "hrimpact/core/error.hpp"
#include "util/message_text.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;

std::string Shown(const std::string& path) { return detail::ShownInMessage(path, 200, true); }

std::string MiB(std::size_t bytes) {
  return bytes % (std::size_t{1} << 20) == 0 ? fmt::format("{} MiB", bytes >> 20)
                                             : fmt::format("{} bytes", bytes);
}

// The file type in words, for refusals.
const char* TypeName(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISLNK(m)) return "a symbolic link";
  return "not a regular file";
}

mode_t Umask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

struct Registry {
  std::mutex mutex;
  std::set<std::string> paths;
  std::set<pid_t> children;
};
Registry& Reg() {
  static Registry* r = new Registry;  // never destroyed: a signal exit may use it late
  return *r;
}

// A name the file system cannot hold is refused before anything is written (the
// rename at the end would fail only after all the work).
void CheckNameLength(const std::string& path, const std::string& name, const fs::path& dir) {
  if (path.size() >= PATH_MAX)
    throw InputError(fmt::format("{}: the path is {} bytes long, the system allows {}", Shown(path),
                                 path.size(), PATH_MAX - 1));
  const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t max_name = limit > 0 ? static_cast<std::size_t>(limit) : NAME_MAX;
  if (name.size() > max_name)
    throw InputError(fmt::format("{}: the file name is {} bytes long, the file system allows {}",
                                 Shown(path), name.size(), max_name));
}

// A regular file opened for reading without blocking: a FIFO with no writer, a device
// or a folder is refused by what it is, never waited on. `what` names the expected
// content.
int OpenRegular(const std::string& path, std::string_view what) {
  if (path.empty()) throw InputError(fmt::format("{}: empty path", what));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR)
      throw InputError(fmt::format("{}: no such file", Shown(path)));
    throw InputError(fmt::format("{}: cannot be read ({})", Shown(path), std::strerror(errno)));
  }
  if (S_ISDIR(st.st_mode))
    throw InputError(fmt::format("{}: is a folder (expected {})", Shown(path), what));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format("{}: is {}, not a regular file (expected {})", Shown(path),
                                 TypeName(st.st_mode), what));
  // O_NONBLOCK: should the path have become a FIFO since the check, open() does not wait.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw InputError(fmt::format("{}: cannot be read ({})", Shown(path), std::strerror(errno)));
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(fmt::format("{}: not a regular file (expected {})", Shown(path), what));
  }
  return fd;
}

// The folder an output goes into, checked; and the target's state (refuses what may not
// be replaced). Returns the target's mode when it exists, 0 otherwise.
mode_t CheckTarget(const std::string& path, fs::path& dir) {
  if (path.empty()) throw InputError("output file: empty path");
  const fs::path target(path);
  dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!target.has_filename())
    throw InputError(fmt::format("{}: expected a file name to write, not a folder", Shown(path)));
  CheckNameLength(path, target.filename().string(), dir);
  if (!fs::is_directory(dir, ec))
    throw InputError(
        fmt::format("{}: folder '{}' does not exist", Shown(path), Shown(dir.string())));
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return 0;
  if (S_ISDIR(st.st_mode))
    throw InputError(fmt::format("{}: is a folder (expected a file name to write)", Shown(path)));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format(
        "{}: is {}, not a regular file: not replaced (write to standard output with '-')",
        Shown(path), TypeName(st.st_mode)));
  return st.st_mode & 07777;
}

}  // namespace

std::string ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string_view what) {
  const int fd = OpenRegular(path, what);
  struct stat st {};
  std::string text;
  try {
    if (::fstat(fd, &st) != 0)
      throw InputError(fmt::format("{}: cannot be read ({})", Shown(path), std::strerror(errno)));
    if (static_cast<std::size_t>(st.st_size) > max_bytes)
      throw InputError(fmt::format("{}: {} bytes is too large for {} (at most {})", Shown(path),
                                   st.st_size, what, MiB(max_bytes)));
    text.resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    for (;;) {
      if (got == text.size()) {
        if (text.size() > max_bytes)
          throw InputError(fmt::format("{}: more than {} is too large for {}", Shown(path),
                                       MiB(max_bytes), what));
        text.resize(std::min(max_bytes + 1, std::max<std::size_t>(got * 2, 65536)));
      }
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw InputError(fmt::format("{}: read error ({})", Shown(path), std::strerror(errno)));
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    text.resize(got);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

// ---- InputFile -------------------------------------------------------------------------

InputFile::InputFile(const std::string& path, std::string_view what)
    : path_(path), fd_(OpenRegular(path, what)) {}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t InputFile::Read(char* buf, std::size_t size) {
  for (;;) {
    const ssize_t n = ::read(fd_, buf, size);
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno != EINTR)
      throw InputError(fmt::format("{}: read error ({})", Shown(path_), std::strerror(errno)));
  }
}

// ---- AtomicFile ------------------------------------------------------------------------

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  fs::path dir;
  const mode_t old_mode = CheckTarget(path, dir);
  const mode_t mode = old_mode ? old_mode : (0666 & ~Umask());
  // First choice: an unnamed file in the target's folder (O_TMPFILE). It has no name
  // until Commit() links it, so a process killed by any signal, SIGKILL included, leaves
  // nothing behind: the kernel frees it with the last descriptor.
#ifdef O_TMPFILE
  fd_ = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, mode);
  if (fd_ >= 0) {
    dir_ = dir.string();
    ::fchmod(fd_, mode);  // O_TMPFILE's mode is filtered by the umask; keep the old one
    return;
  }
#endif
  // A file system without O_TMPFILE: a named temp file, removed at exit or signal.
  // The temp name: hidden, the target's name (cut to fit NAME_MAX), random suffix.
  std::string name = fs::path(path).filename().string().substr(0, 200);
  std::string tmpl = (dir / ("." + name + ".tmp.XXXXXX")).string();
  std::lock_guard<std::mutex> lock(temps::Mutex());
  fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);  // O_CREAT|O_EXCL: never follows a planted link
  if (fd_ < 0)
    throw InputError(fmt::format("{}: cannot write in folder '{}' ({})", Shown(path),
                                 Shown(dir.string()), std::strerror(errno)));
  tmp_ = tmpl;
  temps::Add(tmp_);
  ::fchmod(fd_, mode);
}

// Gives the unnamed file a hidden temp name beside the target (linkat of its /proc
// descriptor, which needs no privilege), so that Commit() can rename it into place.
// The name exists only between this call and that rename.
bool AtomicFile::LinkAnonymous() {
  const std::string proc = fmt::format("/proc/self/fd/{}", fd_);
  const std::string name = fs::path(path_).filename().string().substr(0, 200);
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device random;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string suffix(8, 'x');
    for (char& c : suffix) c = kAlphabet[random() % (sizeof kAlphabet - 1)];
    const std::string tmpl = (fs::path(dir_) / ("." + name + ".tmp." + suffix)).string();
    std::lock_guard<std::mutex> lock(temps::Mutex());
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmpl.c_str(), AT_SYMLINK_FOLLOW) == 0) {
      tmp_ = tmpl;
      temps::Add(tmp_);
      return true;
    }
    if (errno != EEXIST) return false;
  }
  return false;
}

AtomicFile::~AtomicFile() {
  if (fd_ < 0 && tmp_.empty()) return;
  std::lock_guard<std::mutex> lock(temps::Mutex());
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) {
    ::unlink(tmp_.c_str());
    temps::Forget(tmp_);
  }
}

void AtomicFile::Fail(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(temps::Mutex());
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!tmp_.empty()) {
      ::unlink(tmp_.c_str());
      temps::Forget(tmp_);
      tmp_.clear();
    }
  }
  throw InputError(fmt::format("{}: {}", Shown(path_), why));
}

void AtomicFile::WriteAll(const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) Fail(fmt::format("write failed ({})", std::strerror(errno)));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void AtomicFile::Write(std::string_view data) {
  constexpr std::size_t kBuffer = 1 << 16;
  if (fd_ < 0) return;
  if (buf_.size() + data.size() > kBuffer) {
    WriteAll(buf_.data(), buf_.size());
    buf_.clear();
  }
  if (data.size() >= kBuffer)
    WriteAll(data.data(), data.size());
  else
    buf_.insert(buf_.end(), data.begin(), data.end());
}

void AtomicFile::Commit() {
  if (fd_ < 0) return;
  WriteAll(buf_.data(), buf_.size());
  buf_.clear();
  if (tmp_.empty() && !LinkAnonymous())
    Fail(fmt::format("cannot name the new file in folder '{}' ({})", Shown(dir_),
                     std::strerror(errno)));
  if (::close(fd_) != 0) {
    fd_ = -1;
    Fail(fmt::format("write failed ({})", std::strerror(errno)));
  }
  fd_ = -1;
  std::lock_guard<std::mutex> lock(temps::Mutex());
  // Checked again: the target may have been replaced by something else meanwhile.
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    ::unlink(tmp_.c_str());
    temps::Forget(tmp_);
    tmp_.clear();
    throw InputError(fmt::format("{}: is {}, not a regular file: not replaced", Shown(path_),
                                 TypeName(st.st_mode)));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    temps::Forget(tmp_);
    tmp_.clear();
    throw InputError(fmt::format("{}: cannot replace file ({})", Shown(path_), std::strerror(err)));
  }
  temps::Forget(tmp_);
  tmp_.clear();
}

void WriteFileAtomic(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.Write(content);
  f.Commit();
}

// ---- OutputFolder ----------------------------------------------------------------------

OutputFolder::OutputFolder(const std::string& dir, std::string_view flag) : dir_(dir), flag_(flag) {
  if (dir.empty()) throw InputError(fmt::format("{}: empty path", flag));
  fs::path target = fs::path(dir).lexically_normal();
  if (target.has_filename() == false && target.has_parent_path()) target = target.parent_path();
  std::error_code ec;
  // A relative path needs the current folder, which may have been removed meanwhile.
  const fs::path absolute = fs::absolute(target, ec);
  if (ec)
    throw InputError(
        fmt::format("{} {}: cannot make an absolute path ({})", flag, Shown(dir), ec.message()));
  const fs::path canon = fs::weakly_canonical(absolute, ec);
  const fs::path cwd = fs::current_path(ec);
  if (canon == canon.root_path() || (!ec && cwd.string().rfind(canon.string(), 0) == 0 &&
                                     (cwd == canon || cwd.string()[canon.string().size()] == '/')))
    throw InputError(
        fmt::format("{} {}: is the current folder or one of its parents (give a "
                    "folder of its own)",
                    flag, Shown(dir)));
  dir_ = canon.string();
  try {
    CheckNameLength(dir_, canon.filename().string(), canon.parent_path());
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} {}", flag, e.what()));
  }
  struct stat st {};
  if (::lstat(dir_.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw InputError(fmt::format("{} {}: is {}, not a folder", flag, Shown(dir),
                                 S_ISREG(st.st_mode) ? "a file" : TypeName(st.st_mode)));
  const fs::path parent = canon.parent_path();
  if (!fs::is_directory(parent, ec) && (!fs::create_directories(parent, ec) || ec))
    throw InputError(fmt::format("{} {}: cannot create folder '{}' ({})", flag, Shown(dir),
                                 Shown(parent.string()), ec.message()));
  std::string tmpl =
      (parent / ("." + canon.filename().string().substr(0, 200) + ".tmp.XXXXXX")).string();
  std::lock_guard<std::mutex> lock(temps::Mutex());
  if (!::mkdtemp(tmpl.data()))
    throw InputError(fmt::format("{} {}: cannot create a folder in '{}' ({})", flag, Shown(dir),
                                 Shown(parent.string()), std::strerror(errno)));
  ::chmod(tmpl.c_str(), 0777 & ~Umask());
  tmp_ = tmpl;
  temps::Add(tmp_);
}

OutputFolder::~OutputFolder() {
  if (committed_ || tmp_.empty()) return;
  std::lock_guard<std::mutex> lock(temps::Mutex());
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  temps::Forget(tmp_);
}

void OutputFolder::Commit() {
  std::lock_guard<std::mutex> lock(temps::Mutex());
  std::error_code ec;
  auto fail = [&](const std::string& why) {
    throw InputError(fmt::format("{} {}: {}", flag_, Shown(dir_), why));
  };
  if (!fs::exists(fs::symlink_status(dir_, ec))) {
    if (::rename(tmp_.c_str(), dir_.c_str()) != 0)
      fail(fmt::format("cannot create ({})", std::strerror(errno)));
    temps::Forget(tmp_);
    committed_ = true;
    return;
  }
  // Entries of the old folder that the new one lacks come along (the user's own files).
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const fs::path to = fs::path(tmp_) / e.path().filename();
    if (fs::exists(fs::symlink_status(to, ec))) {
      // A sub-folder both have (figures/): keep the old one's extra files.
      if (e.is_directory(ec) && !e.is_symlink(ec) && fs::is_directory(to, ec))
        for (const fs::directory_entry& f : fs::directory_iterator(e.path(), ec)) {
          const fs::path t2 = to / f.path().filename();
          if (!fs::exists(fs::symlink_status(t2, ec))) fs::rename(f.path(), t2, ec);
        }
      continue;
    }
    fs::rename(e.path(), to, ec);
  }
#ifdef RENAME_EXCHANGE
  const bool exchanged =
      ::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) == 0;
#else
  const bool exchanged = false;  // no renameat2 (the WebAssembly build's C library)
#endif
  if (!exchanged) {
    // No atomic exchange on this file system: two renames (the lock keeps a signal out).
    const std::string old = tmp_ + ".old";
    if (::rename(dir_.c_str(), old.c_str()) != 0)
      fail(fmt::format("cannot replace ({})", std::strerror(errno)));
    if (::rename(tmp_.c_str(), dir_.c_str()) != 0) {
      const int err = errno;
      ::rename(old.c_str(), dir_.c_str());
      fail(fmt::format("cannot replace ({})", std::strerror(err)));
    }
    fs::remove_all(old, ec);
  } else {
    fs::remove_all(tmp_, ec);  // now the old folder
  }
  temps::Forget(tmp_);
  committed_ = true;
}

// ---- output = input ---------------------------------------------------------------------

void CheckOutputPath(const std::string& output, std::string_view flag) {
  if (output == "-") return;
  fs::path dir;
  try {
    CheckTarget(output, dir);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} {}", flag, e.what()));
  }
}

void RefuseOutputIsInput(const std::string& output, std::string_view flag,
                         const std::vector<std::string>& inputs) {
  if (output.empty() || output == "-") return;
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0) return;  // a new file is no input
  for (const std::string& in : inputs) {
    struct stat st {};
    if (in.empty() || ::stat(in.c_str(), &st) != 0) continue;
    if (st.st_dev == out.st_dev && st.st_ino == out.st_ino)
      throw InputError(fmt::format("{} {}: is also an input ({}); give another output", flag,
                                   Shown(output), Shown(in)));
  }
}

// ---- LockFile ----------------------------------------------------------------------------

LockFile::LockFile(const std::string& path) {
  std::lock_guard<std::mutex> lock(temps::Mutex());
  // O_EXCL: of two processes creating it, exactly one succeeds.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return;
    throw InputError(fmt::format("{}: cannot create ({})", Shown(path), std::strerror(errno)));
  }
  ::close(fd);
  path_ = path;
  temps::Add(path_);
}

LockFile::~LockFile() {
  if (path_.empty()) return;
  std::lock_guard<std::mutex> lock(temps::Mutex());
  ::unlink(path_.c_str());
  temps::Forget(path_);
}

// ---- registry ----------------------------------------------------------------------------

namespace temps {
std::mutex& Mutex() { return Reg().mutex; }
void Add(const std::string& path) { Reg().paths.insert(path); }
void Forget(const std::string& path) { Reg().paths.erase(path); }
void AddChild(pid_t pid) {
  std::lock_guard<std::mutex> lock(Mutex());
  Reg().children.insert(pid);
}
void ForgetChild(pid_t pid) {
  std::lock_guard<std::mutex> lock(Mutex());
  Reg().children.erase(pid);
}
void RemoveAllLocked() {
  for (pid_t p : Reg().children) ::kill(p, SIGTERM);
  std::error_code ec;
  for (const std::string& p : Reg().paths) fs::remove_all(p, ec);
  Reg().paths.clear();
}
}  // namespace temps

}  // namespace hrimpact
