// Permissible-speed maps over a robot's workspace (docs/robot.md): for each contact point of a
// grid in a plane or box, the configuration that reaches it (inverse kinematics from a
// seed), the effective mass m_u in the impact direction, ISO/TS 15066 A.3's permissible
// speed with m_R = m_u, and the impact model's largest passing contact speed with the
// finite robot mass m_u (the limit search of safety/assessment.hpp, docs/model.md §11).
//
//   hrimpact::RobotMapOptions o;
//   o.grid = {.lower = {0.3, -0.4, 0.2}, .upper = {0.7, 0.4, 0.2}, .steps = {41, 81, 1}};
//   o.direction = {1, 0, 0};
//   o.seed = {0, -1.57, 1.57, -1.57, -1.57, 0};
//   hrimpact::RobotMap map = hrimpact::BuildRobotMap(robot, contact, iso, o);
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/robot/robot.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {

/// A grid of contact points in the root frame: steps[i] points from lower[i] to upper[i]
/// (1: the plane lower[i] = upper[i]). Point (i, j, k) has index i + nx (j + ny k).
struct MapGrid {
  Vec3 lower{}, upper{};  ///< [m]
  std::array<int, 3> steps{1, 1, 1};

  std::size_t size() const;
  Vec3 Point(std::size_t index) const;
  /// Throws InputError "grid: ..." for non-finite corners, steps < 1 or > 1000, a single step
  /// where the corners differ, or more than 1e6 points.
  void Validate() const;
};

/// The model-based limit of a map: the impact model with m_R = m_u at every point.
struct MapModel {
  ModelParams params;
  /// The motion searched: decel (its deceleration; LimitDepth) or reactive (its detection,
  /// latency and braking; LimitSpeed); its robot_mass is set to m_u at each point
  /// (WithRobotBody: its drive_force is kept, checked as a robot body's before any point).
  Scenario scenario;
  LimitOptions limit;
  SimOptions sim;
};

/// What a map is made of.
struct RobotMapOptions {
  MapGrid grid;
  Vec3 direction{};          ///< u, the impact direction (root frame; field "direction")
  std::vector<double> seed;  ///< the configuration the first point's IK starts from
  /// Keep the contact link's orientation at the seed (false: position only).
  bool keep_orientation = true;
  AssessOptions iso;  ///< region (empty: lower-arm), site, area of the ISO speed and the model
  std::optional<MapModel> model;  ///< the model-based limit (none: m_u and ISO only)
  int threads = 1;                ///< worker threads (>= 1)
  /// Called as points are done (from the workers, one call at a time). With a model it
  /// counts the limit searches (the inverse kinematics before them is quick).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// One contact point of a map.
struct RobotMapPoint {
  Vec3 target{};              ///< [m]
  bool reachable = false;     ///< IK reached it within the joint limits
  std::string reason;         ///< why not ("no convergence", "joint limit of 'J'", singular)
  std::vector<double> q;      ///< the configuration (reachable points)
  double effective_mass = 0;  ///< m_u [kg]
  double iso_speed = 0;       ///< ISO/TS 15066 A.3 speed with m_R = m_u [m/s]
  /// The model's largest passing contact speed [m/s] with m_R = m_u (nullopt: no model, or
  /// none found: see model_bound).
  std::optional<double> model_speed;
  /// The search's LimitResult::bound: "fail"/"invalid" (what lies beyond the limit),
  /// "range" (the whole range passes: model_speed is its upper end), "none" (its lower end
  /// does not pass); a failed search: the status's name.
  std::string model_bound;
  SimStatus model_status = SimStatus::kOk;  ///< the search's simulations' status
};

/// A map: its points in grid order and what is the same at every point.
struct RobotMap {
  std::string robot, tip;  ///< the robot's name, the contact link
  MapGrid grid;
  Vec3 direction{};
  std::vector<std::string> joints;  ///< the columns q1..qn
  std::vector<RobotMapPoint> points;
  double iso_mass = 0;   ///< ISO's M/2 + m_L [kg]
  double iso_speed = 0;  ///< ISO/TS 15066 A.3 speed with M/2 + m_L [m/s]
  std::string region, site;
  std::string model;         ///< the impact model ("pmla" / "human"); empty: none
  std::string model_motion;  ///< "decel" / "reactive" with a model
  /// The search's range as contact speeds [m/s] (decel: 0 to sqrt(2 a max_depth)).
  double model_min_speed = 0, model_max_speed = 0;
  bool model_extrapolated = false;  ///< the range reaches beyond the validated domain
  std::size_t reachable = 0;
  double seconds = 0;  ///< wall time of BuildRobotMap
};

/// The map. Throws InputError naming the field (grid, direction, seed as "q", region, site,
/// area, threads) before any point is computed; a point's numerical failure is its status.
/// With a model, the limit searches run after the inverse kinematics, each reachable point
/// on its own (over the threads); a search's InputError (its options) is thrown here.
RobotMap BuildRobotMap(const RobotModel& robot, const ContactPoint& contact, const IsoData& iso,
                       const RobotMapOptions& options);

/// The map as CSV: a first line "# robot map: robot=NAME tip=LINK direction=UX,UY,UZ
/// region=ID site=ID iso_mass=KG iso_speed=M/S" (what is the same at every point; with a
/// model also "model=pmla|human motion=decel|reactive search=LO:HI extrapolated=0|1", the
/// search's range in m/s), then the columns x, y, z [m], reachable (0/1), effective_mass
/// [kg], iso_speed [m/s], with a model model_speed [m/s] and model_bound, and one column per
/// joint; empty cells where a value does not exist (an unreachable point, no passing speed).
std::string RobotMapCsv(const RobotMap& map);
/// Reads RobotMapCsv's text back (`report --robot-map`). Throws InputError "SOURCE:LINE:
/// ..." for a missing first line or key, a missing column, or rows that are not a grid.
RobotMap ParseRobotMapCsv(std::string_view text, std::string_view source);

}  // namespace hrimpact
