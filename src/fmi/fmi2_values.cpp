// FMI 2.0 co-simulation: get/set by value reference, FMU state, status queries.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

#include "fmi2_instance.hpp"
#include "fmu/fmu_vr.hpp"
#include "hrimpact/util/error.hpp"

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
    case kTDetect:
      return o.t_detect;
    case kTStop:
      return o.t_stop;
    case kStatus:
      return static_cast<int>(o.status);
    case kMode1:
      return o.mode1;
    case kMode2:
      return o.mode2;
    case kS:
      return o.s;
    case kV:
      return o.v;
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
      const double x = ValueOf(*inst, *v);
      // The engine's outputs are finite; should one not be, no value is better than it.
      if (!std::isfinite(x))
        return inst->Error(fmt::format("{}: {} is not finite ({})", function, v->name, x));
      value[i] = static_cast<T>(x);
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
  if (std::string e = FmuCheckValue(v, x); !e.empty()) {
    inst.Error(fmt::format("{}: {}", function, e));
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

// An FMU state: the bytes of fmu_state.hpp's format, the same in memory and serialized.
// The tag tells a state of this library from any other pointer an importer might pass.
struct Blob {
  static constexpr std::uint64_t kTag = 0x68726d4650554d53ULL;
  std::uint64_t tag = kTag;
  std::vector<unsigned char> bytes;
};

const Blob* BlobOf(fmi2FMUstate state) {
  const auto* blob = static_cast<const Blob*>(state);
  return blob != nullptr && blob->tag == Blob::kTag ? blob : nullptr;
}

std::vector<unsigned char> Save(const Instance& inst) {
  const InstanceFields f{inst.state,        inst.start_time, inst.stop_time, inst.time,
                         inst.stop_defined, inst.s_in,       inst.v_in};
  return EncodeFmuState(f, inst.config, inst.engine.get());
}

fmi2Status Restore(Instance& inst, std::span<const unsigned char> bytes, const char* function) {
  DecodedFmuState d;
  if (std::string e = DecodeFmuState(bytes, inst.start, d); !e.empty())
    return inst.Error(fmt::format("{}: {}", function, e));
  inst.state = d.fields.state;
  inst.start_time = d.fields.start_time;
  inst.stop_time = d.fields.stop_time;
  inst.time = d.fields.time;
  inst.s_in = d.fields.s_in;
  inst.v_in = d.fields.v_in;
  inst.stop_defined = d.fields.stop_defined;
  inst.config = std::move(d.config);
  inst.engine = std::move(d.engine);
  return fmi2OK;
}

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
    // A given state is overwritten (FMI 2.0); it must be one of ours.
    auto* blob = static_cast<fmu::Blob*>(*state);
    if (blob != nullptr && fmu::BlobOf(blob) == nullptr)
      return inst->Error("fmi2GetFMUstate: *FMUstate is no state of this FMU");
    std::vector<unsigned char> bytes = fmu::Save(*inst);
    if (blob == nullptr) blob = new fmu::Blob;
    blob->bytes = std::move(bytes);
    *state = blob;
    return fmi2OK;
  });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  fmi2Status refused;
  fmu::Instance* inst = fmu::Checked(c, "fmi2SetFMUstate", fmu::kAnyState, refused);
  if (!inst) return refused;
  const fmu::Blob* blob = fmu::BlobOf(state);
  if (blob == nullptr) return inst->Error("fmi2SetFMUstate: FMUstate is NULL or no FMU state");
  return fmu::Guarded(inst, "fmi2SetFMUstate",
                      [&] { return fmu::Restore(*inst, blob->bytes, "fmi2SetFMUstate"); });
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  if (c == nullptr) return fmi2Error;
  if (state == nullptr || *state == nullptr) return fmi2OK;
  if (fmu::BlobOf(*state) == nullptr)
    return static_cast<fmu::Instance*>(c)->Error("fmi2FreeFMUstate: FMUstate is no FMU state");
  delete static_cast<fmu::Blob*>(*state);
  *state = nullptr;
  return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  const fmu::Blob* blob = fmu::BlobOf(state);
  if (blob == nullptr || size == nullptr)
    return inst->Error("fmi2SerializedFMUstateSize: FMUstate (or size) is NULL or no FMU state");
  *size = blob->bytes.size();
  return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size) {
  auto* inst = static_cast<fmu::Instance*>(c);
  if (inst == nullptr) return fmi2Error;
  const fmu::Blob* blob = fmu::BlobOf(state);
  if (blob == nullptr || bytes == nullptr)
    return inst->Error("fmi2SerializeFMUstate: FMUstate (or bytes) is NULL or no FMU state");
  const auto& b = blob->bytes;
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
  // Checked whole (header, checksum, every field) before it is accepted: a state that
  // fmi2SetFMUstate would refuse is refused here.
  const std::span<const unsigned char> in(reinterpret_cast<const unsigned char*>(bytes), size);
  return fmu::Guarded(inst, "fmi2DeSerializeFMUstate", [&] {
    fmu::DecodedFmuState d;
    if (std::string e = fmu::DecodeFmuState(in, inst->start, d); !e.empty())
      return inst->Error(fmt::format("fmi2DeSerializeFMUstate: {}", e));
    auto blob = std::make_unique<fmu::Blob>();
    blob->bytes.assign(in.begin(), in.end());
    *state = blob.release();
    return fmi2OK;
  });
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
