// A compiled impact model: validated parameters and the constants the engine derives from
// them once (docs/model.md §3, §4), as MuJoCo's mjModel or Pinocchio's Model. Immutable,
// so one Model is shared by every thread; each thread simulates it with its own SimData
// (simulate.hpp).
//
//   const hrimpact::Model model(hrimpact::ModelParams(hrimpact::HumanParams{}));  // may throw
//   hrimpact::SimData data;  // one per thread
//   for (const hrimpact::Scenario& sc : scenarios) use(hrimpact::Simulate(model, sc, {}, data));
#pragma once

#include <variant>

#include "hrimpact/core/params.hpp"

namespace hrimpact {

namespace detail {

/// PMLA constants of the right-hand side and the stick/slip witness (docs/model.md §3):
/// products of parameters, so that a slip mode's friction torque is a multiply-add.
struct PmlaConstants {
  double inv_J = 0;    ///< 1/J [1/(kg m^2)]
  double Ns = 0;       ///< static friction torque limit PL Kcoul (1 + Kstat) [N m]
  double fr_coul = 0;  ///< PL Kcoul [N m]; times the slip direction in a slip mode
  double fr_stat = 0;  ///< PL Kcoul Kstat [N m]; idem
  double fr_rate = 0;  ///< -Kstri [s/rad]; idem
  double fr_visc = 0;  ///< PL Kvisc [N m s/rad]
  ContactLaw law = ContactLaw::kKelvinVoigt;  ///< the tissue law (docs/model.md §12)
};
PmlaConstants DerivePmla(const PmlaParams& p, ContactLaw law = ContactLaw::kKelvinVoigt);

/// Human-arm constants of the kinematics and the inertias (docs/model.md §4).
struct HumanConstants {
  double Rx = 0, Ry = 0;   ///< the elbow at rest [m]
  double J_const = 0;      ///< posture-independent part of J(φ2) [kg m^2]
  double J_elbow = 0;      ///< Ĵ [kg m^2]
  double inv_J_elbow = 0;  ///< 1/Ĵ
  double J_coupling = 0;   ///< m2 l1 l2 [kg m^2]
  double cos_phi0 = 0, sin_phi0 = 0;
  ContactLaw law = ContactLaw::kKelvinVoigt;  ///< the tissue law (docs/model.md §12)
};
HumanConstants DeriveHuman(const HumanParams& p, ContactLaw law = ContactLaw::kKelvinVoigt);

}  // namespace detail

/// A validated model of either kind with its derived constants. Building one costs a
/// validation and a few products (no heap), so a fit may build one per evaluation.
class Model {
 public:
  /// Validates `params` (ModelParams::Validate()); throws InputError naming the parameter
  /// ("parameter J = -1 [kg m^2] must be > 0").
  explicit Model(const ModelParams& params);

  ModelKind kind() const { return params_.kind(); }
  const ModelParams& params() const { return params_; }

  /// The engine's constants of this kind (std::bad_variant_access on the other kind).
  const detail::PmlaConstants& pmla_constants() const {
    return std::get<detail::PmlaConstants>(constants_);
  }
  const detail::HumanConstants& human_constants() const {
    return std::get<detail::HumanConstants>(constants_);
  }

 private:
  ModelParams params_;
  std::variant<detail::PmlaConstants, detail::HumanConstants> constants_;
};

}  // namespace hrimpact
