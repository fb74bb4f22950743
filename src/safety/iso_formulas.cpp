// ISO/TS 15066 formulas (permissible speed, force limit) and their model counterparts
// (effective mass at the impact point, energy transferred) (iso.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {

double RobotEffectiveMass(double robot_mass, double payload) { return 0.5 * robot_mass + payload; }

double ReducedMass(double human_mass, double robot_effective_mass) {
  return 1.0 / (1.0 / human_mass + 1.0 / robot_effective_mass);
}

PermissibleSpeed IsoSpeed(const BodyRegion& region, std::string_view site_id, ContactType contact,
                          double robot_mass, double payload, std::optional<double> area) {
  if (!std::isfinite(robot_mass) || robot_mass <= 0)
    throw InputError(fmt::format("robot_mass: must be a finite number > 0 (got {})", robot_mass));
  if (!std::isfinite(payload) || payload < 0)
    throw InputError(fmt::format("payload: must be a finite number >= 0 (got {})", payload));
  return IsoSpeedForMass(region, site_id, contact, RobotEffectiveMass(robot_mass, payload), area);
}

SpringModel IsoSpringModel(const BodyRegion& region, std::string_view site,
                           double robot_effective_mass, double contact_speed,
                           std::optional<double> area) {
  if (!(std::isfinite(contact_speed) && contact_speed >= 0))
    throw InputError(
        fmt::format("contact_speed: must be a finite number >= 0 (got {})", contact_speed));
  SpringModel f;
  f.permissible =
      IsoSpeedForMass(region, site, ContactType::kTransient, robot_effective_mass, area);
  f.contact_speed = contact_speed;
  f.peak_force = f.permissible.force_limit * contact_speed / f.permissible.speed_force;
  return f;
}

PermissibleSpeed IsoSpeedForMass(const BodyRegion& region, std::string_view site_id,
                                 ContactType contact, double robot_effective_mass,
                                 std::optional<double> area) {
  if (!std::isfinite(robot_effective_mass) || robot_effective_mass <= 0)
    throw InputError(fmt::format("robot_effective_mass: must be a finite number > 0 (got {})",
                                 robot_effective_mass));
  if (area && (!std::isfinite(*area) || *area <= 0))
    throw InputError(fmt::format("area: must be a finite number > 0 (got {})", *area));
  if (contact == ContactType::kTransient) region.RequireTransientAllowed();
  const SpecificArea& site = region.Site(site_id);
  PermissibleSpeed v;
  v.contact = contact;
  v.site = site.id;
  v.robot_effective_mass = robot_effective_mass;
  v.reduced_mass = ReducedMass(region.mass, v.robot_effective_mass);
  v.force_limit = region.ForceLimit(contact);
  v.pressure_limit = region.PressureLimit(contact, site);
  v.area = area;
  const double root = std::sqrt(v.reduced_mass * region.stiffness);
  v.speed_force = v.force_limit / root;
  v.energy_force = v.force_limit * v.force_limit / (2 * region.stiffness);
  v.speed = v.speed_force;
  v.energy = v.energy_force;
  v.governing = "force";
  if (area) {
    const double fp = v.pressure_limit * *area;
    v.speed_pressure = fp / root;
    v.energy_pressure = fp * fp / (2 * region.stiffness);
    if (*v.speed_pressure < v.speed_force) {
      v.speed = *v.speed_pressure;
      v.energy = *v.energy_pressure;
      v.governing = "pressure";
    }
  }
  return v;
}

ForceLimit TransientForceLimit(const BodyRegion& region, std::string_view site_id,
                               std::optional<double> area) {
  if (area && (!std::isfinite(*area) || *area <= 0))
    throw InputError(fmt::format("area: must be a finite number > 0 (got {})", *area));
  region.RequireTransientAllowed();
  const SpecificArea& site = region.Site(site_id);
  ForceLimit f;
  f.site = site.id;
  f.force = region.ForceLimit(ContactType::kTransient);
  f.value = f.force;
  f.governing = "force";
  if (area) {
    f.pressure_force = region.PressureLimit(ContactType::kTransient, site) * *area;
    if (*f.pressure_force < f.force) {
      f.value = *f.pressure_force;
      f.governing = "pressure";
    }
  }
  return f;
}

// ---------------------------------------------------------------------------------------
// Model side.

double ModelEffectiveMass(const ModelParams& params, double phi1, double phi2) {
  if (params.kind() == ModelKind::kPmla) {
    const PmlaParams& p = params.pmla();
    return p.J / (p.r * p.r);
  }
  const HumanParams& p = params.human();
  // The same inertia as src/models/human.cpp: J(φ2) of eq. 21 (cylinder (1/12) m l²), Ĵ.
  const double j1 =
      0.25 * (p.m1 * p.r1 * p.r1 + p.m2 * p.r2 * p.r2) + p.m1 * p.l1 * p.l1 / 3 +
      p.m2 * p.l2 * p.l2 / 12 +
      p.m2 * (p.l1 * p.l1 + 0.25 * p.l2 * p.l2 - p.l1 * p.l2 * std::cos(p.phi0 + phi2));
  const double j2 = 0.25 * p.m2 * p.r2 * p.r2 + p.m2 * p.l2 * p.l2 / 3;
  const double Rx = -p.l1 * std::cos(p.phi0), Ry = -p.l1 * std::sin(p.phi0);
  const double ax = Rx + p.r * std::cos(phi2), ay = Ry - p.r * std::sin(phi2);
  const double Px = std::cos(phi1) * ax + std::sin(phi1) * ay;
  const double lever2 = p.r * std::cos(phi1 + phi2);
  return 1.0 / (Px * Px / j1 + lever2 * lever2 / j2);
}

EnergyResult EnergyTransferred(const ModelParams& params, const Scenario& scenario,
                               const SimOptions& options, SimData& ws, int intervals) {
  EnergyResult out;
  Scenario sc = scenario;
  // The robot at rest for good transfers nothing more (s' = 0): a motion whose stop is
  // known beforehand (decel, profile) ends the integral there; a reactive one's stop
  // depends on the run, so it covers the whole window.
  if (sc.robot.kind != MotionKind::kReactive) sc.t_end = std::min(sc.robot.StopTime(), sc.t_end);
  SimOptions opt = options;
  opt.sampling = Sampling::Grid(sc.t_end / std::max(intervals, 2));
  const SimResult& res = Simulate(params, sc, opt, ws);
  out.status = res.status;
  out.message = res.message;
  if (res.status != SimStatus::kOk) return out;
  // W = ∫ F ds along the simulated robot motion (trapezoid rule in s on the dense grid).
  const auto& s = res.samples;
  double w = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    w += 0.5 * (s[i - 1].force + s[i].force) * (s[i].s - s[i - 1].s);
  out.work = w;
  return out;
}

}  // namespace hrimpact
