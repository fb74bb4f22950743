// The robot's motion of the keyword arguments as the library's MotionSpec: each argument
// converted to its typed value here, every check of the values the library's
// (ResolveMotion). A profile is a CSV path or arrays of knots (the library's checks).
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "bind.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/profile_csv.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

bool IsPath(const pb::handle& v) {
  return PyUnicode_Check(v.ptr()) || pb::hasattr(v, "__fspath__");
}

std::vector<double> Column1D(const pb::handle& v, const char* name) {
  const auto a = pb::array_t<double, pb::array::c_style | pb::array::forcecast>::ensure(v);
  if (!a || a.ndim() != 1)
    throw InputError(fmt::format("profile: {} must be a 1-D array of numbers", name));
  return {a.data(), a.data() + a.size()};
}

}  // namespace

ProfileKnots ProfileArrays(const pb::handle& profile) {
  std::vector<double> t, s, v;
  if (pb::hasattr(profile, "keys")) {  // a dict or a pandas.DataFrame of columns t, s[, v]
    const pb::object contains = profile.attr("__contains__");
    for (const char* name : {"t", "s"})
      if (!contains(name).cast<bool>())
        throw InputError(
            fmt::format("profile: no column '{}' (expected t [s], s [m], v [m/s])", name));
    t = Column1D(profile[pb::str("t")], "t");
    s = Column1D(profile[pb::str("s")], "s");
    if (contains("v").cast<bool>()) v = Column1D(profile[pb::str("v")], "v");
  } else if (pb::isinstance<pb::tuple>(profile) || pb::isinstance<pb::list>(profile)) {
    const auto cols = pb::reinterpret_borrow<pb::sequence>(profile);
    if (cols.size() != 2 && cols.size() != 3)
      throw InputError(fmt::format(
          "profile: expected the arrays (t, s) or (t, s, v) (got a sequence of {})", cols.size()));
    t = Column1D(cols[0], "t");
    s = Column1D(cols[1], "s");
    if (cols.size() == 3) v = Column1D(cols[2], "v");
  } else {  // an (n, 2) / (n, 3) array, one knot per row
    const auto a = pb::array_t<double, pb::array::c_style | pb::array::forcecast>::ensure(profile);
    if (!a || a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
      throw InputError(
          "profile: expected a CSV path, an (n, 2) or (n, 3) array of knots t [s], s [m][, v "
          "[m/s]], the arrays (t, s[, v]) or a dict/DataFrame with columns t, s[, v]");
    const auto n = static_cast<std::size_t>(a.shape(0)), w = static_cast<std::size_t>(a.shape(1));
    for (std::size_t i = 0; i < n; ++i) {
      t.push_back(a.data()[i * w]);
      s.push_back(a.data()[i * w + 1]);
      if (w == 3) v.push_back(a.data()[i * w + 2]);
    }
  }
  return MakeProfileKnots(std::move(t), std::move(s), std::move(v), "profile");
}

bool SetMotionKwarg(std::string_view name, const pb::handle& value, MotionKwargs& m) {
  MotionSpec& spec = m.spec.motion;
  // The quantities, each by name with its quantity (its unit when given as a str).
  struct Q {
    std::string_view name;
    std::optional<double> MotionSpec::*field;
    Quantity q;
  };
  static constexpr Q kQuantities[] = {
      {"depth", &MotionSpec::depth, Quantity::kLength},
      {"decel", &MotionSpec::decel, Quantity::kAcceleration},
      {"speed", &MotionSpec::speed, Quantity::kSpeed},
      {"detect_force", &MotionSpec::detect_force, Quantity::kForce},
      {"latency", &MotionSpec::latency, Quantity::kTime},
      {"brake", &MotionSpec::brake, Quantity::kAcceleration},
      {"retract_speed", &MotionSpec::retract_speed, Quantity::kSpeed},
      {"robot_mass", &MotionSpec::robot_mass, Quantity::kMass},
      {"drive_force", &MotionSpec::drive_force, Quantity::kForce}};
  for (const Q& q : kQuantities)
    if (name == q.name) {
      spec.*q.field = OptQuantity(value, name, q.q);
      m.field_given = m.field_given || !value.is_none();
      return true;
    }
  if (name == "motion") {
    if (value.is_none()) return true;  // RealtimeSession: no built-in motion
    const std::string text = Str(value, name);
    const auto kind = ParseMotionKind(text);
    if (!kind)
      throw InputError(fmt::format(
          "motion: unknown motion '{}' (expected decel, reactive or profile)", Shown(text)));
    spec.kind = *kind;
    m.motion_given = true;
  } else if (name == "after") {
    if (value.is_none()) return true;
    const std::string text = Str(value, name);
    const auto after = ParseAfterStop(text);
    if (!after)
      throw InputError(fmt::format("after: unknown '{}' (expected hold or retract)", Shown(text)));
    spec.after = *after;
    m.field_given = true;
  } else if (name == "profile") {
    if (value.is_none()) return true;
    spec.profile = std::make_shared<const ProfileKnots>(
        IsPath(value) ? LoadProfileCsv(Path(value, name)) : ProfileArrays(value));
    m.field_given = true;
  } else if (name == "contact") {
    m.spec.contact = ContactArg(Str(value, name));
  } else if (name == "contact_law") {
    if (value.is_none()) return true;  // the parameters' own
    const std::string text = Str(value, name);
    const auto law = ParseContactLaw(text);
    if (!law)
      throw InputError(fmt::format(
          "contact_law: unknown contact law '{}' (expected kelvin-voigt or hunt-crossley)",
          Shown(text)));
    m.contact_law = *law;
  } else {
    return false;
  }
  return true;
}

}  // namespace hrimpact::py
