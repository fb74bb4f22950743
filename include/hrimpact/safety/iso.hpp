// ISO/TS 15066:2016 Annex A body-model data and formulas beside the impact models.
//
// Units: forces [N], pressures [N/cm^2], areas [cm^2], stiffness [N/m] (the data file
// gives N/mm), masses [kg], speeds [m/s], energies [J], lengths [m].
//
//   hrimpact::IsoData iso = hrimpact::LoadIsoData(hrimpact::DefaultIsoDataPath());
//   const hrimpact::BodyRegion& arm = iso.Region("lower-arm");
//   hrimpact::PermissibleSpeed v = hrimpact::IsoSpeed(arm, {}, hrimpact::ContactType::kTransient,
//                                                     10.0, 0.0, std::nullopt);  // 1.339 m/s
//
// The verdict of a simulation against these limits: hrimpact/assessment.hpp.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// ISO/TS 15066 contact type: transient (free impact, limits = factor x quasi-static)
/// or quasi-static (clamping, pressing).
enum class ContactType { kTransient, kQuasiStatic };
/// "transient" / "quasi-static".
std::string_view ContactTypeName(ContactType c);
/// Parses "transient" / "quasi-static" (also "quasistatic", "qs"); nullopt otherwise.
std::optional<ContactType> ParseContactType(std::string_view name);

/// One specific body area of Table A.2 (e.g. "forearm muscle").
struct SpecificArea {
  std::string id;             ///< command-line id ("forearm-muscle")
  std::string name;           ///< as in Table A.2
  std::optional<int> number;  ///< its number in Figure A.2, when known
  double pressure_qs = 0;     ///< quasi-static pressure limit p_QS [N/cm^2]
};

/// One body region of Tables A.2/A.3 (e.g. "lower arm and wrist joint").
struct BodyRegion {
  std::string id;                   ///< command-line id ("lower-arm")
  std::string name;                 ///< as in Table A.2
  double force_qs = 0;              ///< quasi-static force limit F_QS [N]
  double stiffness = 0;             ///< effective spring constant k [N/m]
  double mass = 0;                  ///< effective mass m_H [kg]
  double transient_factor = 2.0;    ///< transient limit = factor x quasi-static [-]
  bool transient_allowed = true;    ///< false: transient contact not permitted (skull, face)
  std::string edition;              ///< edition the limits come from ("ISO/TS 15066:2016")
  std::vector<SpecificArea> sites;  ///< its specific areas (at least one)

  /// Throws InputError "region: transient contact with the ... is not permitted" unless
  /// transient_allowed. Every transient figure (limits, speeds, verdicts) calls it first.
  void RequireTransientAllowed() const;
  /// Force limit [N] for the contact type (the transient one only when allowed).
  double ForceLimit(ContactType c) const;
  /// Pressure limit [N/cm^2] of `site` for the contact type.
  double PressureLimit(ContactType c, const SpecificArea& site) const;
  /// The site by id or name; an empty name gives the site with the lowest pressure
  /// (the first one on ties). Throws InputError "site: unknown ..." listing the ids.
  const SpecificArea& Site(std::string_view id) const;
};

/// The content of a body-model data file (data/iso15066.toml).
struct IsoData {
  std::string source;                ///< file path (or name given to ParseIsoText)
  std::string standard;              ///< e.g. "ISO/TS 15066:2016"
  std::string also_in;               ///< later editions carrying the same table (may be empty)
  std::string tables;                ///< table citation
  std::vector<std::string> sources;  ///< where the figures were read, by name
  std::vector<BodyRegion> regions;   ///< sorted by id

  /// The region by id (or by its Table A.2 name). Throws InputError
  /// "region: unknown body region 'X' (expected one of ...)".
  const BodyRegion& Region(std::string_view id) const;
};

/// Reads a body-model data file. Throws InputError "FILE:LINE:COL: reason" on malformed
/// TOML, unknown keys, missing keys, wrong types and bad values (not finite, <= 0).
IsoData LoadIsoData(const std::string& path);
/// Same, from text; `source_name` is used in the messages.
IsoData ParseIsoText(std::string_view text, std::string_view source_name);
/// The bundled data file: $HRIMPACT_DATA_DIR/iso15066.toml when that environment
/// variable is set, else <executable>/../share/hrimpact/iso15066.toml when it exists,
/// else the source tree's data/iso15066.toml (compile-time HRIMPACT_DATA_DIR).
std::string DefaultIsoDataPath();

/// Robot effective mass m_R = M/2 + m_L [kg] (M: moving robot parts, m_L: payload + tool).
double RobotEffectiveMass(double robot_mass, double payload);
/// Reduced mass of the two-body system mu = (1/m_H + 1/m_R)^-1 [kg].
double ReducedMass(double human_mass, double robot_effective_mass);

/// ISO/TS 15066 permissible relative speed for a body region (spring-mass model).
struct PermissibleSpeed {
  ContactType contact = ContactType::kTransient;
  std::string site;                       ///< the site whose pressure was used
  double robot_effective_mass = 0;        ///< m_R [kg]
  double reduced_mass = 0;                ///< mu [kg]
  double force_limit = 0;                 ///< F_max [N]
  double pressure_limit = 0;              ///< p_max [N/cm^2]
  std::optional<double> area;             ///< contact area A [cm^2] when given
  double speed_force = 0;                 ///< v = F_max / sqrt(mu k) [m/s]
  std::optional<double> speed_pressure;   ///< v = p_max A / sqrt(mu k) [m/s] (with an area)
  double speed = 0;                       ///< the smaller: the permissible speed [m/s]
  std::string governing;                  ///< "force" or "pressure"
  double energy_force = 0;                ///< E = F_max^2 / (2k) [J]
  std::optional<double> energy_pressure;  ///< E = (p_max A)^2 / (2k) [J]
  double energy = 0;                      ///< energy limit of the governing case [J]
};

/// Permissible speed for a robot of moving mass `robot_mass` [kg] with `payload` [kg]
/// hitting `region` at `site` (empty: lowest pressure) with contact area `area` [cm^2].
/// Throws InputError naming the field (robot_mass, payload, area) for masses < 0
/// (robot_mass must be > 0) or area <= 0, and for transient contact where it is not
/// permitted (BodyRegion::RequireTransientAllowed).
PermissibleSpeed IsoSpeed(const BodyRegion& region, std::string_view site, ContactType contact,
                          double robot_mass, double payload, std::optional<double> area);
/// The same for a robot effective mass m_R [kg] known otherwise (from the robot's
/// dynamics: robot/robot.hpp) in place of M/2 + m_L. Throws InputError
/// "robot_effective_mass: ..." unless it is finite and > 0, and as IsoSpeed otherwise.
PermissibleSpeed IsoSpeedForMass(const BodyRegion& region, std::string_view site,
                                 ContactType contact, double robot_effective_mass,
                                 std::optional<double> area);

/// ISO/TS 15066 Annex A.3's spring model for a robot of effective mass m_R meeting the
/// body at contact speed v (the figure every finite-mass result is shown beside,
/// docs/model.md §11): its permissible transient speed, and its peak force
/// F = v sqrt(mu k) (written F_max v / v_perm with the permissible speed's own F_max and
/// sqrt(mu k)).
struct SpringModel {
  PermissibleSpeed permissible;  ///< IsoSpeedForMass(m_R), transient contact
  double contact_speed = 0;      ///< v [m/s]
  double peak_force = 0;         ///< v sqrt(mu k) [N]
};
/// Throws as IsoSpeedForMass, and InputError "contact_speed: ..." unless v is finite, >= 0.
SpringModel IsoSpringModel(const BodyRegion& region, std::string_view site,
                           double robot_effective_mass, double contact_speed,
                           std::optional<double> area);

/// The force limit a simulated transient peak force must stay within:
/// F_lim = min(transient force limit, transient pressure limit x area).
struct ForceLimit {
  double value = 0;                      ///< [N]
  std::string governing;                 ///< "force" or "pressure"
  double force = 0;                      ///< transient force limit [N]
  std::optional<double> pressure_force;  ///< transient pressure limit x area [N]
  std::string site;                      ///< site whose pressure was used
};
ForceLimit TransientForceLimit(const BodyRegion& region, std::string_view site,
                               std::optional<double> area);

/// The model's effective mass at the impact point in the direction of the contact force
/// [kg], from the inertia as the model uses it:
///   PMLA: J / r^2;
///   human: 1 / (Px^2 / J(phi2) + (r cos(phi1 + phi2))^2 / J_hat), the apparent mass of
///   the chain with the model's decoupled (diagonal) inertia diag(J(phi2), J_hat) and the
///   Jacobian of Py, dPy/d(phi1, phi2) = (-Px, -r cos(phi1 + phi2)), at the posture
///   (phi1, phi2) (the initial posture 0, 0 by default).
double ModelEffectiveMass(const ModelParams& params, double phi1 = 0, double phi2 = 0);

/// Energy the robot transferred to the arm (tissue and limb): W = ∫ F ds along the
/// simulated robot motion [J], for every motion (a reactive robot's braking and retract
/// included: a retract against a bilateral pull gives work back). Over [0, t_end], or to
/// the stop when it is known beforehand (decel, profile: nothing moves after it).
/// Computed by the trapezoid rule in s on a dense uniform grid of `intervals` intervals of
/// the simulation's continuous output.
struct EnergyResult {
  SimStatus status = SimStatus::kOk;
  std::string message;
  double work = 0;  ///< [J]
};
EnergyResult EnergyTransferred(const ModelParams& params, const Scenario& scenario,
                               const SimOptions& options, SimData& ws, int intervals = 20000);

/// Soft-tissue injury threshold on the impact energy density of the source paper's research
/// group (B. Povše et al., BioRob 2010, after DLR) [J/cm^2].
inline constexpr double kSoftTissueEnergyDensity = 2.52;

}  // namespace hrimpact
