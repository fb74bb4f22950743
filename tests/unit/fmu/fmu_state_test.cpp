// The FMU state's format (src/fmu/fmu_state.hpp): every byte of a serialized state is
// checked (a corrupted byte is refused with fmi2Error and a message, in every kind of
// FMU), and each field is checked on its own before it is used.
#include "fmu/fmu_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "fmu/fmu_vr.hpp"
#include "fmu_importer.hpp"
#include "hrimpact/core/realtime.hpp"
#include "util/zip_store.hpp"

namespace hrimpact {
namespace {

using testing::FmuLog;
using testing::UnpackedFmu;

struct Kind {
  const char* name;
  const char* args;
  bool driven;
};
constexpr Kind kKinds[] = {
    {"decel", "--model pmla --motion decel --depth 20mm --decel 3", false},
    {"reactive", "--model human --motion reactive --speed 0.3 --detect-force 30 --brake 4", false},
    {"driven", "--model pmla --motion driven", true},
};

// A few steps into the impact (a driven FMU fed a ramp at 0.2 m/s).
void StepInto(UnpackedFmu& f, fmi2Component c, const Kind& kind, int steps, double& t) {
  for (int k = 0; k < steps; ++k, t += 1e-3) {
    if (kind.driven) {
      ASSERT_EQ(f.SetReal(c, "s", 0.2 * t), fmi2OK);
      ASSERT_EQ(f.SetReal(c, "v", 0.2), fmi2OK);
    }
    ASSERT_EQ(f.fmi2DoStep(c, t, 1e-3, fmi2True), fmi2OK) << t;
  }
}

std::vector<fmi2Byte> Serialized(UnpackedFmu& f, fmi2Component c) {
  fmi2FMUstate st = nullptr;
  EXPECT_EQ(f.fmi2GetFMUstate(c, &st), fmi2OK);
  std::size_t size = 0;
  EXPECT_EQ(f.fmi2SerializedFMUstateSize(c, st, &size), fmi2OK);
  std::vector<fmi2Byte> bytes(size);
  EXPECT_EQ(f.fmi2SerializeFMUstate(c, st, bytes.data(), size), fmi2OK);
  f.fmi2FreeFMUstate(c, &st);
  return bytes;
}

// Every byte of a serialized state, changed in turn, is refused (fmi2Error with a logged
// message) and never reaches the instance, which steps on from its own state.
TEST(FmuState, EveryCorruptedByteIsRefusedInEveryKind) {
  for (const Kind& k : kKinds) {
    SCOPED_TRACE(k.name);
    UnpackedFmu f = UnpackedFmu::Make(std::string("state_") + k.name, k.args);
    fmi2Component c = f.Start("state");
    ASSERT_NE(c, nullptr);
    double t = 0;
    StepInto(f, c, k, 20, t);
    const std::vector<fmi2Byte> good = Serialized(f, c);
    ASSERT_GT(good.size(), 24u);
    FmuLog().clear();
    std::size_t refused = 0;
    for (std::size_t i = 0; i < good.size(); ++i) {
      for (int flip : {0x01, 0x80, 0xff}) {
        std::vector<fmi2Byte> bad = good;
        bad[i] = static_cast<fmi2Byte>(bad[i] ^ flip);
        fmi2FMUstate st = nullptr;
        const fmi2Status s = f.fmi2DeSerializeFMUstate(c, bad.data(), bad.size(), &st);
        EXPECT_EQ(s, fmi2Error) << "byte " << i << " ^ " << flip;
        EXPECT_EQ(st, nullptr);
        if (s == fmi2Error) ++refused;
        if (s == fmi2OK) {
          EXPECT_EQ(f.fmi2SetFMUstate(c, st), fmi2OK);
          f.fmi2FreeFMUstate(c, &st);
        }
      }
    }
    EXPECT_EQ(refused, 3 * good.size());
    EXPECT_EQ(FmuLog().size(), refused);  // one message each
    EXPECT_NE(FmuLog().front().find("logStatusError: fmi2DeSerializeFMUstate: "), std::string::npos)
        << FmuLog().front();
    // Cut short or extended: refused too.
    for (std::size_t n : {std::size_t{0}, std::size_t{3}, good.size() - 1}) {
      fmi2FMUstate st = nullptr;
      EXPECT_EQ(f.fmi2DeSerializeFMUstate(c, good.data(), n, &st), fmi2Error) << n;
    }
    std::vector<fmi2Byte> longer = good;
    longer.push_back(0);
    fmi2FMUstate st = nullptr;
    EXPECT_EQ(f.fmi2DeSerializeFMUstate(c, longer.data(), longer.size(), &st), fmi2Error);
    // The good state restores, and the instance steps on from it.
    ASSERT_EQ(f.fmi2DeSerializeFMUstate(c, good.data(), good.size(), &st), fmi2OK);
    ASSERT_EQ(f.fmi2SetFMUstate(c, st), fmi2OK);
    f.fmi2FreeFMUstate(c, &st);
    StepInto(f, c, k, 2, t);
    EXPECT_TRUE(std::isfinite(f.Real(c, "force")));
    f.fmi2FreeInstance(c);
  }
}

// A state of another kind of FMU is refused, naming both kinds.
TEST(FmuState, AStateOfAnotherKindIsRefused) {
  UnpackedFmu a = UnpackedFmu::Make("kind_a", kKinds[0].args);
  UnpackedFmu b =
      UnpackedFmu::Make("kind_b", "--model human --motion decel --depth 20mm --decel 3");
  fmi2Component ca = a.Start("a"), cb = b.Start("b");
  ASSERT_TRUE(ca && cb);
  const std::vector<fmi2Byte> bytes = Serialized(a, ca);
  fmi2FMUstate st = nullptr;
  FmuLog().clear();
  EXPECT_EQ(b.fmi2DeSerializeFMUstate(cb, bytes.data(), bytes.size(), &st), fmi2Error);
  ASSERT_FALSE(FmuLog().empty());
  EXPECT_NE(
      FmuLog().back().find("a state of hrimpact_pmla_decel, this FMU is hrimpact_human_decel"),
      std::string::npos)
      << FmuLog().back();
  a.fmi2FreeInstance(ca);
  b.fmi2FreeInstance(cb);
}

// ---- the fields, each checked on its own (bytes whose checksum is made to match)

namespace fmu = hrimpact::fmu;

FmuConfig Config(FmuMotion motion) {
  FmuConfig c;
  c.motion = motion;
  c.robot = RobotMotion::Decel(0.02, 3.0);
  if (motion == FmuMotion::kReactive)
    c.robot.reactive = {.speed = 0.3, .detect_force = 30, .latency = 0.01, .brake = 4};
  return c;
}

// The state of an instance 10 ms after contact (driven: after ticks at 0 and 1 ms).
std::vector<unsigned char> Encoded(const FmuConfig& c) {
  fmu::Engine e(c);
  fmu::InstanceFields f{.state = fmu::State::kStepComplete, .time = 0.01};
  if (c.motion == FmuMotion::kDriven) {
    EXPECT_EQ(e.Advance(0, 0, 0.2), "");
    EXPECT_EQ(e.Advance(1e-3, 2e-4, 0.2), "");
    f.s_in = 4e-4;
    f.v_in = 0.2;
  } else {
    EXPECT_EQ(e.Advance(0.01, 0, 0), "");
  }
  return fmu::EncodeFmuState(f, c, &e);
}

// `bytes` with `value` at `offset` and the checksum made to match.
template <class T>
std::vector<unsigned char> Patched(std::vector<unsigned char> bytes, std::size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof value);
  const std::size_t body = bytes.size() - fmu::kStateTrailerBytes;
  const std::uint32_t crc =
      Crc32(std::string_view(reinterpret_cast<const char*>(bytes.data()), body));
  std::memcpy(bytes.data() + body, &crc, sizeof crc);
  return bytes;
}

std::string Decode(const std::vector<unsigned char>& bytes, const FmuConfig& c) {
  fmu::DecodedFmuState d;
  return fmu::DecodeFmuState(bytes, c, d);
}

TEST(FmuState, EachFieldIsCheckedBeforeUse) {
  const FmuConfig c = Config(FmuMotion::kDecel);
  const std::vector<unsigned char> good = Encoded(c);
  fmu::DecodedFmuState d;
  ASSERT_EQ(fmu::DecodeFmuState(good, c, d), "");
  ASSERT_NE(d.engine, nullptr);
  EXPECT_EQ(d.fields.time, 0.01);
  // The payload's fields (fmu_state.cpp's order) at their offsets after the header.
  const std::size_t h = fmu::kStateHeaderBytes;
  const std::size_t state = h, start = h + 1, stop = h + 9, time = h + 17, has_engine = h + 26,
                    s_in = h + 27, n_params = h + 43, first_param = h + 47;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::vector<unsigned char> bytes;
    std::string message;
  };
  const Case cases[] = {
      {Patched(good, state, std::uint8_t{9}), "field state: 9 is outside [0, 4]"},
      {Patched(good, start, nan), "field start_time: nan is not finite"},
      {Patched(good, time, -1.0), "field time: -1 is before start_time 0"},
      {Patched(good, time, 1e300), "more than 100 s"},
      {Patched(good, has_engine, std::uint8_t{0}), "field has_engine: 0 does not fit state 2"},
      {Patched(good, has_engine, std::uint8_t{2}), "field has_engine: 2 is outside [0, 1]"},
      {Patched(good, s_in, 0.5), "not 0 for a built-in motion"},
      {Patched(good, n_params, std::uint32_t{1000}), "field parameters: 1000 saved, this FMU has"},
      // depth (the first parameter of a decel FMU): bounded, and positive
      {Patched(good, first_param, 2.0), "field depth = 2 is above its max 1"},
      {Patched(good, first_param, 0.0), "parameter depth = 0 must be > 0"},
      {Patched(good, good.size() - 12, 1e300), "field t: 1e+300 is outside [0, 100]"},
      {Patched(good, good.size() - 12, 0.02), "does not fit the FMU's time 0.01"},
  };
  for (const Case& k : cases) {
    const std::string e = Decode(k.bytes, c);
    EXPECT_NE(e.find(k.message), std::string::npos) << "got: " << e << "; want: " << k.message;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  (void)stop;
}

TEST(FmuState, DrivenFieldsAndTheSessionAreChecked) {
  const FmuConfig c = Config(FmuMotion::kDriven);
  const std::vector<unsigned char> good = Encoded(c);
  ASSERT_EQ(Decode(good, c), "");
  const std::size_t h = fmu::kStateHeaderBytes, s_in = h + 27, v_in = h + 35;
  EXPECT_NE(Decode(Patched(good, s_in, 1.5), c).find("field s = 1.5 is above its max 1"),
            std::string::npos);
  EXPECT_NE(Decode(Patched(good, v_in, -11.0), c).find("field v = -11 is below its min -10"),
            std::string::npos);
  // The session's snapshot carries its configuration's tag: a snapshot of a session
  // configured otherwise (here: its tag changed) is refused.
  const std::size_t session = good.size() - fmu::kStateTrailerBytes - sizeof(SessionState);
  EXPECT_NE(Decode(Patched(good, session, std::uint64_t{42}), c).find("differently configured"),
            std::string::npos);
  // The driven outputs: finite, modes in [-1, 1].
  const std::size_t outputs = session - 4 - 2 - 12 * 8;
  EXPECT_NE(Decode(Patched(good, outputs, std::numeric_limits<double>::infinity()), c)
                .find("field force: inf is not finite"),
            std::string::npos);
  EXPECT_NE(Decode(Patched(good, session - 6, std::uint8_t{3}), c)
                .find("field mode1: 2 is outside [-1, 1]"),
            std::string::npos);
}

}  // namespace
}  // namespace hrimpact
