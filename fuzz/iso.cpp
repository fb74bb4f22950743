// libFuzzer target: the ISO/TS 15066 body-model data file (ParseIsoText).
// Contract checked: InputError with a one-line message, or data whose regions all have
// finite positive limits and at least one site.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hrimpact/error.hpp"
#include "hrimpact/iso.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hrimpact::IsoData iso = hrimpact::ParseIsoText(text, "fuzz.toml");
    for (const auto& r : iso.regions) {
      if (!(std::isfinite(r.force_qs) && r.force_qs > 0)) std::abort();
      if (!(std::isfinite(r.stiffness) && r.stiffness > 0)) std::abort();
      if (!(std::isfinite(r.mass) && r.mass > 0)) std::abort();
      if (r.sites.empty()) std::abort();
      for (const auto& s : r.sites)
        if (!(std::isfinite(s.pressure_qs) && s.pressure_qs > 0)) std::abort();
      (void)iso.Region(r.id);
    }
  } catch (const hrimpact::InputError& e) {
    if (std::string_view(e.what()).find('\n') != std::string_view::npos) std::abort();
  }
  return 0;
}
