// Subcommands of the hrimpact tool. Each Register* adds one subcommand to the app and
// sets its callback; callbacks throw hrimpact::InputError for bad input (exit 2) and
// CliExit for other outcomes with an exit code.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace hrimpact::cli {

/// Ends the program with `code` after printing `message` (if any) to stderr.
struct CliExit : std::runtime_error {
  CliExit(int c, const std::string& m) : std::runtime_error(m), code(c) {}
  int code;
};

void RegisterParams(CLI::App& app);    // hrimpact params
void RegisterSimulate(CLI::App& app);  // hrimpact simulate
void RegisterExtra(CLI::App& app);     // every further subcommand (see extra.cpp)

}  // namespace hrimpact::cli
