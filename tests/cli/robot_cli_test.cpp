// hrimpact robot through the CLI: robot mass against an independent computation, the
// URDF error cases (exit 2, one line).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../unit/robot/robot_urdfs.hpp"
#include "cli_support.hpp"
#include "hrimpact/robot/map.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunCli;
using testing::RunShell;

// The shared test robots (not part of the product): $HRIMPACT_TEST_ROBOTS, else ../shared/robots
// beside the repository (or beside the worktrees' folder).
fs::path SharedRobot(const std::string& name) {
  if (const char* dir = std::getenv("HRIMPACT_TEST_ROBOTS")) return fs::path(dir) / name;
  for (const char* up : {"..", "../.."}) {
    const fs::path p = fs::path(HRIMPACT_SOURCE_DIR) / up / "shared" / "robots" / name;
    if (fs::exists(p)) return p;
  }
  return fs::path(HRIMPACT_SOURCE_DIR) / ".." / "shared" / "robots" / name;
}
const fs::path kPanda = SharedRobot("panda.urdf");
const fs::path kChecker =
    fs::path(HRIMPACT_SOURCE_DIR) / "tests" / "unit" / "robot" / "independent_mass.py";

fs::path Dir() {
  static const fs::path d = testing::TempDir("robot_cli");
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  testing::WriteText(p, text);
  return p.string();
}

bool HaveNumpy() { return RunShell("/usr/bin/python3 -c 'import numpy'").code == 0; }

TEST(RobotCli, MassOfThePandaAgreesWithAnIndependentComputation) {
  if (!fs::exists(kPanda)) GTEST_SKIP() << "no " << kPanda;
  if (!HaveNumpy()) GTEST_SKIP() << "no python3 with numpy";
  struct Case {
    const char *tip, *offset, *q, *u, *payload;
  };
  const Case cases[] = {
      {"panda_hand", "0,0,0.1", "0,-0.3,0,-2.2,0,2.0,0.8", "1,0,0", "0"},
      {"panda_link5", "0.01,0.02,0.1", "0.3,-0.3,0.5,-2.2,0.4,2.0,0.8", "0.3,-1,0.2", "1.5"},
      {"panda_link7", "0,0.05,0", "-1.2,0.7,0.9,-1.0,-2.1,1.1,-0.4", "0,0,-1", "0.7"},
      {"panda_rightfinger", "0,0,0.02", "2.0,1.2,-1.7,-0.3,1.3,3.0,2.5", "-0.2,0.5,0.8", "0"},
      {"panda_link3", "0.1,0,0", "0.5,0.5,0.5,-1.5,0.5,1.5,0.5", "0,1,0", "2"}};
  for (const Case& c : cases) {
    const testing::CliResult r =
        RunCli(fmt::format("robot mass --urdf {} --tip {} --offset {} --q {} --direction {} "
                           "--payload {} --json",
                           kPanda.string(), c.tip, c.offset, c.q, c.u, c.payload));
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    const testing::CliResult ref =
        RunShell(fmt::format("/usr/bin/python3 {} {} {} {} {} {} {}", kChecker.string(),
                             kPanda.string(), c.tip, c.offset, c.q, c.u, c.payload));
    ASSERT_EQ(ref.code, 0) << ref.err;
    std::istringstream in(ref.out);
    double mu, x, y, z;
    in >> mu >> x >> y >> z;
    EXPECT_NEAR(j["effective_mass"].get<double>(), mu, 1e-6 * mu) << c.tip;
    EXPECT_NEAR(j["position"][0].get<double>(), x, 1e-12) << c.tip;
    EXPECT_NEAR(j["position"][1].get<double>(), y, 1e-12) << c.tip;
    EXPECT_NEAR(j["position"][2].get<double>(), z, 1e-12) << c.tip;
    // ISO's figure: half the moving links' mass + m_L (link0 is fixed; the <inertial>
    // elements outside links 8 and 9 belong to no link).
    EXPECT_NEAR(j["iso_effective_mass"].get<double>(),
                (2.74 + 2.74 + 2.38 + 2.38 + 2.74 + 1.55 + 0.54 + 0.68 + 0.01 + 0.01) / 2 +
                    std::stod(c.payload),
                1e-12);
  }
}

// Rotated <inertial> frames, a turned mount, a non-unit axis, a prismatic side branch: the
// same independent computation, on a robot of the tests' own.
TEST(RobotCli, MassOfASpatialArmAgreesWithAnIndependentComputation) {
  if (!HaveNumpy()) GTEST_SKIP() << "no python3 with numpy";
  const std::string urdf = Write("spatial.urdf", test::SpatialArmUrdf("0.3 -0.5 1.1"));
  struct Case {
    const char *tip, *offset, *q, *u, *payload;
  };
  const Case cases[] = {{"tool", "0.05,0.01,-0.02", "0.4,-0.7,1.2,0.05", "0.2,0.5,-0.8", "0.6"},
                        {"l2", "0,0,0", "-1,2,0.3,-0.08", "1,0,0", "0"},
                        {"slide", "0.1,0,0", "2.5,-1.5,-0.4,0.1", "0,0,1", "1"}};
  for (const Case& c : cases) {
    const testing::CliResult r =
        RunCli(fmt::format("robot mass --urdf {} --tip {} --offset {} --q {} --direction {} "
                           "--payload {} --json",
                           urdf, c.tip, c.offset, c.q, c.u, c.payload));
    ASSERT_EQ(r.code, 0) << r.err;
    const testing::CliResult ref =
        RunShell(fmt::format("/usr/bin/python3 {} {} {} {} {} {} {}", kChecker.string(), urdf,
                             c.tip, c.offset, c.q, c.u, c.payload));
    ASSERT_EQ(ref.code, 0) << ref.err;
    std::istringstream in(ref.out);
    double mu;
    in >> mu;
    EXPECT_NEAR(json::parse(r.out)["effective_mass"].get<double>(), mu, 1e-6 * mu) << c.tip;
  }
}

TEST(RobotCli, MassTextAndDegrees) {
  const std::string urdf = Write("slider.urdf", test::SliderUrdf(3.25));
  const testing::CliResult r =
      RunCli("robot mass --urdf " + urdf + " --tip carriage --q 20mm --direction 1,0,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["effective_mass"].get<double>(), 3.25, 1e-12);
  EXPECT_NEAR(j["position"][0].get<double>(), 0.1 + 0.02, 1e-15);
  const std::string arm = Write("two_link.urdf", test::TwoLinkUrdf({}));
  const testing::CliResult deg =
      RunCli("robot mass --urdf " + arm + " --tip fore --q 30deg,-45deg --direction 0,1,0 --json");
  const testing::CliResult rad =
      RunCli("robot mass --urdf " + arm + " --tip fore --q " +
             fmt::format("{:.17g},{:.17g}", std::acos(-1.0) / 6, -std::acos(-1.0) / 4) +
             " --direction 0,1,0 --json");
  ASSERT_EQ(deg.code, 0) << deg.err;
  EXPECT_NEAR(json::parse(deg.out)["effective_mass"].get<double>(),
              json::parse(rad.out)["effective_mass"].get<double>(), 1e-12);
  const testing::CliResult text =
      RunCli("robot mass --urdf " + arm + " --tip fore --q 0.3,0.2 --direction 0,1,0");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("effective mass m_u"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("M/2 + m_L"), std::string::npos) << text.out;
}

// Every URDF and flag error: exit 2, one line naming the file or flag, nothing on stdout.
TEST(RobotCli, EveryErrorIsExitTwoWithOneLine) {
  const std::string arm = Write("arm.urdf", test::TwoLinkUrdf({}));
  const std::string bad_xml = Write("bad.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n");
  const std::string floating =
      Write("floating.urdf",
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\">" +
                test::Inertial(1, 0, 0, 0, 1, 1, 1) +
                "</link>\n<joint name=\"free\" type=\"floating\"><parent link=\"a\"/><child "
                "link=\"b\"/></joint>\n</robot>\n");
  const std::string massless =
      Write("massless.urdf",
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" "
            "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n");
  const std::string ok = " --tip fore --q 0,0 --direction 1,0,0";
  const std::pair<std::string, std::string> cases[] = {
      {"--urdf " + (Dir() / "none.urdf").string() + ok, "none.urdf: no such file"},
      {"--urdf " + bad_xml + ok, "bad.urdf:3:1: malformed XML"},
      {"--urdf " + floating + " --tip b --q 0 --direction 1,0,0",
       "floating.urdf:4: joint 'free': floating joints are not supported"},
      {"--urdf " + massless + " --tip b --q 0 --direction 1,0,0",
       "massless.urdf:4: joint 'j' moves no mass"},
      {"--urdf " + arm + " --tip hand --q 0,0 --direction 1,0,0", "--tip: unknown link 'hand'"},
      {"--urdf " + arm + " --tip fore --q 0,0,0 --direction 1,0,0",
       "--q: " + arm + " has 2 moving joints (shoulder, elbow), got 3 joint positions"},
      {"--urdf " + arm + " --tip fore --q 0,1kg --direction 1,0,0", "--q (joint 2, 'elbow')"},
      {"--urdf " + arm + " --tip fore --q 0,0 --direction 0,0,0",
       "--direction: must be a finite, non-zero vector"},
      {"--urdf " + arm + " --tip fore --q 0,0 --direction 1,0", "--direction: expected three"},
      {"--urdf " + arm + " --tip fore --q 0,0 --direction 1,0,0 --offset 1,2",
       "--offset: expected three"},
      {"--urdf " + arm + " --tip fore --q 0,0 --direction 1,0,0 --payload -1",
       "--payload: must be a finite number >= 0"},
      {"--urdf " + arm + " --tip fore --q 0,0 --direction 1,0,0 --region nose",
       "--region: unknown body region 'nose'"},
  };
  for (const auto& [args, expected] : cases) {
    const testing::CliResult r = RunCli("robot mass " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
}

TEST(RobotCli, AnUnboundedEffectiveMassIsExitThree) {
  const std::string urdf = Write("slider3.urdf", test::SliderUrdf(1.0));
  const testing::CliResult r =
      RunCli("robot mass --urdf " + urdf + " --tip carriage --q 0 --direction 0,1,0 --json");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("cannot move along the direction"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(RobotCli, MapWritesTheCsvAndTheHeatMapAndTheReportReadsIt) {
  const fs::path out = Dir() / "map";
  fs::remove_all(out);
  const std::string csv = (Dir() / "map.csv").string();
  const std::string urdf = fs::path(HRIMPACT_SOURCE_DIR) / "data" / "robots" / "ur5e.urdf";
  const testing::CliResult r =
      RunCli("robot map --urdf " + urdf +
             " --tip tool0 --seed 0,-90deg,90deg,-90deg,-90deg,0 --box -0.7,-0.4,0.3:-0.3,0.2,0.3 "
             "--steps 9,7,1 --direction 0,1,0 --threads 2 --output " +
             csv + " --figure " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = testing::Slurp(csv);
  EXPECT_EQ(text.rfind("# robot map: robot=ur5e tip=tool0 direction=0,1,0 region=lower-arm", 0), 0u)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + 9 * 7);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "robot_map.svg"));
  EXPECT_TRUE(fs::exists(out / "robot_map.png"));
  EXPECT_NE(r.err.find("points reachable"), std::string::npos) << r.err;
  // Every reachable row's m_u is robot mass's at its q.
  const RobotMap map = ParseRobotMapCsv(text, csv);
  ASSERT_GT(map.reachable, 30u);
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    std::string q;
    for (double v : p.q) q += fmt::format("{}{:.12g}", q.empty() ? "" : ",", v);
    const testing::CliResult m =
        RunCli("robot mass --urdf " + urdf + " --tip tool0 --q " + q + " --direction 0,1,0 --json");
    ASSERT_EQ(m.code, 0) << m.err;
    EXPECT_NEAR(json::parse(m.out)["effective_mass"].get<double>(), p.effective_mass,
                1e-6 * p.effective_mass);
    const auto pos = json::parse(m.out)["position"];
    EXPECT_NEAR(pos[0].get<double>(), p.target[0], 1e-6);
    EXPECT_NEAR(pos[1].get<double>(), p.target[1], 1e-6);
    break;  // one point through the CLI is enough: the library test checks them all
  }
  // Bad grids: exit 2, one line, no output.
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"--box 0,0,0:1,1,1 --steps 3,3,1", "--box/--steps: one z step needs equal z bounds"},
           {"--box 0,0,0 --steps 3,3,1", "--box: expected X0,Y0,Z0:X1,Y1,Z1"},
           {"--box 0,0,0:1,1,0 --steps 3,3.5,1", "--steps: each count must be an integer"}}) {
    const std::string bad = (Dir() / "bad.csv").string();
    const testing::CliResult b =
        RunCli("robot map --urdf " + urdf + " --tip tool0 --seed 0,0,0,0,0,0 --direction 1,0,0 " +
               args + " --output " + bad);
    EXPECT_EQ(b.code, 2) << args << b.err;
    EXPECT_NE(b.err.find(expected), std::string::npos) << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_FALSE(fs::exists(bad));
  }
}

// robot map --model: each reachable point's model_speed is the library's limit search with the
// finite robot mass m_R = m_u of its row (limit's own search, rel_tol 1e-3).
TEST(RobotCli, MapWithAModelIsTheLimitSearchWithEachPointsEffectiveMass) {
  const std::string csv = (Dir() / "model_map.csv").string();
  const std::string urdf = fs::path(HRIMPACT_SOURCE_DIR) / "data" / "robots" / "ur5e.urdf";
  const std::string base = "robot map --urdf " + urdf +
                           " --tip tool0 --offset 0,0,0.05 --payload 1 --seed "
                           "0,-90deg,90deg,-90deg,-90deg,0 --box -0.9,-0.1333,-0.1:-0.1,-0.1333,"
                           "0.8 --steps 3,1,3 --direction 0,0,-1 ";
  const testing::CliResult r =
      RunCli(base +
             "--model pmla --motion reactive --detect-force 10 --brake 5 --max-speed 5 "
             "--threads 2 --output " +
             csv);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("points (100.0 %)"), std::string::npos) << r.err;
  const std::string text = testing::Slurp(csv);
  EXPECT_NE(text.find(" model=pmla motion=reactive search=0.1:5 extrapolated=1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("iso_speed,model_speed,model_bound,shoulder_pan_joint"), std::string::npos);
  const RobotMap map = ParseRobotMapCsv(text, csv);
  ASSERT_GT(map.reachable, 4u);
  const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    Scenario sc;
    sc.robot = RobotMotion::Reactive({.speed = 1, .detect_force = 10, .brake = 5});
    sc.robot.robot_mass = p.effective_mass;
    LimitOptions lim;
    lim.settled_window = true;
    lim.max_speed = 5;
    AssessOptions o;
    o.region = "lower-arm";
    SimData ws;
    const LimitResult lr = LimitSpeed(ModelParams(ModelKind::kPmla), sc, iso, o, lim, {}, ws);
    ASSERT_TRUE(lr.speed && p.model_speed);
    EXPECT_NEAR(*p.model_speed, *lr.speed, 1e-3 * *lr.speed) << p.effective_mass;
    // ISO's spring-mass speed with the same mass is another number: the column is the model's.
    EXPECT_GT(std::abs(*p.model_speed - p.iso_speed), 0.1);
  }
  // The first reachable point is `hrimpact limit` with --robot-mass m_u (the CSV's 9 digits:
  // the answer within the search's rel_tol).
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    const testing::CliResult l = RunCli(fmt::format(
        "limit --model pmla --motion reactive --detect-force 10 --brake 5 --max-speed 5 "
        "--region lower-arm --robot-mass {:.9g} --json",
        p.effective_mass));
    ASSERT_EQ(l.code, 0) << l.err;
    const json j = json::parse(l.out);
    EXPECT_NEAR(j["speed"].get<double>(), *p.model_speed, 2e-3 * *p.model_speed);
    EXPECT_EQ(j["bound"].get<std::string>(), p.model_bound);
    break;
  }
  // The model's flags need --model; the limit's refusals name the flag: exit 2, one line.
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"--motion reactive", "--motion: only with --model"},
           {"--max-speed 1", "--max-speed: only with --model"},
           {"--model pmla --motion profile", "--motion profile: limit has nothing to search"},
           {"--model pmla --motion reactive --detect-force 10 --brake 5 --max-depth 3mm",
            "--max-depth: not used by --motion reactive"},
           {"--model pmla --decel 3 --region hand", "needs --allow-other-region"},
           {"--model pmla", "--decel is required"},
           {"--model pmla --decel 3 --robot-mass 5", "--robot-mass: not used by robot map"},
           {"--model pmla --motion reactive --detect-force 10 --brake 5 --drive-force -1",
            "--drive-force: must be finite and >= 0 N"},
           {"--model pmla --motion reactive --detect-force 10 --brake 5 --after retract "
            "--retract-speed 0.1",
            "--after retract: not with robot map --model"}}) {
    const std::string bad = (Dir() / "bad_model.csv").string();
    const testing::CliResult b = RunCli(base + args + " --output " + bad);
    EXPECT_EQ(b.code, 2) << args << b.err;
    EXPECT_NE(b.err.find(expected), std::string::npos) << args << ": " << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_FALSE(fs::exists(bad));
  }
}

// assess, limit and sweep with --urdf ... take the robot's m_u(q) as their --robot-mass: the
// same output as with --robot-mass set to robot mass's m_u; bad combinations exit 2.
// The UR5e of docs/robot.md's example at its home pose, as the --urdf option group, and
// its m_u as `robot mass` prints it.
const std::string kUr5e =
    (fs::path(HRIMPACT_SOURCE_DIR) / "data" / "robots" / "ur5e.urdf").string();
const std::string kUr5eHome = "--urdf " + kUr5e +
                              " --tip tool0 --offset 0,0,0.05 --q 0,-90deg,90deg,-90deg,-90deg,0 "
                              "--direction 0,0,-1 --payload 1";
double Ur5eHomeMass() {
  const testing::CliResult m = RunCli("robot mass " + kUr5eHome + " --json");
  EXPECT_EQ(m.code, 0) << m.err;
  return m.code == 0 ? json::parse(m.out)["effective_mass"].get<double>() : std::nan("");
}

TEST(RobotCli, UrdfFlagsSetTheRobotMassToTheEffectiveMass) {
  const std::string& urdf = kUr5e;
  const std::string& robot = kUr5eHome;
  const double mu = Ur5eHomeMass();
  EXPECT_NEAR(mu, 4.0672, 1e-4);  // docs/robot.md's example
  const std::string mass = fmt::format("--robot-mass {:.17g}", mu);
  const std::string cmds[] = {
      "assess --model pmla --depth 20mm --decel 3 --region lower-arm --json",
      "limit --model human --motion reactive --detect-force 10 --brake 5 --max-speed 5 "
      "--region lower-arm --json",
      "sweep --model pmla --depth 10mm:20mm:10mm --decel 3 --quiet"};
  for (const std::string& c : cmds) {
    const testing::CliResult with_urdf = RunCli(c + " " + robot);
    const testing::CliResult with_mass = RunCli(c + " " + mass);
    ASSERT_EQ(with_urdf.code, 0) << c << "\n" << with_urdf.err;
    ASSERT_EQ(with_mass.code, 0) << c << "\n" << with_mass.err;
    EXPECT_EQ(with_urdf.out, with_mass.out) << c;
    // It is a finite robot mass: not the prescribed motion's answer.
    const testing::CliResult prescribed = RunCli(c);
    EXPECT_NE(prescribed.out, with_urdf.out) << c;
  }
  const std::string base = "assess --model pmla --depth 20mm --decel 3 --region lower-arm ";
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {robot + " --robot-mass 5", "--urdf, --robot-mass: give the robot's mass either way"},
           {"--tip tool0", "--tip: only with --urdf"},
           {"--payload 1", "--payload: only with --urdf"},
           {"--urdf " + urdf + " --q 0,0,0,0,0,0 --direction 0,0,1", "--tip: required by --urdf"},
           {"--urdf " + urdf + " --tip tool0 --direction 0,0,1", "--q: required by --urdf"},
           {"--urdf " + urdf + " --tip tool0 --q 0,0 --direction 0,0,1",
            "--q: " + urdf + " has 6 moving joints"},
           {"--urdf " + urdf + " --tip hand --q 0,0,0,0,0,0 --direction 0,0,1",
            "--tip: unknown link 'hand'"},
           {"--urdf " + urdf + " --tip tool0 --q 0,0,0,0,0,0 --direction 0,0", "--direction: "},
           {"--urdf " + (Dir() / "none.urdf").string() + " --tip a --q 0 --direction 0,0,1",
            "none.urdf: no such file"}}) {
    const testing::CliResult b = RunCli(base + args);
    EXPECT_EQ(b.code, 2) << args << b.err;
    EXPECT_NE(b.err.find(expected), std::string::npos) << args << ": " << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_EQ(b.out, "") << args;
  }
}

// report --urdf ... judges its motion with the robot's m_u(q) as robot mass: the same
// "Robot motion" table as --robot-mass m_u, the motion's line naming the robot, and the
// reproduce command giving the robot's flags; without a judged motion it is refused.
TEST(RobotCli, ReportJudgesItsMotionWithTheRobotsEffectiveMass) {
  const fs::path data = fs::path(HRIMPACT_SOURCE_DIR) / "data";
  const std::string& urdf = kUr5e;
  const std::string& robot = kUr5eHome;
  const double mu = Ur5eHomeMass();
  const std::string base = fmt::format(
      "report --campaign {} --params {} --no-png --figures no --motion reactive --speed 0.3 "
      "--detect-force 20 --latency 10ms --brake 5 ",
      (data / "campaigns" / "pmla").string(),
      (data / "campaigns" / "pmla" / "true-params.toml").string());
  auto motion_table = [](const fs::path& html_file) {
    const std::string html = testing::Slurp(html_file);
    const std::size_t a = html.find("<h2 id=motion>");
    const std::size_t b = html.find("<h2", a + 1);
    std::string t = html.substr(a, b == std::string::npos ? std::string::npos : b - a);
    // The robot's own note on the motion's line, which --robot-mass has not.
    if (const std::size_t n = t.find(" (m_R: the effective mass m_u of"); n != std::string::npos)
      t.erase(n, t.find(')', n) + 1 - n);
    return t;
  };
  const fs::path with_urdf = Dir() / "report_urdf", with_mass = Dir() / "report_mass";
  const testing::CliResult u = RunCli(base + robot + " --out " + with_urdf.string());
  ASSERT_EQ(u.code, 0) << u.err;
  const testing::CliResult r =
      RunCli(base + fmt::format("--robot-mass {:.17g} --out {}", mu, with_mass.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = motion_table(with_urdf / "report.html");
  ASSERT_NE(table.find("<b>"), std::string::npos) << table;  // it has a verdict
  EXPECT_EQ(table, motion_table(with_mass / "report.html"));
  const std::string html = testing::Slurp(with_urdf / "report.html");
  EXPECT_NE(html.find("robot mass 4.067 kg (m_R: the effective mass m_u of ur5e.urdf's tool0 at "
                      "q = 0,-90deg,90deg,-90deg,-90deg,0)"),
            std::string::npos);
  EXPECT_NE(html.find("--urdf " + urdf + " --tip tool0"), std::string::npos);
  // --urdf is a property of the judged motion.
  const testing::CliResult none =
      RunCli(fmt::format("report --campaign {} --params {} --no-png {} --out {}",
                         (data / "campaigns" / "pmla").string(),
                         (data / "campaigns" / "pmla" / "true-params.toml").string(), robot,
                         (Dir() / "report_none").string()));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("--urdf: a property of the judged motion"), std::string::npos)
      << none.err;
  EXPECT_FALSE(fs::exists(Dir() / "report_none"));
}

}  // namespace
}  // namespace hrimpact
