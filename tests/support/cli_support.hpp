// Running the hrimpact CLI from tests: exit code, stdout, stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace hrimpact::testing
