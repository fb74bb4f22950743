// The criterion of docs/model.md §6 on measured sample times.
#include "hrimpact/estimation/criterion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {
constexpr double kFailed = Criterion::kFailedValue;
}

std::string_view CriterionName(CriterionKind k) {
  return k == CriterionKind::kPaper ? "paper" : "normalized";
}

CriterionSpec PresetCriterion(CriterionKind kind) {
  CriterionSpec s;
  s.kind = kind;
  if (kind == CriterionKind::kPaper)
    s.weights = Weights{1, 1, 0, 1, 1, 1};
  else
    s.weights = Weights{1, 1, 1, 1, 1, 1};
  return s;
}

CriterionKind ParseCriterionKind(const std::string& text, std::string_view flag) {
  if (text == "paper") return CriterionKind::kPaper;
  if (text == "normalized") return CriterionKind::kNormalized;
  throw InputError(
      fmt::format("{}: unknown criterion '{}' (expected paper or normalized)", flag, text));
}

Weights ParseWeights(const std::string& text, std::string_view flag) {
  std::vector<double> v;
  std::size_t a = 0;
  while (true) {
    const std::size_t c = text.find(',', a);
    const std::string item = text.substr(a, c == std::string::npos ? std::string::npos : c - a);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x) || x < 0)
      throw InputError(
          fmt::format("{}: '{}' is not a weight (expected six numbers >= 0: "
                      "wv,wf,wd,rho1,rho2,rho3)",
                      flag, item));
    v.push_back(x);
    if (c == std::string::npos) break;
    a = c + 1;
  }
  if (v.size() != 6)
    throw InputError(
        fmt::format("{}: expected six weights wv,wf,wd,rho1,rho2,rho3 (got {})", flag, v.size()));
  return Weights{v[0], v[1], v[2], v[3], v[4], v[5]};
}

double ChannelValue(const Sample& s, Channel c) {
  switch (c) {
    case Channel::kForce:
      return s.force;
    case Channel::kOmega:
      return s.omega1;
    case Channel::kVel:
      return s.vel;
    case Channel::kDisp:
      return s.disp;
  }
  return 0;
}

std::vector<double> SavitzkyGolay(const std::vector<double>& x, int half_width) {
  const int n = static_cast<int>(x.size());
  std::vector<double> y(x.size());
  for (int i = 0; i < n; ++i) {
    const int m = std::min({half_width, i, n - 1 - i});
    if (m < 2) {
      y[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)];
      continue;
    }
    const double norm = (4.0 * m * m - 1) * (2.0 * m + 3);
    double s = 0;
    for (int j = -m; j <= m; ++j)
      s += 3.0 * (3.0 * m * m + 3.0 * m - 1 - 5.0 * j * j) / norm *
           x[static_cast<std::size_t>(i + j)];
    y[static_cast<std::size_t>(i)] = s;
  }
  return y;
}

double RobustPeak(const std::vector<double>& x, int half_width, double noise) {
  if (x.empty()) return 0;
  const std::vector<double> sm = SavitzkyGolay(x, half_width);
  const auto ip = static_cast<std::size_t>(std::max_element(sm.begin(), sm.end()) - sm.begin());
  const double top = sm[ip];
  const double band = std::max(4 * noise, 0.02 * std::abs(top));
  std::size_t a = ip, b = ip;
  while (a > 0 && sm[a - 1] >= top - band) --a;
  while (b + 1 < sm.size() && sm[b + 1] >= top - band) ++b;
  if (b - a < 4) return top;
  // Least squares a0 + a1 u + a2 u², u centred and scaled to [-1, 1].
  const double c = 0.5 * (static_cast<double>(a) + static_cast<double>(b));
  const double h = 0.5 * static_cast<double>(b - a);
  double S[5] = {0, 0, 0, 0, 0}, T[3] = {0, 0, 0};
  for (std::size_t i = a; i <= b; ++i) {
    const double u = (static_cast<double>(i) - c) / h;
    double p = 1;
    for (int k = 0; k < 5; ++k) {
      S[k] += p;
      if (k < 3) T[k] += p * x[i];
      p *= u;
    }
  }
  // Solve the 3x3 normal equations by Cramer's rule.
  const double m[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
  auto det3 = [](const double q[3][3]) {
    return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
           q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
           q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
  };
  const double D = det3(m);
  if (!(std::abs(D) > 0)) return top;
  double coef[3];
  for (int k = 0; k < 3; ++k) {
    double q[3][3];
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j) q[r][j] = j == k ? T[r] : m[r][j];
    coef[k] = det3(q) / D;
  }
  auto f = [&](double u) { return coef[0] + coef[1] * u + coef[2] * u * u; };
  double best = std::max(f(-1), f(1));
  if (coef[2] < 0) {
    const double uv = -coef[1] / (2 * coef[2]);
    if (uv > -1 && uv < 1) best = std::max(best, f(uv));
  }
  return best;
}

SimOptions Criterion::FitSimOptions() {
  SimOptions o;
  o.rtol = 1e-7;
  return o;
}

Criterion::Criterion(const Campaign& campaign, std::vector<std::size_t> experiments,
                     CriterionSpec spec, Contact contact, SimOptions options)
    : experiments_(std::move(experiments)), spec_(spec), options_(options) {
  const bool norm = spec.kind == CriterionKind::kNormalized;
  for (std::size_t idx : experiments_) {
    const Experiment& e = campaign.experiments.at(idx);
    Data d;
    d.scenario.robot = e.robot;
    d.scenario.contact = contact;
    d.times.assign(e.t.begin() + static_cast<std::ptrdiff_t>(e.onset), e.t.end());
    d.scenario.t_end = std::max(d.times.back(), 1e-6);
    d.vel_channel = (campaign.model == ModelKind::kPmla && e.Has(Channel::kOmega)) ? Channel::kOmega
                                                                                   : Channel::kVel;
    const std::array<Channel, 3> chans{d.vel_channel, Channel::kForce, Channel::kDisp};
    const std::array<double, 3> w{spec.weights.w_vel, spec.weights.w_force, spec.weights.w_disp};
    const std::array<double, 3> rho{spec.weights.rho_vel, spec.weights.rho_force,
                                    spec.weights.rho_disp};
    const int hw = std::clamp(static_cast<int>(std::lround(0.005 / e.dt)), 2, 25);
    d.inv_n = norm ? 1.0 / static_cast<double>(d.times.size()) : 1.0;
    d.dt = e.dt;
    for (int q = 0; q < 3; ++q) {
      if (!e.Has(chans[q]) || (w[q] == 0 && rho[q] == 0)) continue;
      const auto& full = e.Get(chans[q]);
      d.meas[q].assign(full.begin() + static_cast<std::ptrdiff_t>(e.onset), full.end());
      if (norm) {
        const std::vector<double> sm = SavitzkyGolay(d.meas[q], hw);
        double pk = 0, mx = -1e300;
        for (double v : sm) {
          pk = std::max(pk, std::abs(v));
          mx = std::max(mx, v);
        }
        d.scale[q] = pk > 0 ? pk : 1.0;
        d.meas_max[q] = mx;
        d.smooth[q] = sm;
      } else {
        d.scale[q] = 1.0;
        d.meas_max[q] = *std::max_element(d.meas[q].begin(), d.meas[q].end());
      }
      d.w[q] = w[q] / (d.scale[q] * d.scale[q]) * d.inv_n;
      d.rho[q] = rho[q] / d.scale[q];
      d.rho2[q] = rho[q] / (d.scale[q] * d.scale[q]);
    }
    data_.push_back(std::move(d));
  }
}

ExperimentRun SimulateExperiment(const ModelParams& params, const Scenario& scenario,
                                 std::span<const double> times, const SimOptions& options,
                                 SimData& ws, std::vector<Sample>& samples) {
  ExperimentRun run;
  SimOptions o = options;
  for (;;) {
    ++run.attempts;
    run.rtol = o.rtol;
    run.result = &SimulateAt(params, scenario, o, ws, times, samples);
    const SimStatus st = run.result->status;
    run.ok = st == SimStatus::kOk && samples.size() == times.size();
    // Only a numerical failure may go away at a tighter tolerance; bad input stays bad.
    if (st == SimStatus::kOk || st == SimStatus::kInvalidInput || run.attempts == 2) return run;
    o.rtol = std::max(o.rtol * 1e-2, 1e-12);
  }
}

bool Criterion::Simulate(std::size_t k, const ModelParams& p, CriterionScratch& s) const {
  const Data& d = data_[k];
  Scenario sc = d.scenario;
  std::span<const double> times = d.times;
  if (d.shift != 0) {
    s.times.resize(d.times.size());
    for (std::size_t i = 0; i < d.times.size(); ++i) s.times[i] = d.times[i] - d.shift;
    sc.t_end = std::max(s.times.back(), 1e-6);
    times = s.times;
  }
  const ExperimentRun run = SimulateExperiment(p, sc, times, options_, s.ws, s.samples);
  s.simulations += run.attempts;
  if (run.ok) return true;
  ++s.failed_simulations;
  return false;
}

double Criterion::EvaluateOne(std::size_t k, const ModelParams& p, CriterionScratch& s) const {
  if (!Simulate(k, p, s)) return kFailed;
  const Data& d = data_[k];
  const std::array<Channel, 3> chans{d.vel_channel, Channel::kForce, Channel::kDisp};
  double c = 0;
  for (int q = 0; q < 3; ++q) {
    const auto& m = d.meas[q];
    if (m.empty()) continue;
    double sq = 0, mx = -1e300;
    std::size_t imax = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double v = ChannelValue(s.samples[i], chans[q]);
      const double r = v - m[i];
      sq += r * r;
      if (v > mx) {
        mx = v;
        imax = i;
      }
    }
    if (d.smooth[q].empty()) {  // paper: raw maxima, absolute difference
      c += d.w[q] * sq + d.rho[q] * std::abs(mx - d.meas_max[q]);
    } else {  // normalized: squared relative difference to the smoothed measurement at t*
      const double e = mx - d.smooth[q][imax];
      c += d.w[q] * sq + d.rho2[q] * e * e;
    }
  }
  return std::isfinite(c) ? c : kFailed;
}

double Criterion::Evaluate(const ModelParams& p, CriterionScratch& s) const {
  double c = 0;
  for (std::size_t k = 0; k < data_.size(); ++k) c += EvaluateOne(k, p, s);
  return c;
}

std::size_t Criterion::NumResiduals() const {
  std::size_t n = 0;
  for (const Data& d : data_)
    for (int q = 0; q < 3; ++q)
      if (!d.meas[q].empty() && d.w[q] > 0) n += d.meas[q].size();
  return n;
}

bool Criterion::Residuals(const ModelParams& p, CriterionScratch& s, std::vector<double>& r) const {
  r.clear();
  for (std::size_t k = 0; k < data_.size(); ++k) {
    if (!Simulate(k, p, s)) return false;
    const Data& d = data_[k];
    const std::array<Channel, 3> chans{d.vel_channel, Channel::kForce, Channel::kDisp};
    for (int q = 0; q < 3; ++q) {
      if (d.meas[q].empty() || !(d.w[q] > 0)) continue;
      const double sw = std::sqrt(d.w[q]);
      for (std::size_t i = 0; i < d.meas[q].size(); ++i)
        r.push_back(sw * (ChannelValue(s.samples[i], chans[q]) - d.meas[q][i]));
    }
  }
  return true;
}

}  // namespace hrimpact
