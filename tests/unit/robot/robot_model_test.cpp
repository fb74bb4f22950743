// Reading URDF robots (robot_model.cpp, urdf_tree.cpp): joint order, masses, the KDL tree
// and every refusal with its place.
#include <gtest/gtest.h>

#include <filesystem>

#include "hrimpact/robot/robot.hpp"
#include "hrimpact/util/error.hpp"
#include "robot/urdf_tree.hpp"
#include "robot_urdfs.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

std::string Refusal(std::string_view text) {
  try {
    RobotModel::Parse(text, "r.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A robot of two links joined by a joint of `type` (with `extra` inside the joint).
std::string TwoLinks(const std::string& type, const std::string& child_inertial,
                     const std::string& extra = "") {
  return "<robot name=\"r\">\n"
         "  <link name=\"a\"/>\n"
         "  <link name=\"b\">" +
         child_inertial +
         "</link>\n"
         "  <joint name=\"j\" type=\"" +
         type + "\">\n    <parent link=\"a\"/><child link=\"b\"/>" + extra +
         "\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n"
         "</robot>\n";
}

const std::string kMass = test::Inertial(1, 0, 0, 0, 0.1, 0.1, 0.1);

TEST(RobotModel, MovingJointsInFileOrderAndTheMovingMass) {
  const RobotModel robot = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  std::vector<std::string> names;
  for (const auto& j : robot.joints()) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"j1", "j2", "j3", "side"}));
  EXPECT_EQ(robot.joints()[3].kind, RobotJointKind::kPrismatic);
  EXPECT_DOUBLE_EQ(robot.joints()[3].lower, -0.1);
  EXPECT_EQ(robot.joints()[0].line, 6);
  EXPECT_EQ(robot.root(), "world");
  EXPECT_EQ(robot.name(), "spatial");
  // The base (5 kg) is fixed to the root: not in M.
  EXPECT_NEAR(robot.moving_mass(), 6.6, 1e-12);
}

TEST(RobotModel, KdlTreeHasASegmentPerLinkWithTheJointAboveIt) {
  const RobotModel robot = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  const KDL::Tree& tree = robot.impl().tree;
  EXPECT_EQ(tree.getNrOfSegments(), 6u);  // every link but the root
  EXPECT_EQ(tree.getNrOfJoints(), 4u);
  const KDL::Segment& l3 = GetTreeElementSegment(tree.getSegments().at("l3"));
  EXPECT_EQ(l3.getJoint().getName(), "j3");
  EXPECT_EQ(l3.getJoint().getType(), KDL::Joint::RotAxis);
  EXPECT_NEAR(l3.getInertia().getMass(), 1.7, 1e-15);
  // The tip frame of l3 at q = 0 is the joint origin (0.4, 0, 0), yaw 0.3.
  const KDL::Frame f = l3.pose(0.0);
  EXPECT_NEAR(f.p.x(), 0.4, 1e-15);
  double r, p, y;
  f.M.GetRPY(r, p, y);
  EXPECT_NEAR(y, 0.3, 1e-15);
  const KDL::Segment& tool = GetTreeElementSegment(tree.getSegments().at("tool"));
  EXPECT_EQ(tool.getJoint().getType(), KDL::Joint::Fixed);
  // A point mass adds its mass and its moment about the segment's origin.
  const KDL::Tree heavy = AddPointMass(tree, "tool", {0.1, 0, 0}, 2.0);
  const KDL::RigidBodyInertia I =
      GetTreeElementSegment(heavy.getSegments().at("tool")).getInertia();
  EXPECT_NEAR(I.getMass(), 2.4, 1e-15);
  EXPECT_NEAR(I.getCOG().x(), (0.4 * 0 + 2.0 * 0.1) / 2.4, 1e-15);
  EXPECT_EQ(heavy.getNrOfJoints(), 4u);
}

TEST(RobotModel, RefusesEachBadRobotNamingThePlace) {
  EXPECT_EQ(Refusal("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n"),
            "r.urdf:3:1: malformed XML (Error reading end tag.)");
  EXPECT_EQ(Refusal("<robo/>"), "r.urdf: not a URDF robot (no <robot> element)");
  EXPECT_EQ(Refusal(TwoLinks("floating", kMass)),
            "r.urdf:4: joint 'j': floating joints are not supported (the robot is fixed at its "
            "root link; supported: revolute, continuous, prismatic, fixed)");
  EXPECT_EQ(Refusal(TwoLinks("planar", kMass)),
            "r.urdf:4: joint 'j': planar joints are not supported (supported: revolute, "
            "continuous, prismatic, fixed)");
  EXPECT_EQ(Refusal(TwoLinks("revolute", "")),
            "r.urdf:4: joint 'j' moves no mass (link 'b' and the links below it have no "
            "<inertial>): the mass matrix would be singular");
  EXPECT_EQ(Refusal(TwoLinks("revolute", kMass, "<axis xyz=\"0 0 0\"/>")),
            "r.urdf:4: joint 'j': its <axis> must be a non-zero vector");
  EXPECT_EQ(Refusal(TwoLinks("revolute", test::Inertial(-1, 0, 0, 0, 1, 1, 1))),
            "r.urdf:3: link 'b': mass must be a finite number >= 0 (got -1)");
  const std::string missing = Refusal(
      "<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent "
      "link=\"a\"/><child link=\"zz\"/></joint></robot>");
  EXPECT_EQ(missing.rfind("r.urdf: not a URDF robot (", 0), 0u) << missing;
  EXPECT_NE(missing.find("zz"), std::string::npos) << missing;
  // A link with two parents: a closed chain.
  const std::string loop = Refusal(
      "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n<link name=\"c\">" + kMass +
      "</link>\n<joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
      "<joint name=\"j2\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n"
      "<joint name=\"j3\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"
      "</robot>");
  EXPECT_NE(loop.find("closed chain"), std::string::npos) << loop;
  for (const std::string& m : {missing, loop}) EXPECT_EQ(m.find('\n'), std::string::npos);
}

TEST(RobotModel, RefusesAMissingFile) {
  try {
    RobotModel::Load("/nonexistent/robot.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/robot.urdf: no such file");
  }
}

}  // namespace
}  // namespace hrimpact
