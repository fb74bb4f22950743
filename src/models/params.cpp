// Parameter tables: names, units, meanings, fit bounds (docs/model.md §3, §4, §12).
#include "hrimpact/core/params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "hrimpact/core/error.hpp"
#include "util/name_table.hpp"

namespace hrimpact {
namespace {

// Order = docs/model.md's tables. Bounds are generous defaults for fits (log-space search).
constexpr std::array<ParamInfo, 10> kPmlaInfo{{
    {"J", "kg m^2", "lower arm inertia about the elbow (known, not fitted)", false, false, 1e-3,
     1.0},
    {"r", "m", "impact point to elbow axis (known, not fitted)", false, false, 0.01, 0.5},
    {"Kr", "N/m", "tissue stiffness", true, false, 100.0, 1e6},
    {"br", "N s/m", "tissue damping", true, true, 0.01, 1e3},
    {"b", "N m s/rad", "pneumatic cylinder damping", true, false, 1e-4, 10.0},
    {"PL", "m", "friction lever", true, false, 1e-4, 0.5},
    {"Kcoul", "N", "Coulomb friction", true, false, 0.1, 1e4},
    {"Kvisc", "N s/rad", "viscous friction", true, false, 1e-3, 1e3},
    {"Kstat", "1", "static excess over Coulomb (>= 0)", true, true, 1e-3, 10.0},
    {"Kstri", "s/rad", "Stribeck decay (>= 0)", true, true, 1e-2, 1e3},
}};
constexpr std::array<ParamInfo, 14> kHumanInfo{{
    {"m1", "kg", "upper arm mass", false, false, 0.1, 20},
    {"l1", "m", "upper arm length", false, false, 0.05, 1},
    {"r1", "m", "upper arm radius", false, false, 0.005, 0.2},
    {"m2", "kg", "lower arm mass", false, false, 0.1, 20},
    {"l2", "m", "lower arm length", false, false, 0.05, 1},
    {"r2", "m", "lower arm radius", false, false, 0.005, 0.2},
    {"phi0", "rad", "elbow angle at rest", false, false, 0.1, 3.1},
    {"r", "m", "impact point to elbow", false, false, 0.01, 1},
    {"Kr", "N/m", "tissue stiffness", true, false, 100.0, 1e6},
    {"br", "N s/m", "tissue damping", true, true, 1e-3, 1e3},
    {"b1", "N m s/rad", "shoulder damping", true, false, 0.01, 1e4},
    {"b2", "N m s/rad", "elbow damping", true, false, 1e-3, 1e3},
    {"K1", "N m", "shoulder static/Coulomb muscle torque", true, false, 1e-3, 100},
    {"K2", "N m", "elbow static/Coulomb muscle torque", true, false, 1e-3, 100},
}};

// Hunt–Crossley's tissue rows (docs/model.md §12), in the place of Kr, br. n is known
// (a property of the contact's geometry, 1.5 for Hertz), so a fit leaves it unless asked.
constexpr ParamInfo kKhInfo{"Kh", "N/m^n", "Hunt-Crossley tissue stiffness", true, false,
                            10.0, 1e9};
constexpr ParamInfo kNInfo{"n", "1", "Hunt-Crossley exponent (1 <= n <= 3)", false, false,
                           1.0, 3.0};
constexpr ParamInfo kLambdaInfo{"lambda", "s/m", "Hunt-Crossley damping (>= 0)", true, true,
                                1e-3,     1e2};

// A table with the Kelvin–Voigt rows Kr, br (at `at`, at + 1) replaced by Kh, n, lambda.
template <std::size_t M>
constexpr std::array<ParamInfo, M + 1> HuntCrossleyTable(const std::array<ParamInfo, M>& kv,
                                                         std::size_t at) {
  std::array<ParamInfo, M + 1> out{};
  std::size_t j = 0;
  for (std::size_t i = 0; i < M; ++i) {
    if (i == at) {
      out[j++] = kKhInfo;
      out[j++] = kNInfo;
      out[j++] = kLambdaInfo;
      ++i;  // br
      continue;
    }
    out[j++] = kv[i];
  }
  return out;
}
constexpr auto kPmlaHcInfo = HuntCrossleyTable(kPmlaInfo, 2);
constexpr auto kHumanHcInfo = HuntCrossleyTable(kHumanInfo, 8);

constexpr auto kContactLawNames =
    util::MakeNameTable<ContactLaw::kHuntCrossley>("kelvin-voigt", "hunt-crossley");

// Member pointers in the same order.
constexpr std::array<double PmlaParams::*, 10> kPmlaMembers{
    &PmlaParams::J,     &PmlaParams::r,    &PmlaParams::Kr,    &PmlaParams::br,
    &PmlaParams::b,     &PmlaParams::PL,   &PmlaParams::Kcoul, &PmlaParams::Kvisc,
    &PmlaParams::Kstat, &PmlaParams::Kstri};
constexpr std::array<double HumanParams::*, 14> kHumanMembers{
    &HumanParams::m1, &HumanParams::l1,   &HumanParams::r1, &HumanParams::m2, &HumanParams::l2,
    &HumanParams::r2, &HumanParams::phi0, &HumanParams::r,  &HumanParams::Kr, &HumanParams::br,
    &HumanParams::b1, &HumanParams::b2,   &HumanParams::K1, &HumanParams::K2};

// A parameter of the set: a member of the model's struct or of its Hunt–Crossley part.
template <class P>
struct Member {
  double P::*direct = nullptr;
  double HuntCrossleyParams::*hc = nullptr;
  double& Of(P& p) const { return direct ? p.*direct : p.hc.*hc; }
  double Of(const P& p) const { return direct ? p.*direct : p.hc.*hc; }
};
template <class P, std::size_t M>
constexpr std::array<Member<P>, M + 1> HuntCrossleyMembers(const std::array<double P::*, M>& kv,
                                                           std::size_t at) {
  std::array<Member<P>, M + 1> out{};
  std::size_t j = 0;
  for (std::size_t i = 0; i < M; ++i) {
    if (i == at) {
      out[j++].hc = &HuntCrossleyParams::Kh;
      out[j++].hc = &HuntCrossleyParams::n;
      out[j++].hc = &HuntCrossleyParams::lambda;
      ++i;
      continue;
    }
    out[j++].direct = kv[i];
  }
  return out;
}
constexpr auto kPmlaHcMembers = HuntCrossleyMembers(kPmlaMembers, 2);
constexpr auto kHumanHcMembers = HuntCrossleyMembers(kHumanMembers, 8);

}  // namespace

std::string_view ContactLawName(ContactLaw law) { return kContactLawNames.Name(law); }
std::optional<ContactLaw> ParseContactLaw(std::string_view name) {
  return kContactLawNames.Parse(name);
}

std::string_view ModelName(ModelKind kind) { return kind == ModelKind::kPmla ? "pmla" : "human"; }

std::optional<ModelKind> ParseModelKind(std::string_view name) {
  if (name == "pmla") return ModelKind::kPmla;
  if (name == "human") return ModelKind::kHuman;
  return std::nullopt;
}

ModelParams::ModelParams(ModelKind kind, ContactLaw law) : law_(law) {
  if (kind == ModelKind::kHuman) p_ = HumanParams{};
}

// The held parameters, or std::logic_error: asking a model for the other model's
// parameters is a programming error (a default set would silently simulate the wrong arm).
template <class P, class V>
static P& Held(V& v, std::string_view asked, ModelKind kind) {
  if (P* p = std::get_if<std::remove_const_t<P>>(&v)) return *p;
  throw std::logic_error(fmt::format("{} parameters asked of a {} model", asked, ModelName(kind)));
}
const PmlaParams& ModelParams::pmla() const { return Held<const PmlaParams>(p_, "pmla", kind()); }
const HumanParams& ModelParams::human() const {
  return Held<const HumanParams>(p_, "human", kind());
}
PmlaParams& ModelParams::pmla() { return Held<PmlaParams>(p_, "pmla", kind()); }
HumanParams& ModelParams::human() { return Held<HumanParams>(p_, "human", kind()); }
const HuntCrossleyParams& ModelParams::hunt_crossley() const {
  return kind() == ModelKind::kPmla ? pmla().hc : human().hc;
}

std::span<const ParamInfo> ModelParams::InfoFor(ModelKind kind, ContactLaw law) {
  const bool hc = law == ContactLaw::kHuntCrossley;
  if (kind == ModelKind::kPmla) return hc ? std::span<const ParamInfo>(kPmlaHcInfo) : kPmlaInfo;
  return hc ? std::span<const ParamInfo>(kHumanHcInfo) : kHumanInfo;
}

int ModelParams::IndexOf(std::string_view name) const {
  const auto info = Info();
  for (std::size_t i = 0; i < info.size(); ++i)
    if (info[i].name == name) return static_cast<int>(i);
  return -1;
}

double ModelParams::Get(std::size_t i) const {
  if (law_ == ContactLaw::kHuntCrossley)
    return kind() == ModelKind::kPmla ? kPmlaHcMembers.at(i).Of(pmla())
                                      : kHumanHcMembers.at(i).Of(human());
  return kind() == ModelKind::kPmla ? pmla().*kPmlaMembers.at(i) : human().*kHumanMembers.at(i);
}

void ModelParams::Set(std::size_t i, double v) {
  if (law_ == ContactLaw::kHuntCrossley) {
    if (kind() == ModelKind::kPmla)
      kPmlaHcMembers.at(i).Of(pmla()) = v;
    else
      kHumanHcMembers.at(i).Of(human()) = v;
  } else if (kind() == ModelKind::kPmla) {
    pmla().*kPmlaMembers.at(i) = v;
  } else {
    human().*kHumanMembers.at(i) = v;
  }
}

static std::string Known(const ModelParams& p) {
  std::string s;
  for (const auto& i : p.Info()) {
    if (!s.empty()) s += ", ";
    s += i.name;
  }
  return s;
}

double ModelParams::Get(std::string_view name) const {
  const int i = IndexOf(name);
  if (i < 0)
    throw InputError(fmt::format("unknown {} parameter '{}' (expected one of {})",
                                 ModelName(kind()), name, Known(*this)));
  return Get(static_cast<std::size_t>(i));
}

void ModelParams::Set(std::string_view name, double v) {
  const int i = IndexOf(name);
  if (i < 0)
    throw InputError(fmt::format("unknown {} parameter '{}' (expected one of {})",
                                 ModelName(kind()), name, Known(*this)));
  Set(static_cast<std::size_t>(i), v);
}

std::vector<std::string_view> ModelParams::FittedNames() const {
  std::vector<std::string_view> out;
  for (const auto& i : Info())
    if (i.fitted) out.push_back(i.name);
  return out;
}

std::string ModelParams::Validate() const {
  const auto info = Info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    const double v = Get(i);
    if (!std::isfinite(v)) return fmt::format("parameter {} = {} is not finite", info[i].name, v);
    if (info[i].allow_zero ? v < 0 : v <= 0)
      return fmt::format("parameter {} = {:g} [{}] must be {} 0", info[i].name, v, info[i].unit,
                         info[i].allow_zero ? ">=" : ">");
    if (std::abs(v) > 1e12)
      return fmt::format("parameter {} = {:g} [{}] is absurdly large", info[i].name, v,
                         info[i].unit);
  }
  if (law_ == ContactLaw::kHuntCrossley) {
    const double n = hunt_crossley().n;
    if (n < 1 || n > 3)
      return fmt::format("parameter n = {:g} [1] must be in [1, 3] (1.5: Hertz contact)", n);
  }
  if (const HumanParams* h = std::get_if<HumanParams>(&p_)) {
    if (h->r > h->l2)
      return fmt::format("parameter r = {:g} m must not exceed the lower arm length l2 = {:g} m",
                         h->r, h->l2);
    if (h->phi0 >= 3.14159265358979)
      return fmt::format("parameter phi0 = {:g} rad must be < pi", h->phi0);
  }
  return {};
}

}  // namespace hrimpact
