// libFuzzer target: the CSV reader (ParseCsv, CsvTable::Column).
// Contract checked: InputError with a one-line message naming the source, or a table
// whose columns all have one value per row, and whose Column() either returns only
// finite values or throws InputError.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hrimpact/csv.hpp"
#include "hrimpact/error.hpp"

namespace {
void CheckMessage(const hrimpact::InputError& e) {
  const std::string_view msg = e.what();
  if (msg.substr(0, 8) != "fuzz.csv") std::abort();
  if (msg.find('\n') != std::string_view::npos) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hrimpact::CsvTable tab;
  try {
    tab = hrimpact::ParseCsv(text, "fuzz.csv");
  } catch (const hrimpact::InputError& e) {
    CheckMessage(e);
    return 0;
  }
  if (tab.columns.size() != tab.header.size()) std::abort();
  for (std::size_t c = 0; c < tab.header.size(); ++c) {
    if (tab.columns[c].size() != tab.rows()) std::abort();
    if (tab.Find(tab.header[c]) < 0) std::abort();
    try {
      for (double v : tab.Column(tab.header[c]))
        if (!std::isfinite(v)) std::abort();
    } catch (const hrimpact::InputError& e) {
      CheckMessage(e);
    }
    for (std::size_t r = 0; r < tab.rows(); ++r) {
      const auto p = tab.CellPlace(r, c);
      if (p.line < 1 || p.column < 1) std::abort();
    }
  }
  return 0;
}
