// The bad-input battery, ISO/TS 15066 body-model data: each case one defect of the file.
#include <gtest/gtest.h>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {

std::vector<BadCase> IsoCases() {
  return {
      {"IsoMissing", Nothing, kSweepIso, {"iso.toml: no such file"}},
      {"IsoFolder",
       [](const fs::path& d) { fs::create_directories(d / "iso.toml"); },
       kSweepIso,
       {"iso.toml: is a folder"}},
      {"IsoEmpty", Iso(""), kSweepIso, {"iso.toml:1:1: missing key 'standard'"}},
      {"IsoNegativeForce",
       Iso(Replace(kIso, "force_qs = 160.0", "force_qs = -160")),
       kSweepIso,
       {"iso.toml:5:12: force_qs must be a finite number > 0"}},
      {"IsoNaNForce",
       Iso(Replace(kIso, "force_qs = 160.0", "force_qs = nan")),
       kSweepIso,
       {"iso.toml:5:12: force_qs must be a finite number > 0"}},
      {"IsoZeroStiffness",
       Iso(Replace(kIso, "stiffness = 40.0", "stiffness = 0")),
       kSweepIso,
       {"iso.toml:6:13: stiffness must be a finite number > 0"}},
      {"IsoTextMass",
       Iso(Replace(kIso, "mass = 2.0", "mass = \"heavy\"")),
       kSweepIso,
       {"iso.toml:7:8: mass must be a number"}},
      {"IsoUnknownKey",
       Iso(Replace(kIso, "mass = 2.0", "mass = 2.0\ncolour = \"red\"")),
       kSweepIso,
       {"iso.toml:8:1: unknown key 'colour'"}},
      {"IsoDuplicateKey",
       Iso(Replace(kIso, "mass = 2.0", "mass = 2.0\nmass = 3.0")),
       kSweepIso,
       {"iso.toml:8:"}},
      {"IsoTruncated", Iso(std::string(kIso).substr(0, 60)), kSweepIso, {"iso.toml:"}},
      {"IsoAbsurdStiffness",
       Iso(Replace(kIso, "stiffness = 40.0", "stiffness = 1e300")),
       kSweepIso,
       {"iso.toml:6:13: stiffness"}},
      {"IsoUtf16", Iso(Utf16(kIso, true)), kSweepIso, {"iso.toml:"}},
      // Found by fuzz_iso: toml++ quotes the offending character, here a raw newline.
      {"IsoRawNewlineInTomlError",
       Iso(Replace(kIso, "mass = 2.0", "mass = f")),
       kSweepIso,
       {"iso.toml:7:", "malformed TOML"}},
  };
}

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(IsoCases()), CaseName);

}  // namespace hrimpact::badinput
