// The tissue's contact law, shared by both arm models (docs/model.md §2, §12): the force
// of the robot on the arm from the compression x and its rate x', its time derivative
// (for the extrema), and the contact witness of a unilateral law (private header).
//
//   kelvin-voigt   F = Kr x + br x'; bilateral (always) or unilateral (F = max(0, ·) while
//                  x > 0, 0 while x <= 0)
//   hunt-crossley  F = Kh x^n (1 + lambda x') while x > 0 and 1 + lambda x' > 0, else 0:
//                  unilateral by nature, whatever the scenario's Contact says
//
// A unilateral law has two modes, pushing and apart; the contact witness is positive
// while the mode holds and crosses zero where it ends (the engine locates it).
#pragma once

#include <algorithm>
#include <cmath>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

class TissueLaw {
 public:
  TissueLaw(ContactLaw law, Contact contact, double Kr, double br, const HuntCrossleyParams& hc)
      : hc_(law == ContactLaw::kHuntCrossley),
        unilateral_(hc_ || contact == Contact::kUnilateral),
        k_(hc_ ? hc.Kh : Kr),
        c_(hc_ ? hc.lambda : br),
        n_(hc.n),
        pow_(!hc_          ? Pow::kGeneral
             : hc.n == 1.0 ? Pow::kOne
             : hc.n == 1.5 ? Pow::kThreeHalves
             : hc.n == 2.0 ? Pow::kTwo
                           : Pow::kGeneral) {}

  /// The law has contact modes (unilateral Kelvin–Voigt, Hunt–Crossley).
  bool unilateral() const { return unilateral_; }
  bool hunt_crossley() const { return hc_; }

  /// The force in the given mode (`pushing` is ignored by a bilateral law).
  double Force(double x, double xd, bool pushing) const {
    if (!hc_) return (!unilateral_ || pushing) ? k_ * x + c_ * xd : 0.0;
    const double damp = 1.0 + c_ * xd;
    // In the pushing mode a stage of a step may look past the contact's end (x < 0),
    // where x^n is not real: the force is 0 there as the law says.
    return pushing && x > 0 && damp > 0 ? k_ * XPow(x) * damp : 0.0;
  }
  /// dF/dt in the given mode, from x' and x''.
  double ForceRate(double x, double xd, double xdd, bool pushing) const {
    if (!hc_) return (!unilateral_ || pushing) ? k_ * xd + c_ * xdd : 0.0;
    const double damp = 1.0 + c_ * xd;
    if (!(pushing && x > 0 && damp > 0)) return 0.0;
    const double xn = XPow(x);
    return k_ * (n_ * xn / x * xd * damp + xn * c_ * xdd);
  }
  /// The contact witness: positive while the mode holds; +1 for a bilateral law.
  /// Kelvin–Voigt: pushing, F itself; apart, -min(x, Kr x + br x'). Hunt–Crossley:
  /// pushing, min(x, 1 + lambda x'); apart, its negative.
  double Witness(double x, double xd, bool pushing) const {
    if (!unilateral_) return 1.0;
    const double g = hc_ ? std::min(x, 1.0 + c_ * xd) : k_ * x + c_ * xd;
    if (pushing) return g;
    return hc_ ? -g : -std::min(x, g);
  }
  /// The mode of a start at (x, x'): pushing when compressed, or at x = 0 with the
  /// force about to rise.
  bool StartsPushing(double x, double xd) const {
    if (!hc_) return x > 0 || (x == 0 && k_ * x + c_ * xd >= 0);
    const double damp = 1.0 + c_ * xd;
    return damp > 0 && (x > 0 || (x == 0 && xd > 0));
  }
  /// Whether the pushing mode's witness is the force itself (Kelvin–Voigt): the engine
  /// then also looks for a loss of contact between two steps' ends.
  bool WitnessIsForce() const { return unilateral_ && !hc_; }

 private:
  enum class Pow : unsigned char { kOne, kThreeHalves, kTwo, kGeneral };
  double XPow(double x) const {
    switch (pow_) {
      case Pow::kOne:
        return x;
      case Pow::kThreeHalves:
        return x * std::sqrt(x);
      case Pow::kTwo:
        return x * x;
      case Pow::kGeneral:
        break;
    }
    return std::pow(x, n_);
  }

  bool hc_, unilateral_;
  double k_, c_, n_;
  Pow pow_;
};

}  // namespace hrimpact::detail
