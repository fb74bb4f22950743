// The FMU of a robot with finite mass (`hrimpact fmu --robot-mass`, docs/fmu.md): its
// parameters robot_mass and drive_force, co-simulated through the test importer against
// `hrimpact simulate` with the same mass, and absent from a prescribed FMU.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "fmu_importer.hpp"

namespace hrimpact {
namespace {

using testing::ExpectRel;
using testing::UnpackedFmu;

const std::string kReaction =
    "--model pmla --motion reactive --speed 0.3 --detect-force 50 --latency 10ms --brake 5";

nlohmann::json Simulated(const std::string& body) {
  const testing::CliResult r =
      testing::RunCli("simulate " + kReaction + " " + body + " --t-end 0.5 --metrics-json");
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

TEST(FmuRobotMass, CoSimulationEqualsTheCli) {
  UnpackedFmu f = UnpackedFmu::Make("robot_mass", kReaction + " --robot-mass 10kg");
  ASSERT_TRUE(f.vr.count("robot_mass") && f.vr.count("drive_force"));
  // The mass it was built with, then another set by the importer, each as the CLI's.
  for (const auto& [params, flags] :
       {std::pair{std::vector<std::pair<std::string, double>>{}, std::string("--robot-mass 10")},
        {{{"robot_mass", 20.0}, {"drive_force", 15.0}}, "--robot-mass 20 --drive-force 15"}}) {
    SCOPED_TRACE(flags);
    const nlohmann::json ref = Simulated(flags);
    for (double h : {1e-3, 1e-2}) {
      const testing::CoSimRun r = testing::RunCoSim(f, h, 0.5, params);
      ExpectRel(r.peak_force, ref["peak_force"].get<double>(), 1e-9, "peak force");
      ExpectRel(r.max_disp, ref["max_disp"].get<double>(), 1e-9, "max disp");
      ExpectRel(r.final_force, ref["final_force"].get<double>(), 1e-9, "final force");
    }
  }
  // The robot's own speed is an output: at the end of the window it equals the CLI's
  // last sample's sdot; a prescribed FMU's is the motion's (0 once it stopped).
  {
    fmi2Component c = f.Start("speed", 0.5);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(f.Real(c, "v"), 0.3);  // the contact speed, at contact
    ASSERT_EQ(f.fmi2DoStep(c, 0, 0.03, fmi2True), fmi2OK);
    const testing::CliResult s = testing::RunCli(
        "simulate " + kReaction + " --robot-mass 10 --t-end 0.03 --dt 30ms --output -");
    ASSERT_EQ(s.code, 0) << s.err;
    const std::string header = s.out.substr(0, s.out.find('\n'));
    const std::string last = s.out.substr(s.out.rfind('\n', s.out.size() - 2) + 1);
    const std::size_t at = header.find(",sdot,");
    ASSERT_NE(at, std::string::npos) << header;
    const auto k = std::count(header.begin(), header.begin() + static_cast<long>(at) + 1, ',');
    std::size_t b = 0;
    for (long i = 0; i < k; ++i) b = last.find(',', b) + 1;
    const double v = f.Real(c, "v");
    ExpectRel(v, std::stod(last.substr(b, last.find(',', b) - b)), 1e-9, "robot speed at 30 ms");
    EXPECT_LT(v, 0.29);  // the arm has slowed the robot
    f.fmi2FreeInstance(c);
  }
  // An importer's mass <= 0 is refused naming the parameter.
  fmi2Component c = f.Instantiate("bad");
  ASSERT_NE(c, nullptr);
  EXPECT_NE(f.SetReal(c, "robot_mass", -1), fmi2OK);
  f.fmi2FreeInstance(c);
  // A prescribed FMU has no such parameter; a driven one refuses the flag.
  UnpackedFmu p = UnpackedFmu::Make("prescribed", kReaction);
  EXPECT_FALSE(p.vr.count("robot_mass"));
  const testing::CliResult d =
      testing::RunCli("fmu --model pmla --motion driven --robot-mass 10 --out " +
                      (testing::TempDir("fmu_driven_mass") / "d.fmu").string());
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("--robot-mass: a driven FMU's robot is its importer's"), std::string::npos)
      << d.err;
}

// Hunt–Crossley tissue (docs/model.md §12) in the FMU: its parameters Kh (whose N/m^n FMI
// cannot declare: named in its description), n, lambda; the co-simulation is the CLI's.
TEST(FmuRobotMass, HuntCrossleyCoSimulationEqualsTheCli) {
  UnpackedFmu f = UnpackedFmu::Make("hunt_crossley",
                                    kReaction + " --robot-mass 10kg --contact-law hunt-crossley");
  ASSERT_TRUE(f.vr.count("Kh") && f.vr.count("n") && f.vr.count("lambda") && !f.vr.count("Kr"));
  const nlohmann::json ref = Simulated("--robot-mass 10 --contact-law hunt-crossley");
  ASSERT_EQ(ref["contact_law"], "hunt-crossley");
  const testing::CoSimRun r = testing::RunCoSim(f, 1e-3, 0.5);
  ExpectRel(r.peak_force, ref["peak_force"].get<double>(), 1e-9, "peak force");
  ExpectRel(r.max_disp, ref["max_disp"].get<double>(), 1e-9, "max disp");
}

}  // namespace
}  // namespace hrimpact
