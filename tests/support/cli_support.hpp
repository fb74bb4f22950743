// Running the hrimpact CLI from tests: exit code, stdout, stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace hrimpact::testing {

struct CliResult {
  int code;
  std::string out, err;
};

/// Runs `hrimpact <args>` through the shell (args are shell words).
/// Runs a shell command line with its stdout and stderr captured. Redirections inside
/// `command` (`> /dev/full`, `> p.toml`) apply to it: the capture wraps the whole line.
inline CliResult RunShell(const std::string& command) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto out = dir / ("hrimpact_cli_out_" + tag), err = dir / ("hrimpact_cli_err_" + tag);
  const std::string cmd = "{ " + command + "\n} >" + out.string() + " 2>" + err.string();
  const int st = std::system(cmd.c_str());
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  CliResult r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Runs the CLI with `args` (shell syntax: quoting and redirections allowed).
inline CliResult RunCli(const std::string& args) {
  return RunShell(std::string(HRIMPACT_CLI) + " " + args);
}

/// A fresh empty folder for a test's files.
inline std::filesystem::path TempDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("hrimpact_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// Whether some process writes an unnamed file in `dir`: an output in progress, which has
/// no name until it is complete (an O_TMPFILE shows in /proc/PID/fd as
/// "DIR/#INODE (deleted)"). Files open under a name (a redirected stderr) do not count.
inline bool SomeoneWritesIn(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string prefix = fs::canonical(dir, ec).string() + "/";
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec_fd;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", ec_fd)) {
      std::error_code ec_link;
      const std::string target = fs::read_symlink(fd.path(), ec_link).string();
      const std::string_view unnamed = " (deleted)";
      if (!ec_link && target.rfind(prefix, 0) == 0 && target.size() > unnamed.size() &&
          target.compare(target.size() - unnamed.size(), unnamed.size(), unnamed) == 0)
        return true;
    }
  }
  return false;
}

}  // namespace hrimpact::testing
