// libFuzzer target: the unit parser (ParseLength, ParseNumber).
// Input: first byte selects the function / expected unit, the rest is the text.
// Contract checked: either InputError, or a finite value (ParseLength: the number times
// 1, 1e-2 or 1e-3). Any other exception or a sanitizer report is a crash.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hrimpact/error.hpp"
#include "hrimpact/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static constexpr std::string_view kUnits[] = {"", "m/s^2", "m/s", "s", "N/m", "kg m^2", "1"};
  const unsigned sel = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    double v;
    if (sel % 2 == 0) {
      v = hrimpact::ParseLength(text, "--depth");
    } else {
      v = hrimpact::ParseNumber(text, "--decel", kUnits[(sel / 2) % std::size(kUnits)]);
    }
    if (!std::isfinite(v)) std::abort();  // parsers promise finite values
  } catch (const hrimpact::InputError& e) {
    if (std::string_view(e.what()).empty()) std::abort();  // messages must say something
  }
  return 0;
}
