// URDF → KDL tree (urdf_tree.hpp): the robot's links as KDL segments, each with the joint
// above it and its inertia.
#include "robot/urdf_tree.hpp"

#include <fmt/format.h>
#include <urdf_model/model.h>

#include <cmath>
#include <functional>
#include <set>

#include "hrimpact/util/error.hpp"

namespace hrimpact {

std::string UrdfLines::Joint(const std::string& name) const {
  const auto it = joint.find(name);
  return it == joint.end() ? source : fmt::format("{}:{}", source, it->second);
}

std::string UrdfLines::Link(const std::string& name) const {
  const auto it = link.find(name);
  return it == link.end() ? source : fmt::format("{}:{}", source, it->second);
}

namespace {

KDL::Frame ToFrame(const urdf::Pose& p) {
  return {KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
          KDL::Vector(p.position.x, p.position.y, p.position.z)};
}

// The link's inertia in its own frame. URDF gives the rotational inertia about the centre of
// mass in the <inertial> origin's axes; KDL wants it about the centre of mass in the link's
// axes: I_link = R I R^T.
KDL::RigidBodyInertia ToInertia(const urdf::Link& link, const UrdfLines& lines) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  const double values[] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double v : values)
    if (!std::isfinite(v))
      throw InputError(fmt::format("{}: link '{}': <inertial> values must be finite",
                                   lines.Link(link.name), link.name));
  if (in.mass < 0)
    throw InputError(fmt::format("{}: link '{}': mass must be a finite number >= 0 (got {})",
                                 lines.Link(link.name), link.name, in.mass));
  const KDL::Frame f = ToFrame(in.origin);
  const double I[3][3] = {
      {in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}};
  double J[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) J[i][j] += f.M(i, k) * I[k][l] * f.M(j, l);
  return KDL::RigidBodyInertia(
      in.mass, f.p, KDL::RotationalInertia(J[0][0], J[1][1], J[2][2], J[0][1], J[0][2], J[1][2]));
}

KDL::Joint ToJoint(const urdf::Joint& j, const KDL::Frame& origin, const UrdfLines& lines) {
  auto refuse = [&](std::string_view why) {
    return InputError(fmt::format("{}: joint '{}': {}", lines.Joint(j.name), j.name, why));
  };
  switch (j.type) {
    case urdf::Joint::FIXED:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
    case urdf::Joint::PRISMATIC: {
      const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
      const double norm = axis.Norm();
      if (!std::isfinite(norm) || norm < 1e-12)
        throw refuse("its <axis> must be a non-zero vector");
      // KDL's joint turns (slides) about the axis through the origin, both in the parent's
      // frame; the segment's tip is then the child link's frame.
      const KDL::Joint::JointType type =
          j.type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
      return KDL::Joint(j.name, origin.p, origin.M * (axis / norm), type);
    }
    case urdf::Joint::FLOATING:
      throw refuse(
          "floating joints are not supported (the robot is fixed at its root link; "
          "supported: revolute, continuous, prismatic, fixed)");
    case urdf::Joint::PLANAR:
      throw refuse(
          "planar joints are not supported (supported: revolute, continuous, prismatic, fixed)");
    default:
      throw refuse("unknown joint type (supported: revolute, continuous, prismatic, fixed)");
  }
}

}  // namespace

KDL::Tree UrdfToKdlTree(const urdf::ModelInterface& model, const UrdfLines& lines) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  KDL::Tree tree(root->name);
  std::set<std::string> seen{root->name};
  std::function<void(const urdf::Link&)> add_children = [&](const urdf::Link& parent) {
    for (const urdf::JointSharedPtr& j : parent.child_joints) {
      urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
      if (!seen.insert(child->name).second)
        throw InputError(fmt::format(
            "{}: joint '{}': link '{}' has a second parent joint: a closed chain is not "
            "supported",
            lines.Joint(j->name), j->name, child->name));
      const KDL::Frame origin = ToFrame(j->parent_to_joint_origin_transform);
      const KDL::Segment seg(child->name, ToJoint(*j, origin, lines), origin,
                             ToInertia(*child, lines));
      tree.addSegment(seg, parent.name);
      add_children(*child);
    }
  };
  add_children(*root);
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  for (const auto& l : links)
    if (!seen.count(l->name))
      throw InputError(
          fmt::format("{}: link '{}' is not connected to the root link '{}' (a closed chain is not "
                      "supported)",
                      lines.Link(l->name), l->name, root->name));
  return tree;
}

KDL::Tree AddPointMass(const KDL::Tree& tree, const std::string& link, const Vec3& offset,
                       double mass) {
  const auto root = tree.getRootSegment();
  KDL::Tree out(root->first);
  const KDL::RigidBodyInertia point(mass, KDL::Vector(offset[0], offset[1], offset[2]));
  std::function<void(KDL::SegmentMap::const_iterator)> copy = [&](auto parent) {
    for (const auto& child : GetTreeElementChildren(parent->second)) {
      const KDL::Segment& s = GetTreeElementSegment(child->second);
      const KDL::RigidBodyInertia I = s.getName() == link ? s.getInertia() + point : s.getInertia();
      out.addSegment(KDL::Segment(s.getName(), s.getJoint(), s.getFrameToTip(), I), parent->first);
      copy(child);
    }
  };
  copy(root);
  return out;
}

}  // namespace hrimpact
