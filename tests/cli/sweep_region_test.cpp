// `hrimpact sweep --region`: the ISO/TS 15066 pass/fail and margin columns.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  return f;
}

TEST(SweepRegion, PassColumnAgreesWithTheForceLimit) {
  // Lower arm, 0.2 cm^2: transient pressure limit 2 x 180 N/cm^2 x 0.2 cm^2 = 72 N governs
  // (force limit 320 N); the clamping (quasi-static) limit is 36 N on the settled force.
  const auto r = testing::RunCli(
      "sweep --model human --depth 10mm:30mm:5mm --decel 1:5:1 --region lower-arm --area 0.2 "
      "--quiet --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream ss(r.out);
  std::string line;
  std::getline(ss, line);
  const auto h = Split(line);
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] == name) return i;
    ADD_FAILURE() << "no column " << name << " in " << line;
    return std::size_t{0};
  };
  const auto c_pass = col("iso_pass"), c_margin = col("iso_margin"), c_peak = col("peak_force"),
             c_final = col("final_force");
  int rows = 0, passes = 0;
  while (std::getline(ss, line)) {
    const auto f = Split(line);
    const double peak = std::stod(f[c_peak]), fin = std::stod(f[c_final]);
    const bool expect_pass = peak <= 72.0 && fin <= 36.0;
    EXPECT_EQ(f[c_pass], expect_pass ? "1" : "0") << line;
    EXPECT_EQ(std::stod(f[c_margin]) >= 0, expect_pass) << line;
    passes += expect_pass;
    ++rows;
  }
  EXPECT_EQ(rows, 25);
  EXPECT_GT(passes, 0);
  EXPECT_LT(passes, rows);  // the grid straddles the limit
}

TEST(SweepRegion, BadRegionIsExitTwo) {
  const auto r = testing::RunCli("sweep --model pmla --depth 5mm --decel 1 --region knee --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--region: unknown body region 'knee'"), std::string::npos) << r.err;
  const auto s = testing::RunCli("sweep --model pmla --depth 5mm --decel 1 --area 2 --quiet");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("need --region"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace hrimpact
