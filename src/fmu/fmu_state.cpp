// The FMU state's bytes: written field by field, read back with every field checked
// (fmu_state.hpp).
#include "fmu/fmu_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>

#include "hrimpact/util/error.hpp"
#include "util/zip_store.hpp"

namespace hrimpact::fmu {
namespace {

constexpr char kMagic[8] = {'h', 'r', 'i', 'm', 'p', 'F', 'M', 'U'};
constexpr std::uint32_t kVersion = 1;

// The checksum of a state: CRC-32 (the ZIP archive's) of the bytes before the trailer.
std::uint32_t Checksum(std::span<const unsigned char> bytes) {
  return Crc32(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string KindName(unsigned model, unsigned motion) {
  const bool known = model <= static_cast<unsigned>(ModelKind::kHuman) &&
                     motion <= static_cast<unsigned>(FmuMotion::kReactive);
  if (!known) return fmt::format("unknown kind (model {}, motion {})", model, motion);
  return fmt::format("hrimpact_{}_{}", ModelName(static_cast<ModelKind>(model)),
                     FmuMotionName(static_cast<FmuMotion>(motion)));
}

bool NeedsEngine(State s) {
  return s == State::kStepComplete || s == State::kTerminated || s == State::kError;
}

// The header and trailer: "" when `bytes` is a whole, intact state of `start`'s kind;
// `payload` is then its payload.
std::string CheckFrame(std::span<const unsigned char> bytes, const FmuConfig& start,
                       std::span<const unsigned char>& payload) {
  const std::size_t frame = kStateHeaderBytes + kStateTrailerBytes;
  if (bytes.size() < frame)
    return fmt::format("{} bytes are too few for an FMU state (at least {})", bytes.size(), frame);
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return "not an hrimpact FMU state (it does not start with the format's magic bytes)";
  StateReader h(bytes.subspan(sizeof kMagic, kStateHeaderBytes - sizeof kMagic));
  const std::uint32_t version = h.U32("version");
  const unsigned model = h.U8("model"), motion = h.U8("motion");
  const unsigned reserved = h.U8("reserved") | h.U8("reserved") << 8;
  const std::uint32_t size = h.U32("payload size");
  if (version != kVersion)
    return fmt::format("FMU state format version {}; this FMU reads version {}", version, kVersion);
  const unsigned want_model = static_cast<unsigned>(start.params.kind());
  const unsigned want_motion = static_cast<unsigned>(start.motion);
  if (model != want_model || motion != want_motion)
    return fmt::format("a state of {}, this FMU is {}", KindName(model, motion),
                       KindName(want_model, want_motion));
  if (reserved != 0) return "the header's reserved bytes are not 0";
  if (size != bytes.size() - frame)
    return fmt::format("payload size {} does not match the {} bytes given (a payload of {})", size,
                       bytes.size(), bytes.size() - frame);
  const std::size_t body = bytes.size() - kStateTrailerBytes;
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  const std::uint32_t computed = Checksum(bytes.first(body));
  if (stored != computed)
    return fmt::format(
        "checksum mismatch: the state is corrupted (CRC-32 {:08x} stored, {:08x} "
        "computed)",
        stored, computed);
  payload = bytes.subspan(kStateHeaderBytes, size);
  return {};
}

// The instance's fields, checked against each other.
InstanceFields ReadFields(StateReader& r, const FmuConfig& start, bool& has_engine) {
  InstanceFields f;
  f.state = static_cast<State>(r.Small("state", 0, static_cast<int>(State::kError)));
  f.start_time = r.Finite("start_time");
  f.stop_time = r.Finite("stop_time");
  f.time = r.Finite("time");
  f.stop_defined = r.Bool("stop_defined");
  has_engine = r.Bool("has_engine");
  if (!r.ok()) return f;
  // The slack fmi2DoStep allows for a master's summation of step sizes.
  const double slack = 1e-9 * std::max(1.0, std::abs(f.time));
  if (f.time < f.start_time - slack)
    r.Fail(fmt::format("field time: {} is before start_time {}", f.time, f.start_time));
  else if (f.stop_defined && !(f.stop_time > f.start_time))
    r.Fail(
        fmt::format("field stop_time: {} is not after start_time {}", f.stop_time, f.start_time));
  else if (f.stop_defined && f.time > f.stop_time + slack)
    r.Fail(fmt::format("field time: {} is past stop_time {}", f.time, f.stop_time));
  else if (has_engine != NeedsEngine(f.state) && f.state != State::kInitializationMode)
    r.Fail(fmt::format("field has_engine: {} does not fit state {}", has_engine ? 1 : 0,
                       static_cast<int>(f.state)));
  else if (start.motion != FmuMotion::kDriven && f.time - f.start_time > kMaxEndTime)
    r.Fail(fmt::format("field time: {} s after contact is more than {} s", f.time - f.start_time,
                       kMaxEndTime));
  // The driven inputs, by the same bounded check as fmi2SetReal's; a built-in motion
  // has none (they stay 0).
  f.s_in = r.Finite("s_in");
  f.v_in = r.Finite("v_in");
  for (const FmuVariable& v : FmuVariables(start)) {
    if (v.causality != "input" || !r.ok()) continue;
    if (std::string e = FmuCheckValue(v, v.name == "s" ? f.s_in : f.v_in); !e.empty())
      r.Fail("field " + e);
  }
  if (r.ok() && start.motion != FmuMotion::kDriven && (f.s_in != 0 || f.v_in != 0))
    r.Fail("field s_in, v_in: not 0 for a built-in motion");
  return f;
}

}  // namespace

void StateWriter::Raw(const void* p, std::size_t n) {
  const std::size_t at = bytes_.size();
  bytes_.resize(at + n);
  std::memcpy(bytes_.data() + at, p, n);
}

std::uint8_t StateReader::U8(std::string_view field) {
  const auto b = Raw(field, 1);
  return b.empty() ? 0 : b[0];
}

std::uint32_t StateReader::U32(std::string_view field) {
  std::uint32_t v = 0;
  const auto b = Raw(field, sizeof v);
  if (!b.empty()) std::memcpy(&v, b.data(), sizeof v);
  return v;
}

double StateReader::Finite(std::string_view field) {
  double v = 0;
  const auto b = Raw(field, sizeof v);
  if (b.empty()) return 0;
  std::memcpy(&v, b.data(), sizeof v);
  if (!std::isfinite(v)) {
    Fail(fmt::format("field {}: {} is not finite", field, v));
    return 0;
  }
  return v;
}

double StateReader::Real(std::string_view field, double lo, double hi) {
  const double v = Finite(field);
  if (ok() && !(v >= lo && v <= hi)) {
    Fail(fmt::format("field {}: {} is outside [{}, {}]", field, v, lo, hi));
    return 0;
  }
  return v;
}

int StateReader::Small(std::string_view field, int lo, int hi) {
  const auto b = Raw(field, 1);
  if (b.empty()) return lo;
  const int v = static_cast<int>(b[0]) + lo;
  if (v > hi) {
    Fail(fmt::format("field {}: {} is outside [{}, {}]", field, v, lo, hi));
    return lo;
  }
  return v;
}

std::span<const unsigned char> StateReader::Raw(std::string_view field, std::size_t n) {
  if (!ok()) return {};
  if (bytes_.size() - at_ < n) {
    Fail(fmt::format("field {}: the state ends {} bytes early", field, n - (bytes_.size() - at_)));
    return {};
  }
  const auto out = bytes_.subspan(at_, n);
  at_ += n;
  return out;
}

void StateReader::Fail(std::string why) {
  if (error_.empty()) error_ = std::move(why);
}

std::vector<unsigned char> EncodeFmuState(const InstanceFields& f, const FmuConfig& config,
                                          const Engine* engine) {
  StateWriter w;
  w.Raw(kMagic, sizeof kMagic);
  w.U32(kVersion);
  w.U8(static_cast<std::uint8_t>(config.params.kind()));
  w.U8(static_cast<std::uint8_t>(config.motion));
  w.U8(0);
  w.U8(0);
  w.U32(0);  // the payload's size, once known
  w.U8(static_cast<std::uint8_t>(f.state));
  w.F64(f.start_time);
  w.F64(f.stop_time);
  w.F64(f.time);
  w.U8(f.stop_defined ? 1 : 0);
  w.U8(engine != nullptr ? 1 : 0);
  w.F64(f.s_in);
  w.F64(f.v_in);
  const std::vector<FmuVariable> vars = FmuVariables(config);
  const auto n = std::count_if(vars.begin(), vars.end(),
                               [](const FmuVariable& v) { return v.causality == "parameter"; });
  w.U32(static_cast<std::uint32_t>(n));
  for (const FmuVariable& v : vars) {
    if (v.causality != "parameter") continue;
    double x = 0;
    FmuGetParameter(config, v.vr, x);
    w.F64(x);
  }
  if (engine) engine->Save(w);
  std::vector<unsigned char>& b = w.bytes();
  const auto size = static_cast<std::uint32_t>(b.size() - kStateHeaderBytes);
  std::memcpy(b.data() + kStateHeaderBytes - sizeof size, &size, sizeof size);
  w.U32(Checksum(b));
  return std::move(b);
}

std::string DecodeFmuState(std::span<const unsigned char> bytes, const FmuConfig& start,
                           DecodedFmuState& out) {
  std::span<const unsigned char> payload;
  if (std::string e = CheckFrame(bytes, start, payload); !e.empty()) return e;
  StateReader r(payload);
  bool has_engine = false;
  InstanceFields f = ReadFields(r, start, has_engine);
  const std::vector<FmuVariable> vars = FmuVariables(start);
  // The parameters, in the variables' order, each by its variable's bounded check.
  const auto n = std::count_if(vars.begin(), vars.end(),
                               [](const FmuVariable& v) { return v.causality == "parameter"; });
  const std::uint32_t saved = r.U32("parameters");
  if (r.ok() && saved != static_cast<std::uint32_t>(n))
    r.Fail(fmt::format("field parameters: {} saved, this FMU has {}", saved, n));
  FmuConfig config = start;
  for (const FmuVariable& v : vars) {
    if (v.causality != "parameter" || !r.ok()) continue;
    const double x = r.Finite(v.name);
    if (!r.ok()) break;
    if (std::string e = FmuCheckValue(v, x); !e.empty()) r.Fail("field " + e);
    FmuSetParameter(config, v.vr, x);
  }
  if (!r.ok()) return r.error();
  std::unique_ptr<Engine> engine;
  if (has_engine) {
    // An engine exists only for parameters that passed initialization.
    if (std::string e = config.Validate(); !e.empty())
      return fmt::format("the state's parameters are invalid: {}", e);
    try {
      engine = std::make_unique<Engine>(config);
    } catch (const std::exception& e) {
      return fmt::format("the state's parameters give no model: {}", e.what());
    }
    if (std::string e = engine->Restore(r); !e.empty()) return e;
    const double t = engine->time(), since = f.time - f.start_time;
    const double slack = 1e-9 * std::max(1.0, std::abs(f.time));
    const bool consistent =
        start.motion == FmuMotion::kDriven
            ? std::isnan(t) || (t >= f.start_time - slack && t <= f.time + slack)
            : std::abs(t - since) <= slack;
    if (!consistent)
      return fmt::format("field t: the model's time {} does not fit the FMU's time {}", t, f.time);
  }
  if (!r.at_end()) return "the state has bytes after its last field";
  out.fields = f;
  out.config = std::move(config);
  out.engine = std::move(engine);
  return {};
}

}  // namespace hrimpact::fmu
