// hrimpact: simulate robot–forearm impacts, fit the models to experiments, judge safety.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/version.hpp"
#include "signals.hpp"
#include "sweep_dist.hpp"
#include "sweep_parts.hpp"

namespace {

int Run(int argc, char** argv) {
  using hrimpact::cli::PrintMessage;
  CLI::App app{
      "hrimpact — robot end-effector / human lower-arm impact models (PMLA and 2-DOF arm):\n"
      "simulation, parameter estimation, sweeps and ISO/TS 15066 safety verdicts."};
  app.require_subcommand(1);
  hrimpact::cli::SetCommandLine(argc, argv);
  app.set_version_flag("--version", std::string("hrimpact ") + hrimpact::kVersion);
  hrimpact::cli::RegisterAll(app);
  std::optional<hrimpact::cli::MpiJob> job;
  try {
    // Under an MPI launcher every rank joins the job and checks that all run the same
    // command before anything else: none may wait for a rank that does other work.
    job.emplace();
    job->AgreeOnCommand(std::vector<std::string>(argv + 1, argv + argc));
    // An option given an empty value (--params '') is a mistake, never "not given".
    for (int i = 1; i + 1 < argc; ++i) {
      const std::string_view flag = argv[i], value = argv[i + 1];
      if (flag.size() > 2 && flag.substr(0, 2) == "--" && value.empty())
        throw hrimpact::InputError(fmt::format("{}: empty value", flag));
    }
    for (int i = 1; i < argc; ++i) {
      const std::string_view arg = argv[i];
      if (arg.size() > 3 && arg.substr(0, 2) == "--" && arg.back() == '=')
        throw hrimpact::InputError(fmt::format("{}: empty value", arg.substr(0, arg.size() - 1)));
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (!hrimpact::cli::IsSecondaryRank())
      PrintMessage("", std::string(e.what()) + " (see --help)");
    return 2;
  } catch (const hrimpact::InputError& e) {
    if (!hrimpact::cli::IsSecondaryRank()) PrintMessage("", e.what());
    return 2;
  } catch (const hrimpact::cli::CliExit& e) {
    if (*e.what()) PrintMessage("", e.what());
    return e.code;
  } catch (const std::exception& e) {
    PrintMessage("internal error: ", e.what());
    return 4;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread starts. `rt` writes no file and ends on SIGINT/SIGTERM with its own
  // summary (its handler stops the tick loop), so it keeps the signals to itself.
  if (!(argc > 1 && std::string_view(argv[1]) == "rt")) hrimpact::cli::InstallSignalExit();
  return hrimpact::cli::FinishStdout(Run(argc, argv));
}
