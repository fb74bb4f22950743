// Unit suffixes in the CLI's flags: the same run in SI and in other units.
#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

TEST(UnitsCli, FlagsTakeTimeSpeedAccelerationUnits) {
  const auto si = testing::RunCli(
      "simulate --model pmla --speed 0.3 --decel 3 --t-end 0.3 --dt 0.002 --set Kr=6000 "
      "--metrics-json");
  const auto units = testing::RunCli(
      "simulate --model pmla --speed 300mm/s --decel 300cm/s^2 --t-end 300ms --dt 2ms "
      "--set Kr=6kN/m --metrics-json");
  ASSERT_EQ(si.code, 0) << si.err;
  ASSERT_EQ(units.code, 0) << units.err;
  EXPECT_EQ(si.out, units.out);
  const auto bad = testing::RunCli("simulate --model pmla --depth 20mm --decel 3 --t-end 3kN");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--t-end: '3kN' has unit 'kN' of force, not of time"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace hrimpact
