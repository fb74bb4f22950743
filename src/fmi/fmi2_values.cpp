// FMI 2.0 co-simulation: get/set by value reference, FMU state, status queries.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "fmi2_instance.hpp"
#include "fmu/fmu_vr.hpp"
#include "hrimpact/core/error.hpp"

namespace hrimpact::fmu {
namespace {

constexpr std::initializer_list<State> kReadable = {
    State::kInitializationMode, State::kStepComplete, State::kTerminated, State::kError};
constexpr std::initializer_list<State> kWritable = {
    State::kInstantiated, State::kInitializationMode, State::kStepComplete};

// The variable of `vr` when it has type `type`; otherwise logs why and returns null.
const FmuVariable* Typed(const Instance& inst, const char* function, fmi2ValueReference vr,
                         FmiType type) {
  const FmuVariable* v = inst.Find(vr);
  if (v == nullptr) {
    inst.Error(fmt::format("{}: unknown value reference {}", function, vr));
    return nullptr;
  }
  if (v->type != type) {
    inst.Error(fmt::format("{}: variable {} (value reference {}) is {}", function, v->name, vr,
                           v->type == FmiType::kReal ? "a Real" : "an Integer"));
    return nullptr;
  }
  return v;
}

// The value of an output, input or parameter.
double ValueOf(Instance& inst, const FmuVariable& v) {
  if (v.causality == "parameter") {
    double x = 0;
    FmuGetParameter(inst.config, v.vr, x);
    return x;
  }
  if (v.causality == "input") return v.vr == kS ? inst.s_in : inst.v_in;
  const Outputs& o = inst.engine->outputs();
  switch (v.vr) {
    case kForce:
      return o.force;
    case kRenderForce:
      return o.render_force;
    case kX:
      return o.x;
    case kDisp:
      return o.disp;
    case kVel:
      return o.vel;
    case kPhi1:
      return o.phi1;
    case kOmega1:
      return o.omega1;
    case kPhi2:
      return o.phi2;
    case kOmega2:
      return o.omega2;
    case kPeakForce:
      return o.peak_force;
    case kMaxDisp:
      return o.max_disp;
    case kMode1:
      return o.mode1;
    case kMode2:
      return o.mode2;
    case kS:
      return o.s;
    default:
      return 0;
  }
}

template <typename T>
fmi2Status Get(fmi2Component c, const char* function, const fmi2ValueReference vr[], size_t n,
               T value[], FmiType type) {
  fmi2Status refused;
  Instance* inst = Checked(c, function, kReadable, refused);
  if (!inst) return refused;
  if (n > 0 && (vr == nullptr || value == nullptr))
    return inst->Error(fmt::format("{}: vr or value is NULL", function));
  return Guarded(inst, function, [&] {
    // Outputs in initialization mode are those at the start, from the current parameters.
    if (!inst->engine && BuildEngine(*inst) != fmi2OK) return fmi2Error;
    for (size_t i = 0; i < n; ++i) {
      const FmuVariable* v = Typed(*inst, function, vr[i], type);
      if (!v) return fmi2Error;
      value[i] = static_cast<T>(ValueOf(*inst, *v));
    }
    return fmi2OK;
  });
}

// Checks one assignment against the state machine (FMI 2.0 §4.2.4): parameters only
// before the end of initialization, inputs at any time, outputs never.
bool Settable(const Instance& inst, const char* function, const FmuVariable& v, double x) {
  if (v.causality == "output") {
    inst.Error(fmt::format("{}: {} is an output (it cannot be set)", function, v.name));
    return false;
  }
  if (v.causality == "parameter" && inst.state == State::kStepComplete) {
    inst.Error(
        fmt::format("{}: {} is a fixed parameter: it cannot be set after initialization "
                    "(fmi2Reset first)",
                    function, v.name));
    return false;
  }
  if (!std::isfinite(x)) {
    inst.Error(fmt::format("{}: {} = {} is not finite", function, v.name, x));
    return false;
  }
  return true;
}

template <typename T>
fmi2Status Set(fmi2Component c, const char* function, const fmi2ValueReference vr[], size_t n,
               const T value[], FmiType type) {
  fmi2Status refused;
  Instance* inst = Checked(c, function, kWritable, refused);
  if (!inst) return refused;
  if (n > 0 && (vr == nullptr || value == nullptr))
    return inst->Error(fmt::format("{}: vr or value is NULL", function));
  // All or nothing: check every assignment before applying any.
  for (size_t i = 0; i < n; ++i) {
    const FmuVariable* v = Typed(*inst, function, vr[i], type);
    if (!v || !Settable(*inst, function, *v, static_cast<double>(value[i]))) return fmi2Error;
    if (v->min && value[i] < *v->min)
      return inst->Error(
          fmt::format("{}: {} = {} is below its min {}", function, v->name, value[i], *v->min));
    if (v->max && value[i] > *v->max)
      return inst->Error(
          fmt::format("{}: {} = {} is above its max {}", function, v->name, value[i], *v->max));
  }
  for (size_t i = 0; i < n; ++i) {
    const FmuVariable* v = inst->Find(vr[i]);
    const double x = static_cast<double>(value[i]);
    if (v->causality == "input") {
      (v->vr == kS ? inst->s_in : inst->v_in) = x;
    } else {
      FmuSetParameter(inst->config, v->vr, x);
      inst->engine.reset();  // rebuilt from the new parameters
    }
  }
  return fmi2OK;
}

fmi2Status NoVariables(fmi2Component c, const char* function, const fmi2ValueReference vr[],
                       size_t n, std::initializer_list<State> allowed, const char* type) {
  fmi2Status refused;
  Instance* inst = Checked(c, function, allowed, refused);
  if (!inst) return refused;
  if (n == 0) return fmi2OK;
  return inst->Error(fmt::format("{}: unknown value reference {} (this FMU has no {} variables)",
                                 function, vr ? vr[0] : 0U, type));
}

// An FMU state: everything fmi2SetFMUstate restores, as plain bytes behind a header.
// The configuration is saved as its parameters' values in value-reference order (the
// instance's variables): FmuConfig itself is no plain bytes (its RobotMotion may share
// a profile's knots), and the parameters are all an importer can change of it.
constexpr std::size_t kMaxSavedParameters = 64;
struct SavedHeader {
  std::uint64_t magic;
  std::uint64_t size;  // of the whole blob
  State state;
  double start_time, stop_time, time, s_in, v_in;
  bool stop_defined, has_engine;
  std::uint32_t n_parameters;
  double parameters[kMaxSavedParameters];
};
static_assert(std::is_trivially_copyable_v<SavedHeader>);
constexpr std::uint64_t kMagic = 0x68726d4650554d32ULL;  // "hrmFPUM2"

std::size_t BlobSize() { return sizeof(SavedHeader) + Engine::StateSize(); }

void Save(const Instance& inst, unsigned char* blob) {
  SavedHeader h{kMagic,    BlobSize(), inst.state, inst.start_time,   inst.stop_time,
                inst.time, inst.s_in,  inst.v_in,  inst.stop_defined, inst.engine != nullptr,
                0,         {}};
  for (const FmuVariable& v : inst.variables) {
    if (v.causality != "parameter") continue;
    if (h.n_parameters == kMaxSavedParameters)
      throw InputError(fmt::format("more than {} parameters to save", kMaxSavedParameters));
    FmuGetParameter(inst.config, v.vr, h.parameters[h.n_parameters++]);
  }
  std::memcpy(blob, &h, sizeof h);
  if (inst.engine)
    inst.engine->SaveState(blob + sizeof h);
  else
    std::memset(blob + sizeof h, 0, Engine::StateSize());
}

fmi2Status Restore(Instance& inst, const unsigned char* blob, std::size_t size,
                   const char* function) {
  SavedHeader h;
  if (size < sizeof h) return inst.Error(fmt::format("{}: not an FMU state of this FMU", function));
  std::memcpy(&h, blob, sizeof h);
  // The instance's variables fix the model and the motion: a state of another FMU has
  // another parameter count or fails the engine's own check of its session state.
  const auto parameters =
      std::count_if(inst.variables.begin(), inst.variables.end(),
                    [](const FmuVariable& v) { return v.causality == "parameter"; });
  if (h.magic != kMagic || h.size != BlobSize() || size != BlobSize() ||
      h.n_parameters != static_cast<std::uint32_t>(parameters) || static_cast<int>(h.state) < 0 ||
      h.state > State::kError)
    return inst.Error(fmt::format("{}: not an FMU state of this FMU", function));
  FmuConfig config = inst.start;
  std::size_t i = 0;
  for (const FmuVariable& v : inst.variables)
    if (v.causality == "parameter" && !FmuSetParameter(config, v.vr, h.parameters[i++]))
      return inst.Error(fmt::format("{}: not an FMU state of this FMU", function));
  std::unique_ptr<Engine> engine;
  if (h.has_engine) {
    engine = std::make_unique<Engine>(config);
    if (std::string e = engine->RestoreState(blob + sizeof h); !e.empty())
      return inst.Error(fmt::format("{}: {}", function, e));
  }
  inst.state = h.state;
  inst.start_time = h.start_time;
  inst.stop_time = h.stop_time;
  inst.time = h.time;
  inst.s_in = h.s_in;
  inst.v_in = h.v_in;
  inst.stop_defined = h.stop_defined;
  inst.config = std::move(config);
  inst.engine = std::move(engine);
  return fmi2OK;
}

struct Blob {
  std::vector<unsigned char> bytes;
};

constexpr std::initializer_list<State> kAnyState = {
    State::kInstantiated, State::kInitializationMode, State::kStepComplete, State::kTerminated,
    State::kError};

// A status query (fmi2Get*Status): the answer when the kind is one the FMU reports on,
// otherwise fmi2Discard with a warning saying which kinds it reports.
template <class T>
fmi2Status StatusReply(fmi2Component c, bool reported, T* value, T answer, const char* why) {
  auto* inst = static_cast<Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  if (reported && value != nullptr) {
    *value = answer;
    return fmi2OK;
  }
  inst->Log(fmi2Discard, kLogWarning, why);
  return fmi2Discard;
}

}  // namespace
}  // namespace hrimpact::fmu

namespace fmu = hrimpact::fmu;
using hrimpact::FmiType;

extern "C" {

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  return fmu::Get(c, "fmi2GetReal", vr, n, v, FmiType::kReal);
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer v[]) {
  return fmu::Get(c, "fmi2GetInteger", vr, n, v, FmiType::kInteger);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean[]) {
  return fmu::NoVariables(c, "fmi2GetBoolean", vr, n, fmu::kReadable, "Boolean");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String[]) {
  return fmu::NoVariables(c, "fmi2GetString", vr, n, fmu::kReadable, "String");
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
  return fmu::Set(c, "fmi2SetReal", vr, n, v, FmiType::kReal);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer v[]) {
  return fmu::Set(c, "fmi2SetInteger", vr, n, v, FmiType::kInteger);
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean[]) {
  return fmu::NoVariables(c, "fmi2SetBoolean", vr, n, fmu::kWritable, "Boolean");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String[]) {
  return fmu::NoVariables(c, "fmi2SetString", vr, n, fmu::kWritable, "String");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* state) {
  fmi2Status refused;
  fmu::Instance* inst = fmu::Checked(c, "fmi2GetFMUstate", fmu::kAnyState, refused);
  if (!inst) return refused;
  if (state == nullptr) return inst->Error("fmi2GetFMUstate: FMUstate is NULL");
  return fmu::Guarded(inst, "fmi2GetFMUstate", [&] {
    auto* blob = static_cast<fmu::Blob*>(*state);
    if (blob == nullptr) blob = new fmu::Blob;  // else overwrite the given one (FMI 2.0)
    blob->bytes.resize(fmu::BlobSize());
    fmu::Save(*inst, blob->bytes.data());
    *state = blob;
    return fmi2OK;
  });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  fmi2Status refused;
  fmu::Instance* inst = fmu::Checked(c, "fmi2SetFMUstate", fmu::kAnyState, refused);
  if (!inst) return refused;
  if (state == nullptr) return inst->Error("fmi2SetFMUstate: FMUstate is NULL");
  const auto* blob = static_cast<const fmu::Blob*>(state);
  return fmu::Guarded(inst, "fmi2SetFMUstate", [&] {
    return fmu::Restore(*inst, blob->bytes.data(), blob->bytes.size(), "fmi2SetFMUstate");
  });
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  if (c == nullptr) return fmi2Error;
  if (state == nullptr) return fmi2OK;
  delete static_cast<fmu::Blob*>(*state);
  *state = nullptr;
  return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  if (state == nullptr || size == nullptr)
    return inst->Error("fmi2SerializedFMUstateSize: FMUstate or size is NULL");
  *size = static_cast<const fmu::Blob*>(state)->bytes.size();
  return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  if (state == nullptr || bytes == nullptr)
    return inst->Error("fmi2SerializeFMUstate: FMUstate or bytes is NULL");
  const auto& b = static_cast<const fmu::Blob*>(state)->bytes;
  if (size < b.size())
    return inst->Error(
        fmt::format("fmi2SerializeFMUstate: {} bytes given, {} needed", size, b.size()));
  std::memcpy(bytes, b.data(), b.size());
  return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate* state) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  if (state == nullptr || bytes == nullptr)
    return inst->Error("fmi2DeSerializeFMUstate: bytes or FMUstate is NULL");
  // Checked like a state from fmi2GetFMUstate, before anything is allocated for it.
  fmu::SavedHeader h;
  if (size != fmu::BlobSize() || (std::memcpy(&h, bytes, sizeof h), h.magic != fmu::kMagic))
    return inst->Error(
        fmt::format("fmi2DeSerializeFMUstate: {} bytes are no serialized state "
                    "of this FMU",
                    size));
  auto* blob = new fmu::Blob;
  blob->bytes.assign(reinterpret_cast<const unsigned char*>(bytes),
                     reinterpret_cast<const unsigned char*>(bytes) + size);
  *state = blob;
  return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[],
                                        fmi2Real[]) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  return inst->Error(
      "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                       const fmi2Integer[], const fmi2Real[]) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  return inst->Error(
      "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false; "
      "the robot speed is the input v)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2Integer[], fmi2Real[]) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  return inst->Error("fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status* value) {
  return fmu::StatusReply(c, false, value, fmi2OK,
                          "fmi2GetStatus: no asynchronous step to report on");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  auto* inst = static_cast<fmu::Instance*>(c);
  return fmu::StatusReply(c, s == fmi2LastSuccessfulTime, value, inst ? inst->time : 0.0,
                          "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer* value) {
  return fmu::StatusReply(c, false, value, 0, "fmi2GetIntegerStatus: no integer status");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  // fmi2Terminated is always false: the FMU never asks to stop the simulation.
  return fmu::StatusReply(c, s == fmi2Terminated, value, fmi2False,
                          "fmi2GetBooleanStatus: only fmi2Terminated");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String* value) {
  return fmu::StatusReply<fmi2String>(c, false, value, nullptr,
                                      "fmi2GetStringStatus: no string status");
}

}  // extern "C"
