// The binary path of the page's simulate (see binary.hpp). The request's numbers become
// the RequestSpec the JSON request's fields do and go through BuildRequest; the metrics
// are the values MetricsJson() prints under the same keys (the browser test checks the
// two paths give the same object and the same refusals).
#include "binary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/safety/metrics_json.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxParams = 64;
constexpr char kSeparator = '\x1f';

consteval std::size_t Key(std::string_view name) {
  for (std::size_t i = 0; i < kMetricKeys.size(); ++i)
    if (kMetricKeys[i] == name) return i;
  throw "not a metric key";
}

struct SampleStore {
  std::vector<double> data;
  std::size_t count = 0;
};
SampleStore& Store() {
  static SampleStore store;
  return store;
}

// What the page reads back (binary.hpp's header).
struct Answer {
  std::array<double, kMetricKeys.size()> num{};
  std::array<MetricKind, kMetricKeys.size()> kind{};
  std::array<std::string, kMetricKeys.size()> str;
  std::vector<std::string> warnings;
  std::vector<double> events;  // t, joint per event
  std::vector<std::string> event_kinds;
  std::string text;
  std::array<double, 8> header{};

  void Number(std::size_t k, double v) {
    // nlohmann-json writes a non-finite number as null.
    kind[k] = std::isfinite(v) ? MetricKind::kNumber : MetricKind::kNull;
    num[k] = v;
  }
  void Null(std::size_t k) { kind[k] = MetricKind::kNull; }
  void Optional(std::size_t k, const std::optional<double>& v) {
    if (v)
      Number(k, *v);
    else
      Null(k);
  }
  void Text(std::size_t k, std::string_view s) {
    kind[k] = MetricKind::kText;
    str[k] = s;
  }
};
Answer& Out() {
  static Answer answer;
  return answer;
}

std::array<double, kRequestFields.size() + kMaxParams>& RequestBuffer() {
  static std::array<double, kRequestFields.size() + kMaxParams> buffer{};
  return buffer;
}

const std::array<std::string_view, 2> kModelNames = {ModelName(ModelKind::kPmla),
                                                     ModelName(ModelKind::kHuman)};
const std::array<std::string_view, 2> kContactNames = {ContactName(Contact::kBilateral),
                                                       ContactName(Contact::kUnilateral)};
const std::array<std::string_view, 2> kAfterNames = {AfterStopName(AfterStop::kHold),
                                                     AfterStopName(AfterStop::kRetract)};

// A name's index in the buffer (NaN: not given).
template <std::size_t N>
std::optional<std::size_t> Code(double code) {
  if (std::isnan(code)) return std::nullopt;
  if (!(code >= 0 && code < static_cast<double>(N)))
    throw InputError("request: a name's index out of range");
  return static_cast<std::size_t>(code);
}

std::optional<double> Value(double v) {
  if (std::isnan(v)) return std::nullopt;
  return v;
}

// The parameters set (not NaN), sorted by name as a JSON object's keys. A value equal to
// the model's default is left out: applying it changes nothing (the defaults are valid
// and each parameter is set once), and the page sends every parameter with each request.
std::vector<std::pair<std::string, double>> Params(ModelKind kind, const double* values) {
  const ModelParams p(kind);
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.Info()[a].name < p.Info()[b].name; });
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i : order)
    if (!std::isnan(values[i]) && values[i] != p.Get(i))
      out.emplace_back(std::string(p.Info()[i].name), values[i]);
  return out;
}

RequestSpec Spec() {
  const auto& b = RequestBuffer();
  RequestSpec r;
  MotionSpec& m = r.scenario.motion;
  if (const auto c = Code<2>(b[0])) r.model = *ParseModelKind(kModelNames[*c]);
  if (const auto c = Code<2>(b[1])) r.scenario.contact = *ParseContact(kContactNames[*c]);
  if (const auto c = Code<kMotions.size()>(b[2])) m.kind = *ParseMotionKind(kMotions[*c]);
  if (const auto c = Code<2>(b[3])) m.after = *ParseAfterStop(kAfterNames[*c]);
  m.depth = Value(b[4]);
  m.decel = Value(b[5]);
  m.speed = Value(b[6]);
  m.detect_force = Value(b[7]);
  m.latency = Value(b[8]);
  m.brake = Value(b[9]);
  m.retract_speed = Value(b[10]);
  r.scenario.t_end = Value(b[11]);
  if (!std::isnan(b[12])) r.dt = b[12];
  if (!std::isnan(b[13])) r.rtol = b[13];
  m.robot_mass = Value(b[14]);
  m.drive_force = Value(b[15]);
  if (r.model) r.params = Params(*r.model, b.data() + kRequestFields.size());
  return r;
}

void MotionMetrics(const RobotMotion& r, Answer& a) {
  a.Text(Key("motion"), MotionKindName(r.kind));
  const bool decel = r.kind == MotionKind::kDecel;
  if (decel) {
    a.Number(Key("depth"), r.depth);
    a.Number(Key("decel"), r.decel);
  } else {
    a.Null(Key("depth"));
    a.Null(Key("decel"));
  }
  if (r.kind == MotionKind::kReactive) {
    a.Number(Key("speed"), r.reactive.speed);
    a.Number(Key("detect_force"), r.reactive.detect_force);
    a.Number(Key("latency"), r.reactive.latency);
    a.Number(Key("brake"), r.reactive.brake);
    a.Text(Key("after"), AfterStopName(r.reactive.after));
    if (r.reactive.after == AfterStop::kRetract)
      a.Number(Key("retract_speed"), r.reactive.retract_speed);
    else
      a.Null(Key("retract_speed"));
  } else if (r.kind == MotionKind::kProfile && r.profile) {
    a.Number(Key("knots"), static_cast<double>(r.profile->t.size()));
  }
}

void Metrics(ModelKind kind, const Scenario& sc, const SimResult& res, Answer& a) {
  const hrimpact::Metrics& m = res.metrics;
  a.kind.fill(MetricKind::kAbsent);
  a.Text(Key("model"), ModelName(kind));
  a.Text(Key("contact"), ContactName(sc.contact));
  MotionMetrics(sc.robot, a);
  a.Number(Key("t_end"), sc.t_end);
  a.Number(Key("v_init"), m.v_init);
  a.Number(Key("t_imp"), m.t_imp);
  a.Number(Key("peak_force"), m.peak_force);
  a.Number(Key("t_peak_force"), m.t_peak_force);
  a.Number(Key("peak_vel"), m.peak_vel);
  a.Number(Key("t_peak_vel"), m.t_peak_vel);
  a.Number(Key("max_disp"), m.max_disp);
  a.Number(Key("t_max_disp"), m.t_max_disp);
  a.Number(Key("final_force"), m.final_force);
  a.Number(Key("final_disp"), m.final_disp);
  a.Number(Key("max_rotation"), m.max_rotation);
  a.Optional(Key("t_detect"), m.t_detect);
  a.Optional(Key("t_react"), m.t_react);
  a.Optional(Key("t_stop"), m.t_stop);
  a.Number(Key("stop_depth"), m.stop_depth);
  if (sc.robot.finite_mass()) {  // as MetricsJson (docs/model.md §11)
    a.Number(Key("robot_mass"), sc.robot.robot_mass);
    a.Number(Key("drive_force"), sc.robot.drive_force);
    a.Number(Key("reached_depth"), m.reached_depth);
    a.Number(Key("robot_speed_at_peak"), m.robot_speed_at_peak);
  }
  a.Number(Key("switches"), m.switches);
  a.Number(Key("steps"), static_cast<double>(m.steps));
  a.Number(Key("rhs_evals"), static_cast<double>(m.rhs_evals));
  a.Text(Key("status"), SimStatusName(res.status));
  a.warnings = ResultWarnings(kind, sc, res);
  a.kind[Key("warnings")] = MetricKind::kWarnings;
  a.num[Key("warnings")] = static_cast<double>(a.warnings.size());
  a.events.clear();
  a.event_kinds.clear();
  for (const auto& e : res.events) {
    a.events.push_back(e.t);
    a.events.push_back(e.joint);
    a.event_kinds.emplace_back(EventKindName(e.kind));
  }
  a.kind[Key("events")] = MetricKind::kEvents;
  a.num[Key("events")] = static_cast<double>(res.events.size());
}

// The texts in key order, each followed by the separator.
void JoinTexts(Answer& a) {
  a.text.clear();
  auto add = [&](const std::string& s) {
    a.text += s;
    a.text += kSeparator;
  };
  for (std::size_t k = 0; k < kMetricKeys.size(); ++k) {
    if (a.kind[k] == MetricKind::kText) add(a.str[k]);
    if (a.kind[k] == MetricKind::kWarnings)
      for (const auto& w : a.warnings) add(w);
    if (a.kind[k] == MetricKind::kEvents)
      for (const auto& e : a.event_kinds) add(e);
  }
}

double Address(const void* p) { return static_cast<double>(reinterpret_cast<std::uintptr_t>(p)); }

}  // namespace

const SimResult& RunRequest(const Request& req) {
  SimOptions opt;
  opt.sampling = Sampling::Grid(req.dt);
  opt.rtol = req.rtol;
  const SimResult& res = Simulate(req.params, req.scenario, opt, SharedSimData());
  if (res.status == SimStatus::kInvalidInput) throw InputError(res.message);
  if (res.status != SimStatus::kOk)
    throw std::runtime_error(
        fmt::format("simulation failed ({}): {}", SimStatusName(res.status), res.message));
  SampleStore& st = Store();
  st.count = res.samples.size();
  st.data.resize(st.count * kSampleColumns.size());
  for (std::size_t i = 0; i < st.count; ++i) {
    const Sample& s = res.samples[i];
    const double row[] = {s.t,   s.s,    s.sdot,   s.force, s.x,     s.disp,
                          s.vel, s.phi1, s.omega1, s.phi2,  s.omega2};
    static_assert(std::size(row) == kSampleColumns.size());
    for (std::size_t c = 0; c < kSampleColumns.size(); ++c) st.data[c * st.count + i] = row[c];
  }
  return res;
}

const std::vector<double>& SampleData() { return Store().data; }
std::size_t SampleCount() { return Store().count; }

std::string SimulateBinary(const std::string&) {
  const Request req = BuildRequest(Spec());
  const SimResult& res = RunRequest(req);
  Answer& a = Out();
  Metrics(req.params.kind(), req.scenario, res, a);
  JoinTexts(a);
  const SampleStore& st = Store();
  a.header = {Address(st.data.data()),  static_cast<double>(st.count),
              Address(a.num.data()),    Address(a.kind.data()),
              Address(a.events.data()), static_cast<double>(res.events.size()),
              Address(a.text.data()),   static_cast<double>(a.text.size())};
  return "";
}

std::string BinaryLayout() {
  json params = json::object();
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    const ModelParams p(kind);
    if (p.size() > kMaxParams) throw InputError("request: too many parameters for the buffer");
    json names = json::array();
    for (const auto& info : p.Info()) names.push_back(std::string(info.name));
    params[std::string(ModelName(kind))] = names;
  }
  auto list = [](const auto& names) {
    json out = json::array();
    for (auto n : names) out.push_back(std::string(n));
    return out;
  };
  return json{{"request", list(kRequestFields)},
              {"names",
               {{"model", list(kModelNames)},
                {"contact", list(kContactNames)},
                {"motion", list(kMotions)},
                {"after", list(kAfterNames)}}},
              {"params", params},
              {"max_params", kMaxParams},
              {"metrics", list(kMetricKeys)},
              {"request_buffer", Address(RequestBuffer().data())},
              {"header", Address(Out().header.data())}}
      .dump();
}

}  // namespace hrimpact::wasm
