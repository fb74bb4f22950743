// Simulations that cannot meet their tolerance through the CLI: exit 3, no output file; a
// successful CSV is finite.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

// The CLI: exit 3, one line "hrimpact: simulation failed (<status>): <cause> at t = ...",
// and the output file neither created nor truncated.
TEST(SimFailure, CliExitsThreeAndWritesNothing) {
  const auto dir = testing::TempDir("simfail");
  const std::string out = (dir / "out.csv").string();
  const std::string kept = (dir / "kept.csv").string();
  testing::WriteText(kept, "previous content\n");
  for (const std::string& target : {out, kept}) {
    const auto r = testing::RunCli(
        "simulate --model pmla --depth 20mm --decel 3 --set Kr=1e11 --output " + target);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err.rfind("hrimpact: simulation failed (", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("t = "), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::ifstream in(kept);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "previous content");
  // No temporary file is left behind either.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

// A successful CSV never has a NaN/inf cell, for either model and contact law.
TEST(SimFailure, CliCsvRowsAreFinite) {
  const auto dir = testing::TempDir("finite_csv");
  const std::string out = (dir / "o.csv").string();
  for (const char* args : {"--model pmla --depth 30mm --decel 5 --contact unilateral",
                           "--model human --depth 5mm --decel 1 --set Kr=200000",
                           "--model pmla --speed 0.5 --decel 2 --set Kstat=0"}) {
    const auto r = testing::RunCli(std::string("simulate ") + args + " --dt 5e-4 --output " + out);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_GT(text.size(), 1000u);
    for (const char* bad : {"nan", "inf", "NaN", "Inf"})
      EXPECT_EQ(text.find(bad), std::string::npos) << args;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrimpact
