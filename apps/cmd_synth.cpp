// hrimpact synth: a synthetic campaign of the paper's experiment grid.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/util/file_io.hpp"

namespace hrimpact::cli {

namespace {
struct SynthArgs : ModelFlags {
  std::string out, depths, decels, ringing;
  std::string rate = "1000", pre_trigger = "0.05", duration = "0.5";
  double noise_force = 0.2, noise_vel = -1, noise_disp = 5e-5;
  std::string seed = "1";
  bool force = false;
};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t c = s.find(',', a);
    const std::string item = s.substr(a, c == std::string::npos ? std::string::npos : c - a);
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    a = c + 1;
  }
  return out;
}

// A measured campaign in --out would be lost: replacing one takes --force. The check
// and the claim are one step: a lock file beside the folder (O_EXCL) is held from the
// check until the campaign is in place, so of two runs into one folder one writes and
// the other is refused. Nothing is claimed for a path the writer will refuse anyway.
void ClaimCampaignFolder(const std::string& out, std::optional<LockFile>& lock) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(out).lexically_normal();
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  if (!target.has_filename() || target.filename() == "." || target.filename() == "..") return;
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent, ec)) return;
  const std::string name = "." + target.filename().string().substr(0, 200) + ".synth-lock";
  const std::string lock_path = (parent / name).string();
  try {
    lock.emplace(lock_path);
  } catch (const InputError&) {
    return;  // the folder cannot be written: the writer says why, naming --out
  }
  if (!lock->held())
    throw InputError(fmt::format(
        "--out {}: another synth is writing a campaign there (its lock file {} exists; remove "
        "it if none runs)",
        out, lock_path));
  if (const fs::path toml = target / "campaign.toml"; fs::exists(toml, ec))
    throw InputError(fmt::format(
        "--out {}: holds a campaign already ({}); give --force to replace it", out, toml.string()));
}

// The synthesizer's fields as flags.
constexpr FieldFlag kSynthFlags[] = {
    {"rate", "--rate"},           {"pre_trigger", "--pre-trigger"},
    {"duration", "--duration"},   {"noise_force", "--noise-force"},
    {"noise_vel", "--noise-vel"}, {"noise_disp", "--noise-disp"},
    {"ringing", "--ringing"},     {"depths, decels", "--depths/--decels"},
    {"out_dir", "--out"}};
}  // namespace

void RegisterSynth(CLI::App& app) {
  auto* cmd = app.add_subcommand("synth", "Write a synthetic campaign (campaign.toml + CSVs)");
  auto a = std::make_shared<SynthArgs>();
  AddModelFlags(cmd, *a, "true parameter");
  cmd->add_option("--out", a->out, "output folder")->required();
  AddOptions(
      cmd,
      {{"--depths", &a->depths, "stop depths, e.g. 5mm,10mm (default: docs/model.md §5 grid)"},
       {"--decels", &a->decels, "decelerations [m/s^2], e.g. 1,2,3 (default 1..5)"},
       {"--rate", &a->rate, "sample rate [Hz] (default 1000; 2kHz)"},
       {"--pre-trigger", &a->pre_trigger, "logging before contact [s] (default 0.05; 50ms)"},
       {"--duration", &a->duration, "logging after contact [s] (default 0.5; 500ms)"},
       {"--noise-force", &a->noise_force, "force noise sigma [N] (default 0.2)"},
       {"--noise-vel", &a->noise_vel,
        "velocity noise sigma: PMLA omega [rad/s] (default 0.02), human vel [m/s] (0.002)"},
       {"--noise-disp", &a->noise_disp, "displacement noise sigma [m] (default 5e-5)"},
       {"--ringing", &a->ringing, "force-sensor resonance after the peak: HZ,DAMPING,AMPLITUDE[N]"},
       {"--seed", &a->seed, "random seed (same seed: byte-identical files)"},
       {"--force", &a->force, "replace a campaign already in --out"}});
  cmd->callback([a, cmd] {
    SynthOptions o;
    o.params = a->Params();
    for (const auto& d : SplitList(a->depths))
      o.depths.push_back(RequirePositive(ParseLength(d, "--depths"), "--depths"));
    for (const auto& d : SplitList(a->decels))
      o.decels.push_back(RequirePositive(ParseNumber(d, "--decels", "m/s^2"), "--decels"));
    if (!a->depths.empty() && o.depths.empty()) throw InputError("--depths: empty list");
    if (!a->decels.empty() && o.decels.empty()) throw InputError("--decels: empty list");
    o.contact = a->ContactLaw();
    o.rate = RequirePositive(ParseQuantity(a->rate, Quantity::kFrequency, "--rate"), "--rate");
    o.pre_trigger = RequirePositive(ParseQuantity(a->pre_trigger, Quantity::kTime, "--pre-trigger"),
                                    "--pre-trigger");
    o.duration =
        RequirePositive(ParseQuantity(a->duration, Quantity::kTime, "--duration"), "--duration");
    o.noise_force = RequireNonNegative(a->noise_force, "--noise-force");
    // -1 is "not given": the model's default; any other negative value is a mistake.
    o.noise_vel = cmd->count("--noise-vel") ? RequireNonNegative(a->noise_vel, "--noise-vel") : -1;
    o.noise_disp = RequireNonNegative(a->noise_disp, "--noise-disp");
    // Each given value with the other list's extremes (the default grid's when not given).
    for (double h : o.depths.empty() ? std::vector<double>{0.005, 0.03} : o.depths)
      for (double d : o.decels.empty() ? std::vector<double>{1.0, 5.0} : o.decels)
        CheckMotion(h, d, "--depths/--decels");
    if (!a->ringing.empty()) {
      const auto parts = SplitList(a->ringing);
      if (parts.size() != 3)
        throw InputError(fmt::format("--ringing: '{}' must be HZ,DAMPING,AMPLITUDE", a->ringing));
      o.ringing.hz = ParseNumber(parts[0], "--ringing", "Hz");
      o.ringing.damping = ParseNumber(parts[1], "--ringing");
      o.ringing.amplitude = ParseNumber(parts[2], "--ringing", "N");
    }
    o.seed = ParseSeedFlag(a->seed);
    std::optional<LockFile> lock;
    if (!a->force) ClaimCampaignFolder(a->out, lock);
    SynthResult r;
    WithFlags([&] { r = WriteSynthCampaign(a->out, o); }, kSynthFlags);
    if (!r.ok()) throw CliExit(3, r.message);  // numerical: nothing was written
    std::printf("wrote synthetic %s campaign to %s (seed %llu)\n", a->model.c_str(), a->out.c_str(),
                static_cast<unsigned long long>(o.seed));
  });
}

}  // namespace hrimpact::cli
