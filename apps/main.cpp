// hrimpact: simulate robot–forearm impacts, fit the models to experiments, judge safety.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "hrimpact/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "hrimpact — robot end-effector / human lower-arm impact models (PMLA and 2-DOF arm):\n"
      "simulation, parameter estimation, sweeps and ISO/TS 15066 safety verdicts."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hrimpact 0.1.0");
  hrimpact::cli::RegisterParams(app);
  hrimpact::cli::RegisterSimulate(app);
  hrimpact::cli::RegisterExtra(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hrimpact: %s (see --help)\n", e.what());
    return 2;
  } catch (const hrimpact::InputError& e) {
    std::fprintf(stderr, "hrimpact: %s\n", e.what());
    return 2;
  } catch (const hrimpact::cli::CliExit& e) {
    if (*e.what()) std::fprintf(stderr, "hrimpact: %s\n", e.what());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrimpact: internal error: %s\n", e.what());
    return 4;
  }
  return 0;
}
