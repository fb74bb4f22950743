// --robot-mass and --drive-force on the command line (docs/motions.md "A robot with finite
// mass"): the robot's own outputs, the ISO/TS 15066 A.3 spring figure beside the model's,
// the sweep axis, and that a prescribed run is what it was without the flags.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

using nlohmann::json;
using testing::CliResult;
using testing::RunCli;

const std::string kReaction =
    "--model pmla --motion reactive --speed 0.3 --detect-force 50 --latency 10ms --brake 5";

json Parse(const CliResult& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json::object();
}

std::vector<std::vector<double>> Rows(const std::string& csv, std::string& header) {
  std::istringstream in(csv);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

// The samples of a robot with mass carry its speed right after its position: sdot starts
// at the contact speed and is the derivative of s (central differences of the 1 ms grid).
TEST(RobotMassCli, SamplesCarryTheRobotSpeed) {
  const CliResult r = RunCli("simulate " + kReaction + " --robot-mass 10kg --t-end 0.1 --output -");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const auto rows = Rows(r.out, header);
  EXPECT_EQ(header, "t,s,sdot,force,x,phi,omega,disp,vel,mode");
  ASSERT_GT(rows.size(), 50u);
  EXPECT_DOUBLE_EQ(rows[0][2], 0.3);
  for (std::size_t i = 1; i + 1 < rows.size(); ++i) {
    const double ds = (rows[i + 1][1] - rows[i - 1][1]) / (rows[i + 1][0] - rows[i - 1][0]);
    EXPECT_NEAR(rows[i][2], ds, 1e-3) << "t = " << rows[i][0];
  }
  // The arm slowed the robot: below its contact speed by the peak force.
  const json m = Parse(RunCli("simulate " + kReaction + " --robot-mass 10 --metrics-json"));
  EXPECT_EQ(m["robot_mass"], 10.0);
  EXPECT_EQ(m["drive_force"], 0.0);
  EXPECT_LT(m["robot_speed_at_peak"].get<double>(), 0.3);
  // A prescribed robot: no sdot, no robot keys.
  const CliResult p = RunCli("simulate " + kReaction + " --t-end 0.1 --output -");
  EXPECT_EQ(p.out.substr(0, p.out.find('\n')), "t,s,force,x,phi,omega,disp,vel,mode");
  const json pm = Parse(RunCli("simulate " + kReaction + " --metrics-json"));
  EXPECT_FALSE(pm.contains("robot_mass"));
  EXPECT_FALSE(pm.contains("contact_law"));
}

// assess with a mass puts ISO/TS 15066 A.3's spring model for the same m_R beside the
// model: its permissible speed is `iso speed`'s for a robot of moving mass M = 2 m_R, and
// its peak force at the contact speed v is v sqrt(mu k) with lower-arm's k = 40 N/mm.
TEST(RobotMassCli, AssessShowsTheSpringModelOfTheSameMass) {
  const json a =
      Parse(RunCli("assess " + kReaction + " --robot-mass 10kg --region lower-arm --json"));
  ASSERT_TRUE(a.contains("iso_spring_model")) << a.dump();
  const json& s = a["iso_spring_model"];
  const json iso = Parse(RunCli("iso speed --region lower-arm --robot-mass 20 --json"));
  const double mu = 1 / (1 / 2.0 + 1 / 10.0);
  EXPECT_NEAR(s["reduced_mass"].get<double>(), mu, 1e-12);
  EXPECT_NEAR(s["permissible_speed"].get<double>(), iso["speed"].get<double>(), 1e-12)
      << iso.dump();
  EXPECT_NEAR(s["peak_force"].get<double>(), 0.3 * std::sqrt(mu * 40e3), 1e-9);
  const CliResult t = RunCli("assess " + kReaction + " --robot-mass 10kg --region lower-arm");
  EXPECT_NE(t.out.find("ISO/TS 15066 A.3 spring model, m_R = 10 kg"), std::string::npos) << t.out;
  // A prescribed robot: no spring line (the output as it was).
  const CliResult p = RunCli("assess " + kReaction + " --region lower-arm");
  EXPECT_EQ(p.out.find("spring model"), std::string::npos) << p.out;
}

// assess --json carries the robot's own figures as the metrics JSON gives them (a 20 N
// threshold, so the robot detects, brakes and stops); a prescribed robot's has none.
TEST(RobotMassCli, AssessJsonCarriesTheRobotFigures) {
  const std::string detecting =
      "--model pmla --motion reactive --speed 0.3 --detect-force 20 --latency 10ms --brake 5";
  const json a = Parse(RunCli("assess " + detecting +
                              " --robot-mass 10kg --drive-force 2 --region lower-arm --json"));
  const json m =
      Parse(RunCli("simulate " + detecting + " --robot-mass 10kg --drive-force 2 --metrics-json"));
  for (const char* key : {"robot_mass", "drive_force", "reached_depth", "robot_speed_at_peak",
                          "t_stop", "peak_force"})
    EXPECT_EQ(a[key], m[key]) << key << "\n" << a.dump();
  EXPECT_EQ(a["robot_mass"].get<double>(), 10.0);
  EXPECT_GT(a["t_stop"].get<double>(), 0.0);
  const json p = Parse(RunCli("assess " + detecting + " --region lower-arm --json"));
  EXPECT_FALSE(p.contains("robot_mass")) << p.dump();
  EXPECT_FALSE(p.contains("reached_depth")) << p.dump();
}

// limit with a mass searches the contact speed of that robot: the printed limit passes
// and a hair beyond it does not, judged by assess with the same mass.
TEST(RobotMassCli, LimitSearchesTheSpeedOfThatMass) {
  const std::string judged = " --model pmla --decel 3 --robot-mass 10 --region lower-arm";
  const json l = Parse(RunCli("limit" + judged + " --max-speed 2 --json"));
  ASSERT_TRUE(l.contains("speed") && l["speed"].is_number()) << l.dump();
  const double v = l["speed"].get<double>();
  EXPECT_GT(v, 0.4243);  // beyond the validated 30 mm of the prescribed search's end
  EXPECT_TRUE(l.contains("iso_spring_model"));
  const json at = Parse(RunCli(fmt::format("assess{} --speed {} --json", judged, v * 0.999)));
  EXPECT_EQ(at["verdict"], "PASS");
  EXPECT_EQ(at["peak_force"].is_number(), true);
  const json beyond = Parse(RunCli(fmt::format("assess{} --speed {} --json", judged, v * 1.01)));
  EXPECT_NE(beyond["verdict"], "PASS") << beyond.dump();
}

// sweep --robot-mass is an axis of either motion: a column after the motion's, each row
// the simulation of its mass.
TEST(RobotMassCli, SweepAxisRowsAreTheSimulationsOfTheirMass) {
  const CliResult r = RunCli(
      "sweep --model pmla --depth 20mm --decel 3 --robot-mass 5kg:20kg:5kg --quiet --output -");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("index,model,contact,depth,decel,robot_mass,v_init,", 0), 0u) << header;
  int rows = 0;
  for (double mass : {5.0, 10.0, 15.0, 20.0}) {
    ASSERT_TRUE(std::getline(in, line));
    ++rows;
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    ASSERT_GT(cells.size(), 8u);
    EXPECT_EQ(std::stod(cells[5]), mass);
    const json m = Parse(RunCli(fmt::format(
        "simulate --model pmla --depth 20mm --decel 3 --robot-mass {} --metrics-json --rtol 1e-6",
        mass)));
    EXPECT_NEAR(std::stod(cells[8]), m["peak_force"].get<double>(),
                1e-9 * m["peak_force"].get<double>())
        << mass;
  }
  EXPECT_EQ(rows, 4);
}

// sweep --contact-law hunt-crossley sweeps that law's parameters (--set Kh=A:B:STEP), each
// row the simulation of its value.
TEST(RobotMassCli, SweepTakesTheContactLawAndItsParameters) {
  const CliResult r = RunCli(
      "sweep --model pmla --depth 20mm --decel 3 --contact-law hunt-crossley --set Kh=2e4:4e4:1e4 "
      "--quiet --output -");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("index,model,contact,depth,decel,Kh,v_init,t_imp,peak_force,", 0), 0u);
  for (double kh : {2e4, 3e4, 4e4}) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    ASSERT_GT(cells.size(), 8u);
    const json m = Parse(RunCli(fmt::format(
        "simulate --model pmla --depth 20mm --decel 3 --contact-law hunt-crossley --set Kh={} "
        "--rtol 1e-6 --metrics-json",
        kh)));
    EXPECT_EQ(std::stod(cells[8]), m["peak_force"].get<double>()) << kh;
  }
}

}  // namespace
}  // namespace hrimpact
