// hrimpact.robot: a URDF robot's effective mass at a contact point and permissible-speed
// maps over its workspace (docs/robot.md), as numpy arrays.
#include "hrimpact/robot/robot.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <thread>

#include "args.hpp"
#include "bind.hpp"
#include "hrimpact/robot/map.hpp"
#include "limit_args.hpp"

namespace hrimpact::py {

namespace {

Vec3 Vec(const std::vector<double>& v, const char* field) {
  if (v.size() != 3)
    throw InputError(fmt::format("{}: expected 3 numbers (got {})", field, v.size()));
  return {v[0], v[1], v[2]};
}

pb::dict MassDict(const RobotModel& robot, const EffectiveMass& m, const PermissibleSpeed& v,
                  const PermissibleSpeed& v_iso) {
  pb::dict d;
  std::vector<std::string> joints;
  for (const auto& j : robot.joints()) joints.push_back(j.name);
  d["effective_mass"] = m.effective_mass;
  d["iso_effective_mass"] = m.iso_mass;
  d["moving_mass"] = m.moving_mass;
  d["payload"] = m.payload;
  d["position"] = pb::module_::import("numpy").attr("array")(m.position);
  d["direction"] = pb::module_::import("numpy").attr("array")(m.direction);
  d["joints"] = joints;
  d["speed_limit"] = v.speed;
  d["iso_speed_limit"] = v_iso.speed;
  return d;
}

// map()'s model-based limit: limit()'s keyword arguments with the map's region, site and
// area (none without model=); returns the ISO data, checked against the region.
IsoData MapModelArgs(const std::optional<std::string>& model, const pb::kwargs& kw,
                     const std::string& region, const std::string& site, std::optional<double> area,
                     RobotMapOptions& o) {
  if (!model) {
    for (const auto& [k, v] : kw)
      throw pb::type_error(
          fmt::format("map() got an unexpected keyword argument '{}' (limit()'s arguments need "
                      "model='pmla' or 'human')",
                      KeyName(k)));
    return LoadIsoData(DefaultIsoData());
  }
  pb::dict limit_kw;
  std::optional<double> drive_force;  // goes with m_u at each point (BuildRobotMap checks it)
  for (const auto& [k, v] : kw) {
    const std::string_view name = KeyName(k);
    if (name == "robot_mass")
      throw InputError("robot_mass: not used by map() (the robot's mass is its m_u at each point)");
    if (name == "drive_force")
      drive_force = OptQuantity(v, name, Quantity::kForce);
    else
      limit_kw[k] = v;
  }
  limit_kw["region"] = region;
  limit_kw["site"] = site;
  limit_kw["area"] = area ? pb::cast(*area) : pb::none();
  const SafetyKwargs s = ParseSafetyKwargs("limit", *model, limit_kw);
  MapModel mm;
  mm.params = s.params;
  LimitArgs(s, mm.scenario, mm.limit);
  if (drive_force) mm.scenario.robot.drive_force = *drive_force;
  o.model = std::move(mm);
  o.iso.allow_other_region = s.options.allow_other_region;
  return IsoArgs(s);
}

}  // namespace

void RegisterRobot(pb::module_& m) {
  pb::module_ r = m.def_submodule(
      "robot", "A URDF robot's effective mass at a contact point; permissible-speed maps.");
  r.def(
      "mass",
      [](const std::string& urdf, const std::string& tip, const std::vector<double>& q,
         const std::vector<double>& direction, const std::vector<double>& offset, double payload,
         const std::string& region, const std::string& site, std::optional<double> area) {
        const RobotModel robot = RobotModel::Load(urdf);
        RobotContact c(robot, {.link = tip, .offset = Vec(offset, "offset"), .payload = payload});
        const EffectiveMass em = c.Mass(q, Vec(direction, "direction"));
        if (!em.singular.empty())
          RaiseSimulationError(SimStatus::kInvalidInput, "m_u is unbounded: " + em.singular);
        const IsoData iso = LoadIsoData(DefaultIsoData());
        const BodyRegion& reg = iso.Region(region);
        return MassDict(
            robot, em, IsoSpeedForMass(reg, site, ContactType::kTransient, em.effective_mass, area),
            IsoSpeedForMass(reg, site, ContactType::kTransient, em.iso_mass, area));
      },
      pb::arg("urdf"), pb::kw_only(), pb::arg("tip"), pb::arg("q"), pb::arg("direction"),
      pb::arg("offset") = std::vector<double>{0, 0, 0}, pb::arg("payload") = 0.0,
      pb::arg("region") = "lower-arm", pb::arg("site") = "", pb::arg("area") = pb::none(),
      R"(The effective mass m_u [kg] of the robot in the URDF file `urdf` at the contact point
(link `tip` + `offset` [m] in its frame, carrying `payload` [kg]) in the unit direction
`direction` (root frame), at the joint positions `q` (every moving joint in file order,
rad or m), as `hrimpact robot mass --json`: a dict with effective_mass,
iso_effective_mass (ISO/TS 15066 A.3's M/2 + m_L), moving_mass, payload, position [m],
direction, joints, speed_limit (ISO's permissible speed with m_R = m_u) and
iso_speed_limit (with M/2 + m_L) [m/s] for `region`.)");
  r.def(
      "map",
      [](const std::string& urdf, const std::string& tip, const std::vector<double>& seed,
         const std::vector<double>& lower, const std::vector<double>& upper,
         const std::vector<int>& steps, const std::vector<double>& direction,
         const std::vector<double>& offset, double payload, bool keep_orientation,
         const std::string& region, const std::string& site, std::optional<double> area,
         int threads, const std::optional<std::string>& model, const pb::kwargs& kw) {
        RobotMapOptions o;
        const IsoData iso = MapModelArgs(model, kw, region, site, area, o);
        const RobotModel robot = RobotModel::Load(urdf);
        if (steps.size() != 3)
          throw InputError(fmt::format("steps: expected 3 counts (got {})", steps.size()));
        o.grid = {.lower = Vec(lower, "lower"),
                  .upper = Vec(upper, "upper"),
                  .steps = {steps[0], steps[1], steps[2]}};
        o.direction = Vec(direction, "direction");
        o.seed = seed;
        o.keep_orientation = keep_orientation;
        o.iso.region = region;
        o.iso.site = site;
        o.iso.area = area;
        o.threads = threads > 0
                        ? threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        RobotMap map;
        {
          pb::gil_scoped_release nogil;
          map = BuildRobotMap(
              robot, {.link = tip, .offset = Vec(offset, "offset"), .payload = payload}, iso, o);
        }
        const std::size_t n = map.points.size();
        pb::array_t<double> x(n), y(n), z(n), mu(n), v(n), vm(n);
        pb::list bound;
        pb::array_t<bool> reach(n);
        for (std::size_t i = 0; i < n; ++i) {
          const RobotMapPoint& p = map.points[i];
          x.mutable_at(i) = p.target[0];
          y.mutable_at(i) = p.target[1];
          z.mutable_at(i) = p.target[2];
          reach.mutable_at(i) = p.reachable;
          const double nan = std::numeric_limits<double>::quiet_NaN();
          mu.mutable_at(i) = p.reachable ? p.effective_mass : nan;
          v.mutable_at(i) = p.reachable ? p.iso_speed : nan;
          vm.mutable_at(i) = p.model_speed.value_or(nan);
          if (p.reachable && p.model_status != SimStatus::kOk)
            RaiseSimulationError(p.model_status, "the limit search failed at a map point");
          bound.append(p.reachable ? pb::cast(p.model_bound) : pb::none());
        }
        pb::dict d;
        d["x"] = x, d["y"] = y, d["z"] = z, d["reachable"] = reach, d["effective_mass"] = mu;
        d["iso_speed"] = v;
        if (model) d["model_speed"] = vm, d["model_bound"] = bound;
        return d;
      },
      pb::arg("urdf"), pb::kw_only(), pb::arg("tip"), pb::arg("seed"), pb::arg("lower"),
      pb::arg("upper"), pb::arg("steps"), pb::arg("direction"),
      pb::arg("offset") = std::vector<double>{0, 0, 0}, pb::arg("payload") = 0.0,
      pb::arg("keep_orientation") = true, pb::arg("region") = "lower-arm", pb::arg("site") = "",
      pb::arg("area") = pb::none(), pb::arg("threads") = 0, pb::arg("model") = pb::none(),
      R"(A permissible-speed map over a grid of contact points (`hrimpact robot map`): steps
(nx, ny, nz) points from `lower` to `upper` [m] (1 step: a plane, equal bounds), reached
by inverse kinematics from `seed`. Returns a dict column -> numpy array, one entry per
point in grid order (x fastest): x, y, z [m], reachable (bool), effective_mass [kg] and
iso_speed [m/s] (NaN where unreachable); the GIL is released while it runs.
With model ('pmla' or 'human') and limit()'s motion arguments (motion, decel, detect_force,
latency, brake, after, retract_speed, contact, params, t_end, max_depth, min_speed,
max_speed, drive_force, allow_other_region; not robot_mass: it is m_u), also model_speed [m/s]: the model's largest passing
contact speed with the finite robot mass m_R = m_u at each point (NaN where none passes
or unreachable), and model_bound (limit()'s bound: 'fail', 'invalid', 'range', 'none';
None where unreachable).)");
}

}  // namespace hrimpact::py
