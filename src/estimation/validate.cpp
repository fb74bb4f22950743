// Validation: peak errors and RMSE per experiment.
#include "hrimpact/estimation/validate.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hrimpact/estimation/criterion.hpp"

namespace hrimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Relative error [%]; NaN (not a perfect match) against a measured peak of 0.
double Pct(double model, double meas) {
  return std::abs(meas) > 0 ? 100.0 * (model - meas) / std::abs(meas) : kNaN;
}

void Accumulate(ValidationStats& s, const ValidationRow& r) {
  ++s.count;
  auto add = [&](double& mean, double& mx, int* n, double e) {
    if (!std::isfinite(e)) return;
    mean += std::abs(e);
    mx = std::max(mx, std::abs(e));
    if (n) ++*n;
  };
  add(s.mean_force, s.max_force, nullptr, r.err_force_pct);
  if (r.has_vel) add(s.mean_vel, s.max_vel, &s.count_vel, r.err_vel_pct);
  if (r.has_disp) add(s.mean_disp, s.max_disp, &s.count_disp, r.err_disp_pct);
}

void Finish(ValidationStats& s) {
  if (s.count) s.mean_force /= s.count;
  if (s.count_vel)
    s.mean_vel /= s.count_vel;
  else
    s.mean_vel = s.max_vel = kNaN;
  if (s.count_disp)
    s.mean_disp /= s.count_disp;
  else
    s.mean_disp = s.max_disp = kNaN;
}

}  // namespace

ValidationReport Validate(const Campaign& c, const ModelParams& params,
                          const std::vector<std::string>& train, Contact contact) {
  ValidationReport rep;
  SimData ws;
  std::vector<Sample> samples;
  SimOptions opt;
  opt.sampling = Sampling::None();
  for (const Experiment& e : c.experiments) {
    ValidationRow r;
    r.name = e.name;
    r.train = std::find(train.begin(), train.end(), e.name) != train.end();
    r.depth = e.robot.depth;
    r.decel = e.robot.decel;
    const std::vector<double> times(e.t.begin() + static_cast<std::ptrdiff_t>(e.onset), e.t.end());
    Scenario sc;
    sc.robot = e.robot;
    sc.contact = contact;
    sc.t_end = std::max(times.back(), 1e-6);
    const ExperimentRun run = SimulateExperiment(params, sc, times, opt, ws, samples);
    const SimResult* res = run.result;
    if (!run.ok) {
      r.failure =
          fmt::format("simulation failed ({}): {}", SimStatusName(res->status), res->message);
      for (double& v : r.rmse) v = std::numeric_limits<double>::quiet_NaN();
      rep.rows.push_back(std::move(r));
      ++rep.failed;
      continue;
    }
    const Metrics m = res->metrics;
    const int hw = std::clamp(static_cast<int>(std::lround(0.005 / e.dt)), 2, 25);
    auto meas_of = [&](Channel ch) {
      const auto& full = e.Get(ch);
      return std::vector<double>(full.begin() + static_cast<std::ptrdiff_t>(e.onset), full.end());
    };
    // Sensor noise of a channel: the spread of its pre-contact samples.
    auto noise_of = [&](Channel ch) {
      const auto& full = e.Get(ch);
      if (e.onset < 5) return 0.0;
      double m = 0, s2 = 0;
      for (std::size_t i = 0; i < e.onset; ++i) m += full[i];
      m /= static_cast<double>(e.onset);
      for (std::size_t i = 0; i < e.onset; ++i) s2 += (full[i] - m) * (full[i] - m);
      return std::sqrt(s2 / static_cast<double>(e.onset - 1));
    };
    Channel current = Channel::kForce;
    auto smooth_max = [&](std::vector<double> v, bool absolute) {
      if (absolute) {
        const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
        if (-*mn > *mx)
          for (double& x : v) x = -x;
      }
      return RobustPeak(v, hw, noise_of(current));
    };
    current = Channel::kForce;
    const auto f = meas_of(Channel::kForce);
    r.peak_force_meas = smooth_max(f, false);
    r.peak_force_model = m.peak_force;
    r.err_force_pct = Pct(r.peak_force_model, r.peak_force_meas);
    r.vel_channel =
        (c.model == ModelKind::kPmla && e.Has(Channel::kOmega)) ? Channel::kOmega : Channel::kVel;
    r.peak_vel_meas = r.peak_vel_model = r.err_vel_pct = kNaN;
    r.max_disp_meas = r.max_disp_model = r.err_disp_pct = kNaN;
    if (e.Has(r.vel_channel)) {
      r.has_vel = true;
      current = r.vel_channel;
      r.peak_vel_meas = smooth_max(meas_of(r.vel_channel), true);
      if (r.vel_channel == Channel::kVel) {
        r.peak_vel_model = m.peak_vel;
      } else {
        double mx = 0;
        for (const auto& s : samples) mx = std::max(mx, std::abs(s.omega1));
        r.peak_vel_model = mx;
      }
      r.err_vel_pct = Pct(r.peak_vel_model, r.peak_vel_meas);
    }
    if (e.Has(Channel::kDisp)) {
      r.has_disp = true;
      current = Channel::kDisp;
      r.max_disp_meas = smooth_max(meas_of(Channel::kDisp), false);
      r.max_disp_model = m.max_disp;
      r.err_disp_pct = Pct(r.max_disp_model, r.max_disp_meas);
    }
    for (int ci = 0; ci < kNumChannels; ++ci) {
      const auto ch = static_cast<Channel>(ci);
      if (!e.Has(ch)) {
        r.rmse[ci] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const auto v = meas_of(ch);
      double s2 = 0;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double d = ChannelValue(samples[i], ch) - v[i];
        s2 += d * d;
      }
      r.rmse[ci] = std::sqrt(s2 / static_cast<double>(v.size()));
    }
    Accumulate(r.train ? rep.train : rep.held_out, r);
    Accumulate(rep.all, r);
    rep.rows.push_back(std::move(r));
  }
  Finish(rep.train);
  Finish(rep.held_out);
  Finish(rep.all);
  return rep;
}

std::vector<std::string> ReadTrainList(const std::string& path) {
  std::vector<std::string> out;
  try {
    const toml::table t = toml::parse_file(path);
    if (const toml::array* a = t["meta"]["train"].as_array())
      for (const auto& n : *a)
        if (auto s = n.value<std::string>()) out.push_back(*s);
  } catch (const std::exception&) {
  }
  return out;
}

}  // namespace hrimpact
