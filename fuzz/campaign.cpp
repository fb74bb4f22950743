// libFuzzer target: the campaign file (LoadCampaign on DIR/campaign.toml + one CSV).
// Input: the campaign.toml text, optionally followed by "\n---\n" and the content of
// "e.csv" (the campaign may refer to it). Both are written to a private temp folder.
// Contract checked: InputError with a one-line message, or a campaign whose experiments
// have finite aligned times and channels of the same length as t.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "hrimpact/campaign.hpp"
#include "hrimpact/error.hpp"

namespace {
const std::filesystem::path& Dir() {
  static const std::filesystem::path d = [] {
    auto p = std::filesystem::temp_directory_path() /
             ("hrimpact_fuzz_campaign_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}
void Write(const std::filesystem::path& p, std::string_view s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const auto sep = all.find("\n---\n");
  const std::string_view toml = all.substr(0, sep);
  const std::string_view csv = sep == std::string_view::npos ? "" : all.substr(sep + 5);
  Write(Dir() / "campaign.toml", toml);
  Write(Dir() / "e.csv", csv);
  try {
    const hrimpact::Campaign c = hrimpact::LoadCampaign(Dir().string());
    for (const auto& e : c.experiments) {
      for (double t : e.t)
        if (!std::isfinite(t)) std::abort();
      for (const auto& q : e.q) {
        if (!q.empty() && q.size() != e.t.size()) std::abort();
        for (double v : q)
          if (!std::isfinite(v)) std::abort();
      }
    }
  } catch (const hrimpact::InputError& e) {
    if (std::string_view(e.what()).find('\n') != std::string_view::npos) std::abort();
  }
  return 0;
}
