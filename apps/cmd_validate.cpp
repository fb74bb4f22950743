// hrimpact validate: parameters against every experiment of a campaign.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "hrimpact/util/error.hpp"
#include "util/json_null.hpp"

namespace hrimpact::cli {

namespace {
struct ValidateArgs : CampaignFlags {
  std::string params, train;
  bool json = false;
};

// A figure of a channel the experiment lacks: null in JSON, "—" in text.
using util::FiniteOrNull;

// `spec` is the format after the width (".4g"), with a leading '+' for a sign.
std::string Cell(double v, int width, std::string_view spec) {
  if (!std::isfinite(v)) return fmt::format("{:>{}}", "—", width);
  const bool sign = spec.starts_with('+');
  return fmt::format(fmt::runtime(fmt::format("{{:>{}{}{}}}", sign ? "+" : "", width,
                                              sign ? spec.substr(1) : spec)),
                     v);
}

nlohmann::json StatsJson(const ValidationStats& s) {
  return {{"count", s.count},
          {"count_vel", s.count_vel},
          {"count_disp", s.count_disp},
          {"mean_abs_err_force_pct", FiniteOrNull(s.mean_force)},
          {"max_abs_err_force_pct", FiniteOrNull(s.max_force)},
          {"mean_abs_err_vel_pct", FiniteOrNull(s.mean_vel)},
          {"max_abs_err_vel_pct", FiniteOrNull(s.max_vel)},
          {"mean_abs_err_disp_pct", FiniteOrNull(s.mean_disp)},
          {"max_abs_err_disp_pct", FiniteOrNull(s.max_disp)}};
}

// The compared velocity's symbol and unit: ω [rad/s] (PMLA gyroscope) or v [m/s].
std::pair<std::string, std::string> VelocityLabel(const ValidationReport& rep) {
  bool omega = false, vel = false;
  for (const auto& r : rep.rows)
    if (r.failure.empty() && r.has_vel) (r.vel_channel == Channel::kOmega ? omega : vel) = true;
  if (omega && vel) return {"v|ω", "[m/s|rad/s]"};
  if (omega) return {"ω", "[rad/s]"};
  return {"v", "[m/s]"};
}
nlohmann::json RowJson(const ValidationRow& r) {
  if (!r.failure.empty()) return {{"name", r.name}, {"train", r.train}, {"failure", r.failure}};
  nlohmann::json o{{"name", r.name},
                   {"train", r.train},
                   {"depth", r.depth},
                   {"decel", r.decel},
                   {"peak_force_meas", r.peak_force_meas},
                   {"peak_force_model", r.peak_force_model},
                   {"err_peak_force_pct", FiniteOrNull(r.err_force_pct)}};
  o["vel_channel"] =
      r.has_vel ? nlohmann::json(std::string(ChannelName(r.vel_channel))) : nlohmann::json(nullptr);
  o["vel_unit"] =
      r.has_vel ? nlohmann::json(std::string(ChannelUnit(r.vel_channel))) : nlohmann::json(nullptr);
  o["peak_vel_meas"] = FiniteOrNull(r.peak_vel_meas);
  o["peak_vel_model"] = FiniteOrNull(r.peak_vel_model);
  o["err_peak_vel_pct"] = FiniteOrNull(r.err_vel_pct);
  o["max_disp_meas"] = FiniteOrNull(r.max_disp_meas);
  o["max_disp_model"] = FiniteOrNull(r.max_disp_model);
  o["err_max_disp_pct"] = FiniteOrNull(r.err_disp_pct);
  nlohmann::json rm;
  for (int ci = 0; ci < kNumChannels; ++ci)
    rm[std::string(ChannelName(static_cast<Channel>(ci)))] = FiniteOrNull(r.rmse[ci]);
  o["rmse"] = rm;
  return o;
}

nlohmann::json ValidateJson(const ValidateArgs& a, const Campaign& c, const ValidationReport& rep) {
  nlohmann::json j;
  j["model"] = std::string(ModelName(c.model));
  j["campaign"] = a.campaign;
  j["params"] = a.params;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : rep.rows) rows.push_back(RowJson(r));
  j["experiments"] = rows;
  j["summary"] = {{"held_out", StatsJson(rep.held_out)},
                  {"train", StatsJson(rep.train)},
                  {"all", StatsJson(rep.all)}};
  j["failed"] = rep.failed;
  j["warnings"] = c.warnings;
  return j;
}

std::string ValidateText(const ValidateArgs& a, const ValidationReport& rep) {
  std::string t =
      fmt::format("validate {} on {} ({} experiments)\n", a.params, a.campaign, rep.rows.size());
  const auto [vs, vu] = VelocityLabel(rep);
  t += fmt::format(
      "  {:<10} {:<8} {:>9} {:>9} {:>8}  {:>9} {:>9} {:>8}  {:>8} {:>8} {:>8}  {:>8} {:>11} "
      "{:>8}\n",
      "experiment", "role", "F meas", "F model", "err", vs + " meas", vs + " model", "err",
      "d meas", "d model", "err", "rmse F", "rmse " + vs, "rmse d");
  t += fmt::format(
      "  {:<10} {:<8} {:>9} {:>9} {:>8}  {:>9} {:>9} {:>8}  {:>8} {:>8} {:>8}  {:>8} {:>11} "
      "{:>8}\n",
      "", "", "[N]", "[N]", "[%]", vu, vu, "[%]", "[mm]", "[mm]", "[%]", "[N]", vu, "[mm]");
  for (const auto& r : rep.rows) {
    if (!r.failure.empty()) {
      t += fmt::format("  {:<10} {:<8} FAILED: {}\n", r.name, r.train ? "train" : "held-out",
                       r.failure);
      continue;
    }
    const int vi = static_cast<int>(r.vel_channel);
    t += fmt::format("  {:<10} {:<8} {} {} {}  {} {} {}  {} {} {}  {} {} {}\n", r.name,
                     r.train ? "train" : "held-out", Cell(r.peak_force_meas, 9, ".4g"),
                     Cell(r.peak_force_model, 9, ".4g"), Cell(r.err_force_pct, 8, "+.2f"),
                     Cell(r.peak_vel_meas, 9, ".4g"), Cell(r.peak_vel_model, 9, ".4g"),
                     Cell(r.err_vel_pct, 8, "+.2f"), Cell(r.max_disp_meas * 1e3, 8, ".4g"),
                     Cell(r.max_disp_model * 1e3, 8, ".4g"), Cell(r.err_disp_pct, 8, "+.2f"),
                     Cell(r.rmse[0], 8, ".3g"), Cell(r.has_vel ? r.rmse[vi] : NAN, 11, ".3g"),
                     Cell(r.rmse[3] * 1e3, 8, ".3g"));
  }
  auto pair = [](double mean, double mx) {
    return std::isfinite(mean) ? fmt::format("{:.2f}/{:.2f} %", mean, mx) : std::string("—");
  };
  auto stats = [&](const char* name, const ValidationStats& s) {
    if (s.count == 0) return;
    t +=
        fmt::format("  {:<10} {:>3} exp.  |err| mean/max: peak force {}, peak {} {}, max disp {}\n",
                    name, s.count, pair(s.mean_force, s.max_force), vs, pair(s.mean_vel, s.max_vel),
                    pair(s.mean_disp, s.max_disp));
  };
  t += "summary (a channel no experiment has: —):\n";
  stats("held-out", rep.held_out);
  stats("train", rep.train);
  stats("all", rep.all);
  return t;
}
}  // namespace

void RegisterValidate(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  CLI::App* cmd = AddCampaignCommand(app, "validate",
                                     "Compare parameters with every experiment of a campaign", *a);
  cmd->add_option("--params", a->params, "parameter file (e.g. written by `hrimpact fit --output`)")
      ->required();
  AddOptions(cmd, {{"--train", &a->train,
                    "experiments to mark as training (default: the file's [meta] train)"},
                   {"--json", &a->json, "print the report as one JSON object"}});
  cmd->callback([a] {
    const Campaign c = a->Load();
    const ModelParams p = LoadParamFile(a->params, c.model).params;
    std::vector<std::string> train;
    if (!a->train.empty()) {
      std::size_t s = 0;
      while (true) {
        const std::size_t k = a->train.find(',', s);
        const std::string n =
            a->train.substr(s, k == std::string::npos ? std::string::npos : k - s);
        if (!n.empty()) train.push_back(n);
        if (k == std::string::npos) break;
        s = k + 1;
      }
      c.Select(train, "--train");
    } else {
      train = ReadTrainList(a->params);
    }
    const ValidationReport rep = Validate(c, p, train, a->ContactLaw());
    if (a->json)
      std::puts(ValidateJson(*a, c, rep).dump(2).c_str());
    else
      std::fputs(ValidateText(*a, rep).c_str(), stdout);
    if (rep.failed)
      throw CliExit(3, fmt::format("{} simulation(s) failed (see the FAILED rows)", rep.failed));
  });
}

}  // namespace hrimpact::cli
