// Registration of the subcommands beyond params/simulate. Each lives in its own
// apps/cmd_*.cpp file and is declared here (one line each).
#include "commands.hpp"

namespace hrimpact::cli {

void RegisterExtra(CLI::App& app) { (void)app; }

}  // namespace hrimpact::cli
