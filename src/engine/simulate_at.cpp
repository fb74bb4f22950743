// SimulateAt(): the model's dense output at arbitrary (e.g. measured) sample times.
#include <fmt/format.h>

#include <algorithm>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

const SimResult& SimulateAt(const ModelParams& params, const Scenario& scenario,
                            const SimOptions& options, SimData& ws, std::span<const double> times,
                            std::vector<Sample>& out) {
  out.clear();
  // Pre-contact times: the arm at rest, the robot approaching at v_init (gap = s < 0).
  const auto first = std::lower_bound(times.begin(), times.end(), 0.0);
  const double v0 = scenario.robot.ContactSpeed();
  for (auto it = times.begin(); it != first; ++it) {
    const double s = v0 * *it;
    out.push_back(Sample{*it, s, 0.0, s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0});
  }
  const std::span<const double> rest(first, times.end());
  SimOptions opt = options;
  opt.store_samples = !rest.empty();
  opt.sample_times = rest.empty() ? nullptr : rest.data();
  opt.n_sample_times = rest.size();
  if (!rest.empty() && !(rest.back() <= scenario.t_end)) {
    SimResult& res = ws.result;
    res = SimResult{};
    res.status = SimStatus::kInvalidInput;
    res.message =
        fmt::format("sample time {} s is beyond t_end = {} s", rest.back(), scenario.t_end);
    return res;
  }
  if (!std::is_sorted(rest.begin(), rest.end())) {
    SimResult& res = ws.result;
    res.status = SimStatus::kInvalidInput;
    res.message = "sample times must be sorted ascending";
    return res;
  }
  const SimResult& res = Simulate(params, scenario, opt, ws);
  if (res.status == SimStatus::kOk) out.insert(out.end(), res.samples.begin(), res.samples.end());
  return res;
}

}  // namespace hrimpact
