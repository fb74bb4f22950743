// The report tests' campaigns: a few experiments per model simulated with known
// parameters, logged as a measurement would be, and the parameter sets that judge them.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/params_io.hpp"
#include "test_files.hpp"

namespace hrimpact::testing {

namespace fs = std::filesystem;

// A small campaign: the model simulated at depths x decels, logged from 40 ms before
// contact on a clock that starts at 0, with deterministic small noise on the force.
inline void WriteCampaign(const fs::path& dir, const ModelParams& params,
                          const std::vector<double>& depths_mm, const std::vector<double>& decels,
                          const std::string& subject) {
  fs::create_directories(dir);
  const bool pmla = params.kind() == ModelKind::kPmla;
  std::string toml = fmt::format("model = \"{}\"\nsynthetic = true\n", pmla ? "pmla" : "human");
  SimData ws;
  for (double h : depths_mm)
    for (double a : decels) {
      const std::string name = fmt::format("h{:g}_a{:g}", h, a);
      Scenario sc;
      sc.robot.depth = h * 1e-3;
      sc.robot.decel = a;
      sc.t_end = 0.45;
      std::vector<double> times;
      for (int i = 0; i <= 450; ++i) times.push_back(i * 1e-3);
      std::vector<Sample> out;
      ASSERT_EQ(SimulateAt(params, sc, {}, ws, times, out).status, SimStatus::kOk);
      std::string csv = pmla ? "t,force,omega,disp\n" : "t,force,vel,disp\n";
      for (int i = -40; i <= 450; ++i) {
        const double t = 0.04 + i * 1e-3;
        const double noise = 0.01 * std::sin(12.9898 * (i + 50));
        if (i < 0) {
          csv += fmt::format("{:.4f},{:.6g},0,0\n", t, noise);
          continue;
        }
        const Sample& s = out[static_cast<std::size_t>(i)];
        csv += fmt::format("{:.4f},{:.9g},{:.9g},{:.9g}\n", t, s.force + noise,
                           pmla ? s.omega1 : s.vel, s.disp);
      }
      WriteText(dir / (name + ".csv"), csv);
      toml += fmt::format(
          "[[experiment]]\nname = \"{}\"\nfile = \"{}.csv\"\ndepth = {}\ndecel = {}\n{}", name,
          name, h * 1e-3, a, subject.empty() ? "" : fmt::format("subject = \"{}\"\n", subject));
    }
  WriteText(dir / "campaign.toml", toml);
}

// The fixture: 9 PMLA experiments (decels 1, 3, 4 as the paper's Figs. 4-6) and 9 human
// experiments (2, 3, 5 as Figs. 8-10), depths 10/20/30 mm.
struct Fixture {
  fs::path root;
  fs::path pmla, human, pmla_params, human_params;
};

inline Fixture MakeFixture(const std::string& name) {
  Fixture fx;
  fx.root = TempDir(name);
  fx.pmla = fx.root / "pmla";
  fx.human = fx.root / "human";
  ModelParams pm(ModelKind::kPmla), hu(ModelKind::kHuman);
  pm.Set("Kr", 6000.0);
  hu.Set("Kr", 8000.0);
  WriteCampaign(fx.pmla, pm, {10, 20, 30}, {1, 3, 4}, "");
  WriteCampaign(fx.human, hu, {10, 20, 30}, {2, 3, 5}, "S1");
  // Judge them by slightly different parameters (as a fit would give).
  pm.Set("Kr", 5800.0);
  hu.Set("Kr", 8100.0);
  fx.pmla_params = fx.root / "pmla.toml";
  fx.human_params = fx.root / "human.toml";
  WriteText(fx.pmla_params, FormatParamFile(pm));
  WriteText(fx.human_params, FormatParamFile(hu));
  return fx;
}

}  // namespace hrimpact::testing
