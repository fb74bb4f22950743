// hrimpact validate: parameters against every experiment of a campaign.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/error.hpp"
#include "hrimpact/validate.hpp"

namespace hrimpact::cli {

namespace {
struct ValidateArgs {
  std::string campaign, params, train, contact = "bilateral";
  double filter_hz = 0;
  bool json = false;
};

nlohmann::json StatsJson(const ValidationStats& s) {
  return {{"count", s.count},         {"mean_abs_err_force_pct", s.mean_force},
          {"max_abs_err_force_pct", s.max_force}, {"mean_abs_err_vel_pct", s.mean_vel},
          {"max_abs_err_vel_pct", s.max_vel},     {"mean_abs_err_disp_pct", s.mean_disp},
          {"max_abs_err_disp_pct", s.max_disp}};
}
}  // namespace

void RegisterValidate(CLI::App& app) {
  auto* cmd = app.add_subcommand("validate", "Compare parameters with every experiment of a campaign");
  auto a = std::make_shared<ValidateArgs>();
  cmd->add_option("--campaign", a->campaign, "campaign folder")->required();
  cmd->add_option("--params", a->params, "parameter file (e.g. written by `hrimpact fit --output`)")->required();
  cmd->add_option("--train", a->train, "experiments to mark as training (default: the file's [meta] train)");
  cmd->add_option("--contact", a->contact, "bilateral (default) | unilateral");
  cmd->add_option("--filter-hz", a->filter_hz, "zero-phase low-pass of the measurements [Hz]");
  cmd->add_flag("--json", a->json, "print the report as one JSON object");
  cmd->callback([a] {
    const Campaign c = LoadCampaignFlag(a->campaign, a->filter_hz);
    const ModelParams p = LoadParamFile(a->params, c.model).params;
    std::vector<std::string> train;
    if (!a->train.empty()) {
      std::size_t s = 0;
      while (true) {
        const std::size_t k = a->train.find(',', s);
        const std::string n = a->train.substr(s, k == std::string::npos ? std::string::npos : k - s);
        if (!n.empty()) train.push_back(n);
        if (k == std::string::npos) break;
        s = k + 1;
      }
      c.Select(train, "--train");
    } else {
      train = ReadTrainList(a->params);
    }
    const ValidationReport rep = Validate(c, p, train, ParseContactFlag(a->contact));
    if (a->json) {
      nlohmann::json j;
      j["model"] = std::string(ModelName(c.model));
      j["campaign"] = a->campaign;
      j["params"] = a->params;
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& r : rep.rows) {
        if (!r.failure.empty()) {
          rows.push_back({{"name", r.name}, {"train", r.train}, {"failure", r.failure}});
          continue;
        }
        nlohmann::json o{{"name", r.name},
                         {"train", r.train},
                         {"depth", r.depth},
                         {"decel", r.decel},
                         {"peak_force_meas", r.peak_force_meas},
                         {"peak_force_model", r.peak_force_model},
                         {"err_peak_force_pct", r.err_force_pct}};
        if (r.has_vel) {
          o["vel_channel"] = std::string(ChannelName(r.vel_channel));
          o["peak_vel_meas"] = r.peak_vel_meas;
          o["peak_vel_model"] = r.peak_vel_model;
          o["err_peak_vel_pct"] = r.err_vel_pct;
        }
        if (r.has_disp) {
          o["max_disp_meas"] = r.max_disp_meas;
          o["max_disp_model"] = r.max_disp_model;
          o["err_max_disp_pct"] = r.err_disp_pct;
        }
        nlohmann::json rm;
        for (int ci = 0; ci < kNumChannels; ++ci)
          if (!std::isnan(r.rmse[ci])) rm[std::string(ChannelName(static_cast<Channel>(ci)))] = r.rmse[ci];
        o["rmse"] = rm;
        rows.push_back(o);
      }
      j["experiments"] = rows;
      j["summary"] = {{"held_out", StatsJson(rep.held_out)}, {"train", StatsJson(rep.train)},
                      {"all", StatsJson(rep.all)}};
      j["failed"] = rep.failed;
      std::puts(j.dump(2).c_str());
      if (rep.failed) throw CliExit(3, fmt::format("{} simulation(s) failed (see the FAILED rows)", rep.failed));
      return;
    }
    std::string t = fmt::format("validate {} on {} ({} experiments)\n", a->params, a->campaign,
                                rep.rows.size());
    t += fmt::format("  {:<10} {:<8} {:>9} {:>9} {:>8}  {:>9} {:>9} {:>8}  {:>8} {:>8} {:>8}  {:>8} {:>9} {:>8}\n",
                     "experiment", "role", "F meas", "F model", "err %", "v meas", "v model", "err %",
                     "d meas", "d model", "err %", "rmse F", "rmse v", "rmse d");
    t += fmt::format("  {:<10} {:<8} {:>9} {:>9} {:>8}  {:>9} {:>9} {:>8}  {:>8} {:>8} {:>8}  {:>8} {:>9} {:>8}\n",
                     "", "", "[N]", "[N]", "", "", "", "", "[mm]", "[mm]", "", "[N]", "", "[mm]");
    for (const auto& r : rep.rows) {
      if (!r.failure.empty()) {
        t += fmt::format("  {:<10} {:<8} FAILED: {}\n", r.name, r.train ? "train" : "held-out", r.failure);
        continue;
      }
      const int vi = static_cast<int>(r.vel_channel);
      t += fmt::format(
          "  {:<10} {:<8} {:>9.4g} {:>9.4g} {:>+8.2f}  {:>9.4g} {:>9.4g} {:>+8.2f}  {:>8.4g} {:>8.4g} {:>+8.2f}  "
          "{:>8.3g} {:>9.3g} {:>8.3g}\n",
          r.name, r.train ? "train" : "held-out", r.peak_force_meas, r.peak_force_model, r.err_force_pct,
          r.peak_vel_meas, r.peak_vel_model, r.err_vel_pct, r.max_disp_meas * 1e3, r.max_disp_model * 1e3,
          r.err_disp_pct, r.rmse[0], r.rmse[vi], r.rmse[3] * 1e3);
    }
    auto stats = [&](const char* name, const ValidationStats& s) {
      if (s.count == 0) return;
      t += fmt::format("  {:<10} {:>3} exp.  |err| mean/max: peak force {:.2f}/{:.2f} %, peak vel {:.2f}/{:.2f} %, "
                       "max disp {:.2f}/{:.2f} %\n",
                       name, s.count, s.mean_force, s.max_force, s.mean_vel, s.max_vel, s.mean_disp, s.max_disp);
    };
    t += "summary:\n";
    stats("held-out", rep.held_out);
    stats("train", rep.train);
    stats("all", rep.all);
    std::fputs(t.c_str(), stdout);
    if (rep.failed) throw CliExit(3, fmt::format("{} simulation(s) failed (see the FAILED rows)", rep.failed));
  });
}

}  // namespace hrimpact::cli
