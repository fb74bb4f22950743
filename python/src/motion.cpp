// The robot's motion of the keyword arguments: the command-line tool's own motion flags
// (apps/motion_flags.hpp) given the arguments' texts, so that every check and message is
// the tool's, with the flags' names said as the arguments' ("--detect-force" ->
// "detect_force"). A profile is a CSV path or arrays of knots (the library's checks).
#include <fmt/format.h>

#include <cctype>
#include <optional>
#include <utility>
#include <vector>

#include "bind.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/simulate.hpp"
#include "motion_args.hpp"

namespace hrimpact::py {

std::string FlagText(const pb::handle& v) {
  if (v.is_none()) return {};
  if (pb::isinstance<pb::str>(v)) return v.cast<std::string>();
  return fmt::format("{}", v.cast<double>());
}

std::string KwargNames(std::string_view message) {
  std::string out;
  out.reserve(message.size());
  for (std::size_t i = 0; i < message.size(); ++i) {
    const bool starts =
        i == 0 || std::string_view(" (/'\"").find(message[i - 1]) != std::string_view::npos;
    if (starts && message.substr(i, 2) == "--" && i + 2 < message.size() &&
        std::islower(static_cast<unsigned char>(message[i + 2]))) {
      for (i += 2; i < message.size() &&
                   (std::islower(static_cast<unsigned char>(message[i])) ||
                    std::isdigit(static_cast<unsigned char>(message[i])) || message[i] == '-');
           ++i)
        out += message[i] == '-' ? '_' : message[i];
      --i;
      continue;
    }
    out += message[i];
  }
  return out;
}

namespace {

bool IsPath(const pb::handle& v) {
  return pb::isinstance<pb::str>(v) || pb::isinstance<pb::bytes>(v) || pb::hasattr(v, "__fspath__");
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

cli::MotionArgs MotionArgTexts(const std::string& motion, const pb::handle& speed,
                               const pb::handle& detect_force, const pb::handle& latency,
                               const pb::handle& brake, const std::string& after,
                               const pb::handle& retract_speed,
                               std::string (*text)(const pb::handle&)) {
  cli::MotionArgs a;
  a.motion = motion;
  a.speed = text(speed);
  a.detect_force = text(detect_force);
  a.latency = text(latency);
  a.brake = text(brake);
  a.after = after;
  a.retract_speed = text(retract_speed);
  return a;
}

bool SetMotionKwarg(std::string_view name, const pb::handle& value, SimulateKwargs& k) {
  using K = SimulateKwargs;
  // The quantities and the profile (kept as given), then the texts, each by name.
  static constexpr std::string_view kObjectNames[] = {
      "depth", "decel", "speed", "detect_force", "latency", "brake", "retract_speed", "profile"};
  static constexpr pb::object K::*kObjects[] = {&K::depth,         &K::decel,   &K::speed,
                                                &K::detect_force,  &K::latency, &K::brake,
                                                &K::retract_speed, &K::profile};
  static constexpr std::string_view kTextNames[] = {"motion", "after", "contact"};
  static constexpr std::string K::*kTexts[] = {&K::motion, &K::after, &K::contact};
  for (std::size_t i = 0; i < std::size(kObjectNames); ++i)
    if (name == kObjectNames[i]) {
      k.*kObjects[i] = pb::reinterpret_borrow<pb::object>(value);
      return true;
    }
  for (std::size_t i = 0; i < std::size(kTextNames); ++i)
    if (name == kTextNames[i]) {
      k.*kTexts[i] = value.cast<std::string>();
      return true;
    }
  return false;
}

cli::MotionArgs MotionTexts(const SimulateKwargs& k, std::optional<ProfileKnots>& knots) {
  cli::MotionArgs a = MotionArgTexts(k.motion, k.speed, k.detect_force, k.latency, k.brake, k.after,
                                     k.retract_speed, &FlagText);
  if (!k.profile.is_none()) {
    if (IsPath(k.profile)) {
      a.profile = PathArg(k.profile);
    } else {
      a.profile = "(arrays)";  // names them in a refusal ("profile: not used by ...")
      if (k.motion == "profile") knots = ProfileArrays(k.profile);
    }
  }
  return a;
}

RobotMotion MotionArg(const SimulateKwargs& k) {
  // The common call, the paper's motion given as numbers: when the library's check of a
  // depth and deceleration passes (it is at least as strict as the flags' parsing, and a
  // number's shortest text parses back to itself), the flags would give these very
  // values; their text round trip is skipped (a third of the call's overhead).
  const auto number = [](const pb::object& v) {
    return PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr());
  };
  if (k.motion == "decel" && k.after == "hold" && number(k.depth) && number(k.decel) &&
      k.speed.is_none() && k.detect_force.is_none() && k.latency.is_none() && k.brake.is_none() &&
      k.retract_speed.is_none() && k.profile.is_none()) {
    const double h = k.depth.cast<double>(), a = k.decel.cast<double>();
    if (ValidateDepthDecel(h, a).empty()) return RobotMotion::Decel(h, a);
  }
  std::optional<ProfileKnots> knots;
  const cli::MotionArgs a = MotionTexts(k, knots);
  return WithKwargNames([&] {
    return cli::ParseMotionFlags(a, FlagText(k.depth), FlagText(k.decel), std::move(knots));
  });
}

}  // namespace hrimpact::py
