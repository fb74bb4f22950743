// Synthetic campaigns (deterministic: same options and seed give byte-identical files).
#include "hrimpact/data/synth.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "hrimpact/data/params_io.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

// Portable Gaussian (std::normal_distribution's algorithm is implementation-defined).
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : eng_(seed) {}
  double operator()() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    double u1 = 0;
    do u1 = Uniform();
    while (u1 <= 0);
    const double u2 = Uniform();
    const double r = std::sqrt(-2 * std::log(u1));
    spare_ = r * std::sin(2 * std::numbers::pi * u2);
    have_ = true;
    return r * std::cos(2 * std::numbers::pi * u2);
  }
  double Uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 eng_;
  bool have_ = false;
  double spare_ = 0;
};

std::string Num(double v) {
  // Shortest text that rounds trip (deterministic).
  return fmt::format("{}", v);
}

}  // namespace

double DefaultVelNoise(ModelKind kind) { return kind == ModelKind::kPmla ? 0.02 : 0.002; }

std::string ExperimentName(double depth, double decel) {
  return fmt::format("h{}_a{}", fmt::format("{:g}", std::round(depth * 1e6) / 1e3),
                     fmt::format("{:g}", decel));
}

SynthResult Synthesize(const SynthOptions& o) {
  const ModelKind kind = o.params.kind();
  std::vector<double> depths = o.depths, decels = o.decels;
  if (depths.empty()) {
    if (kind == ModelKind::kPmla)
      depths = {0.005, 0.010, 0.015, 0.020, 0.025, 0.030};
    else
      depths = {0.010, 0.020, 0.030};
  }
  if (decels.empty()) decels = {1, 2, 3, 4, 5};
  if (!(o.rate > 0 && std::isfinite(o.rate)))
    throw InputError(fmt::format("rate: must be > 0 (got {})", o.rate));
  if (!(o.pre_trigger > 0 && std::isfinite(o.pre_trigger)))
    throw InputError(fmt::format("pre_trigger: must be > 0 s (got {})", o.pre_trigger));
  if (o.pre_trigger * o.rate < 3)
    throw InputError(
        fmt::format("pre_trigger: {} s gives fewer than 3 samples before contact at {} Hz",
                    o.pre_trigger, o.rate));
  if (!(o.duration > 0 && std::isfinite(o.duration)))
    throw InputError(fmt::format("duration: must be > 0 s (got {})", o.duration));
  if ((o.pre_trigger + o.duration) * o.rate > 1e7)
    throw InputError("rate: too many samples per experiment (at most 1e7)");
  const double nv = o.noise_vel < 0 ? DefaultVelNoise(kind) : o.noise_vel;
  for (auto [v, flag] : {std::pair{o.noise_force, "noise_force"}, std::pair{nv, "noise_vel"},
                         std::pair{o.noise_disp, "noise_disp"}})
    if (!(v >= 0 && std::isfinite(v)))
      throw InputError(fmt::format("{}: must be >= 0 (got {})", flag, v));
  if (o.ringing.hz < 0 || !(o.ringing.damping >= 0 && o.ringing.damping < 1) ||
      !std::isfinite(o.ringing.amplitude))
    throw InputError("ringing: expected HZ >= 0, 0 <= DAMPING < 1, AMPLITUDE finite");
  if (std::string why = o.params.Validate(); !why.empty()) throw InputError(why);

  Gauss g(o.seed);
  std::vector<SynthExperiment> out;
  SimData ws;
  std::vector<double> times;
  std::vector<Sample> samples;
  const double dt = 1.0 / o.rate;
  for (double h : depths) {
    for (double a : decels) {
      if (!(h > 0 && a > 0 && std::isfinite(h) && std::isfinite(a)))
        throw InputError(fmt::format("depths, decels: values must be > 0 (got {}, {})", h, a));
      SynthExperiment e;
      e.name = ExperimentName(h, a);
      e.depth = h;
      e.decel = a;
      // Contact lands anywhere between two samples of the logger's clock.
      e.contact_time = o.pre_trigger + g.Uniform() * dt;
      const long n = static_cast<long>(std::floor((e.contact_time + o.duration) * o.rate));
      times.resize(static_cast<std::size_t>(n + 1));
      for (long k = 0; k <= n; ++k) times[static_cast<std::size_t>(k)] = k * dt - e.contact_time;
      Scenario sc;
      sc.robot.depth = h;
      sc.robot.decel = a;
      sc.contact = o.contact;
      sc.t_end = std::max(o.duration, times.back());
      const SimResult& res = SimulateAt(o.params, sc, SimOptions{}, ws, times, samples);
      if (res.status == SimStatus::kInvalidInput) throw InputError(res.message);
      if (res.status != SimStatus::kOk)
        return {res.status,
                fmt::format("simulation of {} failed ({}): {}", e.name, SimStatusName(res.status),
                            res.message),
                {}};
      const double t_peak = res.metrics.t_peak_force;
      std::string csv = kind == ModelKind::kPmla ? "t,force,omega,disp\n" : "t,force,vel,disp\n";
      csv.reserve(samples.size() * 48);
      const double wn = 2 * std::numbers::pi * o.ringing.hz;
      const double wd = wn * std::sqrt(1 - o.ringing.damping * o.ringing.damping);
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const Sample& s = samples[k];
        double f = s.force;
        if (o.ringing.hz > 0 && s.t > t_peak) {
          const double tau = s.t - t_peak;
          f += o.ringing.amplitude * std::exp(-o.ringing.damping * wn * tau) * std::sin(wd * tau);
        }
        f += o.noise_force * g();
        const double vel = (kind == ModelKind::kPmla ? s.omega1 : s.vel) + nv * g();
        const double disp = s.disp + o.noise_disp * g();
        fmt::format_to(std::back_inserter(csv), "{:.6f},{:.6g},{:.6g},{:.6g}\n",
                       static_cast<double>(k) * dt, f, vel, disp);
      }
      e.csv = std::move(csv);
      out.push_back(std::move(e));
    }
  }
  return {SimStatus::kOk, "", std::move(out)};
}

std::string SynthCampaignToml(const SynthOptions& o, const std::vector<SynthExperiment>& exps) {
  const ModelKind kind = o.params.kind();
  std::string t;
  t += "# SYNTHETIC campaign generated by `hrimpact synth`: simulated, not measured.\n";
  t += fmt::format("model = \"{}\"\nsynthetic = true\n", ModelName(kind));
  t += fmt::format(
      "description = \"synthetic {} campaign: {} experiments, {} Hz, noise force {} N, "
      "vel {} {}, disp {} m, seed {}\"\n\n",
      ModelName(kind), exps.size(), Num(o.rate), Num(o.noise_force),
      Num(o.noise_vel < 0 ? DefaultVelNoise(kind) : o.noise_vel),
      kind == ModelKind::kPmla ? "rad/s" : "m/s", Num(o.noise_disp), o.seed);
  t += "[meta]\ngenerator = \"hrimpact synth\"\n";
  // TOML integers are 64-bit signed: larger seeds are written as strings.
  t += o.seed <= 0x7fffffffffffffffULL ? fmt::format("seed = {}\n", o.seed)
                                       : fmt::format("seed = \"{}\"\n", o.seed);
  t += fmt::format("rate_hz = {}\npre_trigger_s = {}\nduration_s = {}\n", Num(o.rate),
                   Num(o.pre_trigger), Num(o.duration));
  t += fmt::format("contact = \"{}\"\nnoise_force = {}\nnoise_vel = {}\nnoise_disp = {}\n",
                   ContactName(o.contact), Num(o.noise_force),
                   Num(o.noise_vel < 0 ? DefaultVelNoise(kind) : o.noise_vel), Num(o.noise_disp));
  t += fmt::format("ringing = [{}, {}, {}]\n", Num(o.ringing.hz), Num(o.ringing.damping),
                   Num(o.ringing.amplitude));
  t += "\n[meta.true_params]   # the parameters the data were simulated with\n";
  const auto info = o.params.Info();
  for (std::size_t i = 0; i < info.size(); ++i)
    t += fmt::format("{} = {}   # [{}]\n", info[i].name, Num(o.params.Get(i)), info[i].unit);
  for (const auto& e : exps) {
    t += fmt::format(
        "\n[[experiment]]\nname = \"{}\"\nfile = \"{}.csv\"\ndepth = {}   # m\n"
        "decel = {}   # m/s^2\nmeta = {{ contact_time_s = {} }}\n",
        e.name, e.name, Num(e.depth), Num(e.decel), Num(e.contact_time));
  }
  return t;
}

SynthResult WriteSynthCampaign(const std::string& dir, const SynthOptions& o) {
  // The campaign appears whole or not at all: written into a fresh folder, swapped in.
  OutputFolder folder(dir, "out_dir");
  SynthResult r = Synthesize(o);
  if (!r.ok()) return r;  // the fresh folder is removed, DIR untouched
  const std::filesystem::path tmp(folder.path());
  for (const auto& e : r.experiments) WriteFileAtomic((tmp / (e.name + ".csv")).string(), e.csv);
  WriteFileAtomic((tmp / "campaign.toml").string(), SynthCampaignToml(o, r.experiments));
  folder.Commit();
  return r;
}

}  // namespace hrimpact
