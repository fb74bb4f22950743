// Reading a robot's URDF (robot.hpp): TinyXML for the well-formedness and the elements'
// lines, urdfdom for the robot, urdf_tree.cpp for its KDL tree.
#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <functional>
#include <mutex>
#include <set>

#include "hrimpact/robot/robot.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "robot/urdf_tree.hpp"

namespace hrimpact {

std::string_view RobotJointKindName(RobotJointKind k) {
  switch (k) {
    case RobotJointKind::kRevolute:
      return "revolute";
    case RobotJointKind::kContinuous:
      return "continuous";
    case RobotJointKind::kPrismatic:
      return "prismatic";
  }
  return "revolute";
}

namespace {

// urdfdom reports through console_bridge's process-wide handler: while a file is parsed the
// first error is kept for the message (and nothing is printed).
class FirstError : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;
};

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& text, std::string_view source) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  FirstError handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    if (handler.first.empty()) handler.first = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw InputError(
        fmt::format("{}: not a URDF robot ({})", source,
                    handler.first.empty() ? "urdfdom refused it" : OneLine(handler.first)));
  return model;
}

// The <link> and <joint> elements directly under <robot>, in file order, with their lines.
struct XmlElements {
  UrdfLines lines;
  std::vector<std::string> links, joints;
  std::map<std::string, std::string> joint_child;
};

XmlElements ReadElements(const std::string& text, std::string_view source) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    throw InputError(fmt::format("{}:{}:{}: malformed XML ({})", source, doc.ErrorRow(),
                                 doc.ErrorCol(), doc.ErrorDesc()));
  XmlElements out;
  out.lines.source = std::string(source);
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(fmt::format("{}: not a URDF robot (no <robot> element)", source));
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;  // urdfdom names what lacks a name
    if (e->ValueStr() == "link") {
      out.links.push_back(name);
      out.lines.link.emplace(name, e->Row());
    } else if (e->ValueStr() == "joint") {
      out.joints.push_back(name);
      out.lines.joint.emplace(name, e->Row());
    }
  }
  return out;
}

RobotJoint MovingJoint(const urdf::Joint& j, int line) {
  RobotJoint r;
  r.name = j.name;
  r.child = j.child_link_name;
  r.line = line;
  r.kind = j.type == urdf::Joint::PRISMATIC    ? RobotJointKind::kPrismatic
           : j.type == urdf::Joint::CONTINUOUS ? RobotJointKind::kContinuous
                                               : RobotJointKind::kRevolute;
  if (j.limits && r.kind != RobotJointKind::kContinuous) {
    r.lower = j.limits->lower;
    r.upper = j.limits->upper;
  }
  return r;
}

// The mass of a link and everything below it.
double SubtreeMass(const urdf::Link& link) {
  double m = link.inertial ? link.inertial->mass : 0.0;
  for (const auto& c : link.child_links) m += SubtreeMass(*c);
  return m;
}

}  // namespace

RobotModel RobotModel::Load(const std::string& path) {
  return Parse(ReadFileBounded(path, kMaxJsonFileBytes, "a URDF robot description"), path);
}

RobotModel RobotModel::Parse(std::string_view text_view, std::string_view source) {
  const std::string text(text_view);
  const XmlElements xml = ReadElements(text, source);
  const urdf::ModelInterfaceSharedPtr model = ParseWithUrdfdom(text, source);
  auto impl = std::make_shared<Impl>();
  impl->name = model->getName();
  impl->source = std::string(source);
  impl->root = model->getRoot()->name;
  impl->links = xml.links;
  impl->tree = UrdfToKdlTree(*model, xml.lines);  // refuses unsupported joints, closed chains
  for (const std::string& name : xml.joints) {
    const urdf::JointConstSharedPtr j = model->getJoint(name);
    if (!j || j->type == urdf::Joint::FIXED) continue;
    if (SubtreeMass(*model->getLink(j->child_link_name)) <= 0)
      throw InputError(fmt::format(
          "{}: joint '{}' moves no mass (link '{}' and the links below it have no <inertial>): "
          "the mass matrix would be singular",
          xml.lines.Joint(name), name, j->child_link_name));
    impl->joints.push_back(MovingJoint(*j, xml.lines.joint.at(name)));
  }
  // M: the links below the first moving joint on each path from the root.
  std::function<void(const urdf::Link&)> moving = [&](const urdf::Link& l) {
    for (const auto& j : l.child_joints) {
      const urdf::Link& c = *model->getLink(j->child_link_name);
      if (j->type == urdf::Joint::FIXED)
        moving(c);
      else
        impl->moving_mass += SubtreeMass(c);
    }
  };
  moving(*model->getRoot());
  return RobotModel(std::move(impl));
}

const std::string& RobotModel::name() const { return impl_->name; }
const std::string& RobotModel::source() const { return impl_->source; }
const std::string& RobotModel::root() const { return impl_->root; }
const std::vector<RobotJoint>& RobotModel::joints() const { return impl_->joints; }
const std::vector<std::string>& RobotModel::links() const { return impl_->links; }
double RobotModel::moving_mass() const { return impl_->moving_mass; }
bool RobotModel::HasLink(std::string_view link) const {
  return std::find(impl_->links.begin(), impl_->links.end(), link) != impl_->links.end();
}

}  // namespace hrimpact
