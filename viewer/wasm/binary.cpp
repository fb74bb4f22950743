// The binary path of the page's simulate (see binary.hpp). The request's numbers become
// the texts their flags would receive and go through BuildRequest, as the JSON request's
// do; the metrics are the values MetricsJson() prints under the same keys (the browser
// test checks the two paths give the same object).
#include "binary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/metrics_json.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"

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

template <std::size_t N>
std::string Name(double code, const std::array<std::string_view, N>& names, const char* fallback) {
  if (std::isnan(code)) return fallback;
  if (!(code >= 0 && code < static_cast<double>(N)))
    throw InputError("request: a name's index out of range");
  return std::string(names[static_cast<std::size_t>(code)]);
}

std::string Text(double v) { return std::isnan(v) ? std::string() : NumberText(v); }

// The parameters set (not NaN) as NAME=VALUE, sorted by name as a JSON object's keys. A
// value equal to the model's default is left out: applying it changes nothing (the
// defaults are valid and each parameter is set once), and the page sends every
// parameter with each request.
std::vector<std::string> Sets(ModelKind kind, const double* values) {
  const ModelParams p(kind);
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.Info()[a].name < p.Info()[b].name; });
  std::vector<std::string> sets;
  for (std::size_t i : order)
    if (!std::isnan(values[i]) && values[i] != p.Get(i))
      sets.push_back(std::string(p.Info()[i].name) + "=" + NumberText(values[i]));
  return sets;
}

RequestFields Fields() {
  const auto& b = RequestBuffer();
  RequestFields f;
  f.model = Name(b[0], kModelNames, "");
  f.contact = Name(b[1], kContactNames, "bilateral");
  f.motion = Name(b[2], kMotions, "decel");
  f.after = Name(b[3], kAfterNames, "hold");
  f.depth = Text(b[4]);
  f.decel = Text(b[5]);
  f.speed = Text(b[6]);
  f.detect_force = Text(b[7]);
  f.latency = Text(b[8]);
  f.brake = Text(b[9]);
  f.retract_speed = Text(b[10]);
  f.t_end = Text(b[11]);
  if (!std::isnan(b[12])) f.dt = b[12];
  if (!std::isnan(b[13])) f.rtol = b[13];
  if (const auto kind = ParseModelKind(f.model))
    f.sets = Sets(*kind, b.data() + kRequestFields.size());
  return f;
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
  cli::ThrowIfFailed(res);
  SampleStore& st = Store();
  st.count = res.samples.size();
  st.data.resize(st.count * kSampleColumns.size());
  for (std::size_t i = 0; i < st.count; ++i) {
    const Sample& s = res.samples[i];
    const double row[] = {s.t,   s.s,    s.force,  s.x,    s.disp,
                          s.vel, s.phi1, s.omega1, s.phi2, s.omega2};
    for (std::size_t c = 0; c < kSampleColumns.size(); ++c) st.data[c * st.count + i] = row[c];
  }
  return res;
}

const std::vector<double>& SampleData() { return Store().data; }
std::size_t SampleCount() { return Store().count; }

std::string SimulateBinary(const std::string&) {
  const Request req = BuildRequest(Fields());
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
