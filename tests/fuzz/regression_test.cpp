// Fuzz regressions: every seed (fuzz/corpus/<target>/) and every input that once broke a
// parser (fuzz/regressions/<target>/: drop a libFuzzer crash-* file there) is replayed
// through the fuzz targets' contract checks (fuzz/targets.hpp) in the normal test suite,
// so it is checked with and without sanitizers, with gcc as well as clang.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#define HRIMPACT_FUZZ_FAIL(msg) throw std::logic_error(msg)
#include "../fuzz/fmu_state_target.hpp"
#include "../fuzz/targets.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path d = fs::path(HRIMPACT_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void Replay(const std::string& target, Target fn, std::size_t at_least) {
  const auto inputs = Inputs(target);
  EXPECT_GE(inputs.size(), at_least) << "fuzz/corpus/" << target << " has lost its seeds";
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    try {
      fn(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << p << ": " << e.what();
    }
  }
}

// Each target with its seed folder and the seeds it must keep.
struct Seeds {
  const char* folder;
  Target fn;
  std::size_t at_least;
};
constexpr Seeds kSeeds[] = {{"units", fuzz::Units, 10},
                            {"params", fuzz::Params, 4},
                            {"iso", fuzz::Iso, 1},
                            {"csv", fuzz::Csv, 2},
                            {"campaign", fuzz::CampaignFiles, 2},
                            {"gnuplot", fuzz::GnuplotLabel, 4},
                            {"profile", fuzz::Profile, 6},
                            {"fmu_state", fuzz::FmuState, 8},
                            {"tick", fuzz::Tick, 10},
                            {"merge_part", fuzz::MergePart, 4}};

void PrintTo(const Seeds& s, std::ostream* os) { *os << s.folder; }

class FuzzRegression : public ::testing::TestWithParam<Seeds> {};

TEST_P(FuzzRegression, Replay) { Replay(GetParam().folder, GetParam().fn, GetParam().at_least); }

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, ::testing::ValuesIn(kSeeds),
                         [](const auto& info) { return std::string(info.param.folder); });

// The checks themselves can fail: a multi-line message is caught.
TEST(FuzzContract, DetectsAMultiLineMessage) {
  EXPECT_THROW(fuzz::CheckMessage(InputError("a\nb")), std::logic_error);
  EXPECT_NO_THROW(fuzz::CheckMessage(InputError("f.toml:1:1: bad"), "f.toml"));
  EXPECT_THROW(fuzz::CheckMessage(InputError("other: bad"), "f.toml"), std::logic_error);
}

}  // namespace
}  // namespace hrimpact
