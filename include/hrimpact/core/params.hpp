// Model parameters: small value types a fit or a sweep swaps (docs/model.md §3, §4, §12).
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hrimpact {

/// Which impact model.
enum class ModelKind { kPmla, kHuman };

/// "pmla" / "human".
std::string_view ModelName(ModelKind kind);
/// Parses "pmla" / "human"; returns nullopt otherwise.
std::optional<ModelKind> ParseModelKind(std::string_view name);

/// The tissue's contact law (docs/model.md §12). Kelvin–Voigt is the paper's (§2);
/// Hunt–Crossley's damping vanishes with the compression, so its force starts at 0 at
/// first contact and never pulls (it is unilateral by nature).
enum class ContactLaw : std::uint8_t {
  kKelvinVoigt,   ///< F = Kr x + br x'
  kHuntCrossley,  ///< F = max(0, Kh x^n (1 + lambda x')) for x > 0, 0 otherwise
};
/// "kelvin-voigt" / "hunt-crossley".
std::string_view ContactLawName(ContactLaw law);
std::optional<ContactLaw> ParseContactLaw(std::string_view name);

/// Hunt–Crossley's parameters, the same for both models (docs/model.md §12). The defaults
/// are each model's [choice] (docs/model.md §12): n = 1.5 (Hertz), Kh and lambda fitted
/// to the Kelvin–Voigt defaults' impact at h = 20 mm, a = 3 m/s².
struct HuntCrossleyParams {
  double Kh;      ///< stiffness [N/m^n], > 0
  double n;       ///< exponent [1], 1 <= n <= 3
  double lambda;  ///< damping [s/m], >= 0
};

/// Parameters of the PMLA (passive mechanical lower arm, 1 DOF elbow), docs/model.md §3.
struct PmlaParams {
  double J = 0.040;                          ///< lower-arm inertia about the elbow [kg m^2]
  double r = 0.16;                           ///< impact point to elbow axis [m]
  double Kr = 5000.0;                        ///< tissue stiffness [N/m]
  double br = 20.0;                          ///< tissue damping [N s/m], >= 0
  double b = 0.2;                            ///< pneumatic cylinder damping [N m s/rad]
  double PL = 0.02;                          ///< friction lever [m]
  double Kcoul = 100.0;                      ///< Coulomb friction [N]
  double Kvisc = 5.0;                        ///< viscous friction [N s/rad]
  double Kstat = 0.5;                        ///< static excess over Coulomb [-], >= 0
  double Kstri = 10.0;                       ///< Stribeck decay [s/rad], >= 0
  HuntCrossleyParams hc{kPmlaHuntCrossley};  ///< used with ContactLaw::kHuntCrossley
  static constexpr HuntCrossleyParams kPmlaHuntCrossley{4.0e4, 1.5, 1.0};
};

/// Parameters of the 2-DOF human arm model (shoulder + elbow), docs/model.md §4.
struct HumanParams {
  double m1 = 2.0;                            ///< upper-arm mass [kg]
  double l1 = 0.28;                           ///< upper-arm length [m]
  double r1 = 0.045;                          ///< upper-arm radius [m]
  double m2 = 1.6;                            ///< lower-arm mass [kg]
  double l2 = 0.27;                           ///< lower-arm length [m]
  double r2 = 0.035;                          ///< lower-arm radius [m]
  double phi0 = std::numbers::pi / 2;         ///< elbow angle at rest [rad]
  double r = 0.135;                           ///< impact point to elbow [m]
  double Kr = 9162.7;                         ///< tissue stiffness [N/m]
  double br = 0.56749;                        ///< tissue damping [N s/m], >= 0
  double b1 = 51.829;                         ///< shoulder damping [N m s/rad]
  double b2 = 1.939;                          ///< elbow damping [N m s/rad]
  double K1 = 0.51367;                        ///< shoulder static/Coulomb muscle torque [N m]
  double K2 = 0.57373;                        ///< elbow static/Coulomb muscle torque [N m]
  HuntCrossleyParams hc{kHumanHuntCrossley};  ///< used with ContactLaw::kHuntCrossley
  static constexpr HuntCrossleyParams kHumanHuntCrossley{1.0e5, 1.5, 0.5};
};

/// Description of one parameter: its name (as in docs/model.md and the TOML files), unit,
/// meaning, whether the paper fits it, whether zero is allowed, and default fit bounds.
struct ParamInfo {
  std::string_view name;
  std::string_view unit;
  std::string_view meaning;
  bool fitted;      ///< estimated from experiments in the paper
  bool allow_zero;  ///< true for br, Kstat, Kstri, lambda (>= 0); all others must be > 0
  double lower;     ///< default lower bound for fits (in the parameter's unit)
  double upper;     ///< default upper bound for fits
};

/// Parameters of either model, addressable by name. A small value type (no heap) holding
/// exactly one model's parameters: pmla() on a human model (or human() on a PMLA) is a
/// programming error and throws std::logic_error, never a silent default.
///
/// The contact law is part of the set: it decides which tissue parameters the set names
/// (Kelvin–Voigt: Kr, br; Hunt–Crossley: Kh, n, lambda in their place), so that a
/// parameter file, a fit and a sweep address exactly the parameters that are simulated.
class ModelParams {
 public:
  ModelParams() = default;
  explicit ModelParams(ModelKind kind, ContactLaw law = ContactLaw::kKelvinVoigt);
  explicit ModelParams(const PmlaParams& p, ContactLaw law = ContactLaw::kKelvinVoigt)
      : p_(p), law_(law) {}
  explicit ModelParams(const HumanParams& p, ContactLaw law = ContactLaw::kKelvinVoigt)
      : p_(p), law_(law) {}

  ModelKind kind() const { return p_.index() == 0 ? ModelKind::kPmla : ModelKind::kHuman; }
  ContactLaw contact_law() const { return law_; }
  /// Switches the law; the values of both laws' parameters are kept.
  void set_contact_law(ContactLaw law) { law_ = law; }
  /// The Hunt–Crossley parameters of either model.
  const HuntCrossleyParams& hunt_crossley() const;
  /// The parameters of this kind; throw std::logic_error on the other kind.
  const PmlaParams& pmla() const;
  const HumanParams& human() const;
  PmlaParams& pmla();
  HumanParams& human();

  /// Descriptions of this model's parameters, in the order of docs/model.md's table
  /// (with Hunt–Crossley: Kh, n, lambda in the place of Kr, br).
  std::span<const ParamInfo> Info() const { return InfoFor(kind(), law_); }
  static std::span<const ParamInfo> InfoFor(ModelKind kind,
                                            ContactLaw law = ContactLaw::kKelvinVoigt);
  /// Number of parameters.
  std::size_t size() const { return Info().size(); }
  /// Index of a parameter by name, or -1.
  int IndexOf(std::string_view name) const;
  /// Value by index (order of Info()).
  double Get(std::size_t index) const;
  void Set(std::size_t index, double value);
  /// Value by name; throws InputError naming the parameter if unknown.
  double Get(std::string_view name) const;
  void Set(std::string_view name, double value);
  /// Names of the parameters the paper fits (PMLA: 8, human: 6).
  std::vector<std::string_view> FittedNames() const;

  /// Checks every value (finite, > 0 or >= 0 as ParamInfo says, 1 <= n <= 3, geometry
  /// consistent).
  /// Returns an empty string when valid, otherwise a one-line reason naming the parameter.
  std::string Validate() const;

 private:
  std::variant<PmlaParams, HumanParams> p_{};
  ContactLaw law_ = ContactLaw::kKelvinVoigt;
};

}  // namespace hrimpact
