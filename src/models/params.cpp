// Parameter tables: names, units, meanings, fit bounds (docs/model.md §3, §4).
#include "hrimpact/core/params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "hrimpact/core/error.hpp"

namespace hrimpact {
namespace {

// Order = docs/model.md's tables. Bounds are generous defaults for fits (log-space search).
constexpr std::array<ParamInfo, 10> kPmlaInfo{{
    {"J", "kg m^2", "lower arm inertia about the elbow (known, not fitted)", false, false, 1e-3,
     1.0},
    {"r", "m", "impact point to elbow axis (known, not fitted)", false, false, 0.01, 0.5},
    {"Kr", "N/m", "tissue stiffness", true, false, 100.0, 1e6},
    {"br", "N s/m", "tissue damping", true, false, 0.01, 1e3},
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
    {"br", "N s/m", "tissue damping", true, false, 1e-3, 1e3},
    {"b1", "N m s/rad", "shoulder damping", true, false, 0.01, 1e4},
    {"b2", "N m s/rad", "elbow damping", true, false, 1e-3, 1e3},
    {"K1", "N m", "shoulder static/Coulomb muscle torque", true, false, 1e-3, 100},
    {"K2", "N m", "elbow static/Coulomb muscle torque", true, false, 1e-3, 100},
}};

// Member pointers in the same order.
constexpr std::array<double PmlaParams::*, 10> kPmlaMembers{
    &PmlaParams::J,     &PmlaParams::r,    &PmlaParams::Kr,    &PmlaParams::br,
    &PmlaParams::b,     &PmlaParams::PL,   &PmlaParams::Kcoul, &PmlaParams::Kvisc,
    &PmlaParams::Kstat, &PmlaParams::Kstri};
constexpr std::array<double HumanParams::*, 14> kHumanMembers{
    &HumanParams::m1, &HumanParams::l1,   &HumanParams::r1, &HumanParams::m2, &HumanParams::l2,
    &HumanParams::r2, &HumanParams::phi0, &HumanParams::r,  &HumanParams::Kr, &HumanParams::br,
    &HumanParams::b1, &HumanParams::b2,   &HumanParams::K1, &HumanParams::K2};

}  // namespace

std::string_view ModelName(ModelKind kind) { return kind == ModelKind::kPmla ? "pmla" : "human"; }

std::optional<ModelKind> ParseModelKind(std::string_view name) {
  if (name == "pmla") return ModelKind::kPmla;
  if (name == "human") return ModelKind::kHuman;
  return std::nullopt;
}

ModelParams::ModelParams(ModelKind kind) {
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

std::span<const ParamInfo> ModelParams::InfoFor(ModelKind kind) {
  if (kind == ModelKind::kPmla) return kPmlaInfo;
  return kHumanInfo;
}

int ModelParams::IndexOf(std::string_view name) const {
  const auto info = Info();
  for (std::size_t i = 0; i < info.size(); ++i)
    if (info[i].name == name) return static_cast<int>(i);
  return -1;
}

double ModelParams::Get(std::size_t i) const {
  return kind() == ModelKind::kPmla ? pmla().*kPmlaMembers.at(i) : human().*kHumanMembers.at(i);
}

void ModelParams::Set(std::size_t i, double v) {
  if (kind() == ModelKind::kPmla)
    pmla().*kPmlaMembers.at(i) = v;
  else
    human().*kHumanMembers.at(i) = v;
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
