// Per-model simulation entry points (private).
#pragma once

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

void SimulatePmla(const PmlaParams& p, const PmlaConstants& k, const Scenario& sc,
                  const SimOptions& opt, SimResult& res);
void SimulateHuman(const HumanParams& p, const HumanConstants& k, const Scenario& sc,
                   const SimOptions& opt, SimResult& res);

}  // namespace hrimpact::detail
