// A robot at a contact point (robot.hpp): forward kinematics, Jacobian, the whole robot's
// mass matrix (KDL's recursive Newton–Euler on the tree, one unit acceleration per column),
// Khatib's effective mass and Levenberg–Marquardt inverse kinematics.
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <numbers>

#include "hrimpact/robot/robot.hpp"
#include "hrimpact/util/error.hpp"
#include "robot/urdf_tree.hpp"

namespace hrimpact {

namespace {

std::string LinkList(const std::vector<std::string>& links) {
  std::string s;
  for (const auto& l : links) s += (s.empty() ? "" : ", ") + l;
  return s;
}

// The tree's joint number of every moving joint, in file order.
std::vector<unsigned> TreeNumbers(const KDL::Tree& tree, const std::vector<RobotJoint>& joints) {
  std::map<std::string, unsigned> by_name;
  for (const auto& [name, el] : tree.getSegments()) {
    const KDL::Segment& s = GetTreeElementSegment(el);
    if (s.getJoint().getType() != KDL::Joint::Fixed)
      by_name[s.getJoint().getName()] = GetTreeElementQNr(el);
  }
  std::vector<unsigned> out;
  for (const auto& j : joints) out.push_back(by_name.at(j.name));
  return out;
}

}  // namespace

Vec3 UnitDirection(const Vec3& u, std::string_view field) {
  const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!std::isfinite(n) || n == 0)
    throw InputError(fmt::format("{}: must be a finite, non-zero vector (got {}, {}, {})", field,
                                 u[0], u[1], u[2]));
  return {u[0] / n, u[1] / n, u[2] / n};
}

struct RobotContact::Solvers {
  KDL::Tree tree;                 // the robot, payload included
  KDL::Chain chain;               // root -> contact link, then the offset as a fixed segment
  std::vector<unsigned> tree_nr;  // file index -> tree joint number
  std::vector<std::size_t> chain_joints;  // chain joint -> file index
  KDL::TreeIdSolver_RNE id;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::ChainIkSolverPos_LMA ik_position, ik_pose;
  KDL::JntArray qt, zero, qdd, tau, qc;
  KDL::Jacobian j;

  Solvers(KDL::Tree t, KDL::Chain c, std::vector<unsigned> nr, std::vector<std::size_t> cj)
      : tree(std::move(t)),
        chain(std::move(c)),
        tree_nr(std::move(nr)),
        chain_joints(std::move(cj)),
        id(tree, KDL::Vector::Zero()),
        fk(chain),
        jac(chain),
        // Position only, and position with the orientation (1 rad weighs as 0.1 m).
        ik_position(chain, (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 0, 0, 0).finished(), 1e-12,
                    1000),
        ik_pose(chain, (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 0.1, 0.1, 0.1).finished(), 1e-12,
                1000),
        qt(tree.getNrOfJoints()),
        zero(tree.getNrOfJoints()),
        qdd(tree.getNrOfJoints()),
        tau(tree.getNrOfJoints()),
        qc(chain.getNrOfJoints()),
        j(chain.getNrOfJoints()) {}
};

RobotContact::RobotContact(const RobotModel& robot, const ContactPoint& contact)
    : robot_(robot), contact_(contact) {
  const RobotModel::Impl& m = robot.impl();
  if (!robot.HasLink(contact.link))
    throw InputError(fmt::format("tip: unknown link '{}' in {} (links: {})", contact.link, m.source,
                                 LinkList(m.links)));
  for (double v : contact.offset)
    if (!std::isfinite(v)) throw InputError("offset: must be three finite numbers [m]");
  if (!std::isfinite(contact.payload) || contact.payload < 0)
    throw InputError(
        fmt::format("payload: must be a finite number >= 0 [kg] (got {})", contact.payload));
  KDL::Tree tree = AddPointMass(m.tree, contact.link, contact.offset, contact.payload);
  KDL::Chain chain;
  tree.getChain(m.root, contact.link, chain);
  const KDL::Vector off(contact.offset[0], contact.offset[1], contact.offset[2]);
  chain.addSegment(KDL::Segment("contact point", KDL::Joint(KDL::Joint::Fixed), KDL::Frame(off)));
  std::vector<std::size_t> chain_joints;
  for (const KDL::Segment& s : chain.segments) {
    if (s.getJoint().getType() == KDL::Joint::Fixed) continue;
    for (std::size_t i = 0; i < m.joints.size(); ++i)
      if (m.joints[i].name == s.getJoint().getName()) chain_joints.push_back(i);
  }
  if (chain_joints.empty())
    throw InputError(
        fmt::format("tip: link '{}' is not moved by any joint (it is fixed to the root link '{}')",
                    contact.link, m.root));
  std::vector<unsigned> nr = TreeNumbers(tree, m.joints);
  s_ = std::make_unique<Solvers>(std::move(tree), std::move(chain), std::move(nr),
                                 std::move(chain_joints));
}

RobotContact::~RobotContact() = default;
RobotContact::RobotContact(RobotContact&&) noexcept = default;
RobotContact& RobotContact::operator=(RobotContact&&) noexcept = default;

const std::vector<std::size_t>& RobotContact::chain_joints() const { return s_->chain_joints; }

void CheckJointPositions(std::span<const double> q, const RobotModel& robot) {
  if (q.size() != robot.dof()) {
    std::string names;
    for (const auto& j : robot.joints()) names += (names.empty() ? "" : ", ") + j.name;
    throw InputError(fmt::format("q: {} has {} moving joints ({}), got {} joint position{}",
                                 robot.source(), robot.dof(), names, q.size(),
                                 q.size() == 1 ? "" : "s"));
  }
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw InputError(
          fmt::format("q: the position of joint '{}' must be finite", robot.joints()[i].name));
}

Vec3 RobotContact::Position(std::span<const double> q) {
  CheckJointPositions(q, robot_);
  for (std::size_t k = 0; k < s_->chain_joints.size(); ++k) s_->qc(k) = q[s_->chain_joints[k]];
  KDL::Frame f;
  s_->fk.JntToCart(s_->qc, f);
  return {f.p.x(), f.p.y(), f.p.z()};
}

std::vector<double> RobotContact::MassMatrix(std::span<const double> q) {
  CheckJointPositions(q, robot_);
  Solvers& s = *s_;
  const std::size_t n = q.size();
  for (std::size_t i = 0; i < n; ++i) s.qt(s.tree_nr[i]) = q[i];
  std::vector<double> M(n * n);
  const KDL::WrenchMap no_wrenches;
  // Column c of M is the joint torque that gives joint c a unit acceleration from rest
  // with no gravity.
  for (std::size_t c = 0; c < n; ++c) {
    SetToZero(s.qdd);
    s.qdd(s.tree_nr[c]) = 1.0;
    s.id.CartToJnt(s.qt, s.zero, s.qdd, no_wrenches, s.tau);
    for (std::size_t r = 0; r < n; ++r) M[r * n + c] = s.tau(s.tree_nr[r]);
  }
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = r + 1; c < n; ++c)
      M[r * n + c] = M[c * n + r] = 0.5 * (M[r * n + c] + M[c * n + r]);
  return M;
}

std::vector<double> RobotContact::Jacobian(std::span<const double> q) {
  CheckJointPositions(q, robot_);
  Solvers& s = *s_;
  for (std::size_t k = 0; k < s.chain_joints.size(); ++k) s.qc(k) = q[s.chain_joints[k]];
  s.jac.JntToJac(s.qc, s.j);  // reference point: the chain's end, the contact point
  const std::size_t n = q.size();
  std::vector<double> J(3 * n, 0.0);
  for (std::size_t k = 0; k < s.chain_joints.size(); ++k)
    for (int r = 0; r < 3; ++r) J[r * n + s.chain_joints[k]] = s.j(r, k);
  return J;
}

EffectiveMass RobotContact::Mass(std::span<const double> q, const Vec3& u_in) {
  const Vec3 u = UnitDirection(u_in);
  const std::size_t n = q.size();
  const std::vector<double> Mv = MassMatrix(q);
  const std::vector<double> Jv = Jacobian(q);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> M(
      Mv.data(), n, n),
      J(Jv.data(), 3, n);
  EffectiveMass out;
  out.direction = u;
  out.position = Position(q);
  out.payload = contact_.payload;
  out.moving_mass = robot_.moving_mass();
  out.iso_mass = 0.5 * out.moving_mass + out.payload;
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) {
    out.singular = "the mass matrix M(q) is not positive definite at this q";
    return out;
  }
  // Lambda_v^-1 = J_v M^-1 J_v^T, the inverse of the operational-space inertia.
  const Eigen::Matrix3d A = J * llt.solve(J.transpose());
  const Eigen::Vector3d ue(u[0], u[1], u[2]);
  const double uAu = ue.dot(A * ue);
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A).eigenvalues()(2);
  if (!(uAu > 1e-12 * largest) || !std::isfinite(uAu)) {
    out.singular = "the contact point cannot move along the direction at this q";
    return out;
  }
  out.effective_mass = 1.0 / uAu;
  return out;
}

ReachResult RobotContact::Reach(const Vec3& target, std::span<const double> seed,
                                bool keep_orientation, double tol) {
  CheckJointPositions(seed, robot_);
  Solvers& s = *s_;
  for (std::size_t k = 0; k < s.chain_joints.size(); ++k) s.qc(k) = seed[s.chain_joints[k]];
  KDL::Frame goal;
  s.fk.JntToCart(s.qc, goal);
  goal.p = KDL::Vector(target[0], target[1], target[2]);
  KDL::JntArray out(s.qc.rows());
  (keep_orientation ? s.ik_pose : s.ik_position).CartToJnt(s.qc, goal, out);
  ReachResult r;
  r.q.assign(seed.begin(), seed.end());
  for (std::size_t k = 0; k < s.chain_joints.size(); ++k) r.q[s.chain_joints[k]] = out(k);
  KDL::Frame got;
  s.fk.JntToCart(out, got);
  r.error = (got.p - goal.p).Norm();
  const double rot = KDL::diff(got.M, goal.M).Norm();
  if (!(r.error <= tol) || (keep_orientation && !(rot <= 1e-6))) {
    r.reason = "no convergence";
    return r;
  }
  // Revolute angles modulo 2 pi into their limits; a joint still outside refuses the point.
  for (std::size_t i : s.chain_joints) {
    const RobotJoint& j = robot_.joints()[i];
    double& qi = r.q[i];
    if (j.kind == RobotJointKind::kContinuous) {
      qi = std::remainder(qi, 2 * std::numbers::pi);
      continue;
    }
    if (j.kind == RobotJointKind::kRevolute) {
      while (qi > j.upper && qi - 2 * std::numbers::pi >= j.lower) qi -= 2 * std::numbers::pi;
      while (qi < j.lower && qi + 2 * std::numbers::pi <= j.upper) qi += 2 * std::numbers::pi;
    }
    if (qi < j.lower || qi > j.upper) {
      r.reason = fmt::format("joint limit of '{}'", j.name);
      return r;
    }
  }
  r.reached = true;
  return r;
}

}  // namespace hrimpact
