// libFuzzer target: parameter files (ParseParamText).
// Input: first byte selects the expected model (none, pmla, human), the rest is the file.
// Contract checked: InputError with a one-line message naming the source, or a valid
// parameter set that survives FormatParamFile -> ParseParamText unchanged.
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "hrimpact/error.hpp"
#include "hrimpact/params_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::optional<hrimpact::ModelKind> expected;
  if (data[0] % 3 == 1) expected = hrimpact::ModelKind::kPmla;
  if (data[0] % 3 == 2) expected = hrimpact::ModelKind::kHuman;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  hrimpact::ParamFile f;
  try {
    f = hrimpact::ParseParamText(text, "fuzz.toml", expected);
  } catch (const hrimpact::InputError& e) {
    const std::string_view msg = e.what();
    if (msg.substr(0, 9) != "fuzz.toml") std::abort();   // names the file
    if (msg.find('\n') != std::string_view::npos) std::abort();  // one line
    return 0;
  }
  if (!f.params.Validate().empty()) std::abort();
  // Round trip: what we write we must read back identically.
  const std::string again = hrimpact::FormatParamFile(f.params, f.bounds);
  const hrimpact::ParamFile g = hrimpact::ParseParamText(again, "roundtrip.toml");
  if (g.params.kind() != f.params.kind() || g.bounds != f.bounds) std::abort();
  for (std::size_t i = 0; i < f.params.size(); ++i)
    if (g.params.Get(i) != f.params.Get(i)) std::abort();
  return 0;
}
