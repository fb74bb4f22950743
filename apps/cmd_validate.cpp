// hrimpact validate — placeholder until its issue lands (replaced by the real command).
#include "commands.hpp"

namespace hrimpact::cli {

void RegisterValidate(CLI::App& app) { (void)app; }

}  // namespace hrimpact::cli
