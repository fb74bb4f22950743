// hrimpact.simulate / simulate_at / params and the Result they return.
#include <fmt/format.h>

#include <cstring>
#include <utility>
#include <vector>

#include "bind.hpp"
#include "common.hpp"
#include "hrimpact/core/sample_columns.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/metrics_json.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

// One SimData per Python thread: repeated calls do not allocate the integrator's
// buffers again (the library's SimData is per-thread scratch).
SimData& ThreadSimData() {
  static thread_local SimData ws;
  return ws;
}

}  // namespace

pb::dict SamplesToNumpy(ModelKind kind, const std::vector<Sample>& samples, bool robot_body) {
  // The CSV's columns in its order (the library's one table): reals as float64, modes
  // as int32.
  const std::size_t n = samples.size();
  pb::dict out;
  for (const SampleColumn& c : SampleColumns(kind, robot_body)) {
    if (c.value) {
      pb::array_t<double> a(static_cast<pb::ssize_t>(n));
      double* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) p[i] = samples[i].*c.value;
      out[pb::str(std::string(c.name))] = std::move(a);
    } else {
      pb::array_t<std::int32_t> a(static_cast<pb::ssize_t>(n));
      std::int32_t* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) p[i] = samples[i].*c.mode;
      out[pb::str(std::string(c.name))] = std::move(a);
    }
  }
  return out;
}

pb::object PyResult::Metrics() {
  if (!metrics_.has_value())
    metrics_ =
        JsonToPy(nlohmann::json::parse(MetricsJson(ModelParams(kind, law), scenario, result, -1)));
  return metrics_.value();
}

pb::dict PyResult::Samples() {
  if (!samples_.has_value()) samples_ = SamplesToNumpy(kind, samples, scenario.robot.finite_mass());
  return samples_.value();
}

pb::object PyResult::Events() { return Metrics()["events"]; }

pb::object PyResult::ToPandas() {
  return pb::module_::import("pandas").attr("DataFrame")(Samples());
}

std::unique_ptr<PyResult> RunSimulate(const SimulateKwargs& k, const double* times,
                                      std::size_t n_times) {
  auto r = std::make_unique<PyResult>();
  r->kind = k.kind;
  r->law = k.params.contact_law();
  r->scenario = Resolve(k.motion.spec);
  const ModelParams& params = k.params;
  SimOptions opt;
  opt.rtol = k.rtol;
  opt.method = k.method;
  opt.sampling = k.samples ? Sampling::Grid(k.dt) : Sampling::None();
  SimData& ws = ThreadSimData();
  {
    pb::gil_scoped_release nogil;
    const SimResult& res =
        times ? SimulateAt(params, r->scenario, opt, ws, {times, n_times}, r->samples)
              : Simulate(params, r->scenario, opt, ws);
    r->result.status = res.status;
    r->result.message = res.message;
    r->result.metrics = res.metrics;
    r->result.events = res.events;
    if (!times) r->samples.swap(ws.result.samples);
  }
  ThrowIfFailed(r->result);
  return r;
}

}  // namespace hrimpact::py
