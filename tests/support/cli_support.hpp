// Running the hrimpact CLI from tests: exit code, stdout, stderr (and the file helpers).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "test_files.hpp"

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
  CliResult r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, Slurp(out), Slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Runs the CLI with `args` (shell syntax: quoting and redirections allowed).
inline CliResult RunCli(const std::string& args) {
  return RunShell(std::string(HRIMPACT_CLI) + " " + args);
}

/// Whether some process writes an unnamed file in `dir`: an output in progress, which has
/// no name until it is complete (an O_TMPFILE shows in /proc/PID/fd as
/// "DIR/#INODE (deleted)"). Files open under a name (a redirected stderr) do not count.
/// `only` > 0: that process alone (a child another run left behind, e.g. a gnuplot of a
/// killed report, must not pass for the run being watched).
inline bool SomeoneWritesIn(const std::filesystem::path& dir, pid_t only = 0) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string prefix = fs::canonical(dir, ec).string() + "/";
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (only > 0 && pid != std::to_string(only)) continue;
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
