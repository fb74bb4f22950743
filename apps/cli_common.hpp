// Helpers shared by the subcommands: parameter loading, CSV/JSON output, flag checks.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace hrimpact::cli {

/// Parses --model (throws InputError naming the flag).
ModelKind ParseModelFlag(const std::string& text);
/// Parses --contact.
Contact ParseContactFlag(const std::string& text);
/// --contact-law kelvin-voigt | hunt-crossley (docs/model.md §12); empty: none given.
std::optional<hrimpact::ContactLaw> ParseContactLawFlag(const std::string& text);

/// Defaults, overridden by --params FILE, then by each --set NAME=VALUE. `law`
/// (--contact-law) replaces the file's contact law before the settings (which name that
/// law's parameters).
ModelParams LoadModelParams(ModelKind kind, const std::string& params_file,
                            const std::vector<std::string>& sets,
                            std::optional<hrimpact::ContactLaw> law = std::nullopt);

/// The model flags of a command that simulates one model: --model (required), --params,
/// --set NAME=VALUE (repeatable) and --contact. A command's arguments derive from it.
struct ModelFlags {
  std::string model, params, contact = "bilateral";
  std::vector<std::string> sets;

  ModelKind Kind() const { return ParseModelFlag(model); }
  /// The defaults of Kind(), then --params, then each --set.
  ModelParams Params() const {
    return LoadModelParams(Kind(), params, sets, ParseContactLawFlag(contact_law));
  }
  Contact ContactLaw() const { return ParseContactFlag(contact); }
  std::string contact_law;  ///< --contact-law (empty: the parameter file's, else Kelvin–Voigt)
};
/// Adds the five flags to `cmd` (--contact-law too); `role` names the parameters in the help ("true
/// parameter": synth's, from which the data are simulated).
void AddModelFlags(CLI::App* cmd, ModelFlags& m, std::string_view role = "parameter");

/// CSV of the samples with the model's columns (header row; mode columns as integers);
/// `robot_body` (a robot with finite mass): sdot after s.
std::string SamplesCsv(ModelKind kind, const std::vector<Sample>& samples, bool robot_body = false);

/// Loads --campaign DIR with the optional zero-phase low-pass --filter-hz (0: none);
/// prints the campaign's plausibility warnings to stderr.
Campaign LoadCampaignFlag(const std::string& dir, double filter_hz);

/// The campaign flags of fit and validate: --campaign DIR (required), --contact (the
/// law the campaign is simulated with) and --filter-hz. A command's arguments derive from it.
struct CampaignFlags {
  std::string campaign, contact = "bilateral";
  double filter_hz = 0;

  Campaign Load() const { return LoadCampaignFlag(campaign, filter_hz); }
  Contact ContactLaw() const { return ParseContactFlag(contact); }
};
/// The subcommand `name` of `app` over one campaign, with `c`'s flags added first.
CLI::App* AddCampaignCommand(CLI::App& app, const std::string& name, const std::string& about,
                             CampaignFlags& c);

/// The ISO/TS 15066 limit flags: --region, --area, --site and --iso-data. A command's
/// arguments derive from it.
struct IsoFlags {
  std::string region, area, site, iso_data;
};
/// Adds --region (with the command's help; required when `required`), --area, --site and
/// --iso-data.
void AddIsoFlags(CLI::App* cmd, IsoFlags& f, const std::string& region_help, bool required);

/// The files a campaign was read from: campaign.toml and every experiment's CSV (for
/// RefuseOutputIsInput).
std::vector<std::string> CampaignFiles(const Campaign& c);

/// Writes text to stdout; a write error throws CliExit(2, "cannot write to standard
/// output: REASON").
void WriteStdout(std::string_view content);

/// Writes text to a file atomically, or to stdout for "-".
void WriteOutput(const std::string& path, const std::string& content);

/// An output written in pieces: an AtomicFile for a file (published whole by
/// Commit(), removed otherwise), or stdout for "-".
class OutputStream {
 public:
  explicit OutputStream(const std::string& path);
  void Write(std::string_view text);
  void Commit();
  /// Drops what was written (a file keeps its old content).
  void Discard();

 private:
  std::optional<AtomicFile> file_;
};

/// --decel: finite, > 0 and at most kMaxDeceleration [m/s^2] (unit suffix allowed).
double ParseDecel(const std::string& text, const std::string& flag);
/// --t-end: a time (500ms, 0.5s, 0.5), finite, > 0 and at most kMaxEndTime [s].
double ParseEndTime(const std::string& text, const std::string& flag);

/// --area: a contact area in cm^2 ("1.5", "1.5cm^2", "150mm^2"), finite and within
/// [kMinArea, kMaxArea]; nullopt when empty. The one check of every command's --area.
inline constexpr double kMinArea = 1e-3, kMaxArea = 1e4;  // [cm^2]
std::optional<double> ParseArea(const std::string& text, const std::string& flag = "--area");

/// A value that must be finite and >= 0 (noise levels, filter frequencies).
double RequireNonNegative(double v, const std::string& flag);

/// --rtol: in (0, 1) and at least kMinMeetableRtol (what double precision can meet).
double CheckRtol(double v, const std::string& flag = "--rtol");

/// --method: the stepper, dopri5 | dop853 (empty: the library's default); the one
/// registration and check of every command's --method.
void AddMethodFlag(CLI::App* cmd, std::string& method);
/// Sets `method` from the flag's text when given; throws InputError naming the flag.
void ApplyMethodFlag(const std::string& text, Method& method);

/// The render flags of rt and fmu, as given (empty: the library's default): --haptic-scale
/// kappa and --force-max F_max of the render force min(F_max, max(0, kappa F)), and --rtol.
struct RenderFlags {
  std::string haptic_scale, force_max, rtol;
};
/// Adds the three flags; `force_max_default` is said in the help ("none", "1e6").
void AddRenderFlags(CLI::App* cmd, RenderFlags& r, std::string_view force_max_default);
/// Sets each given flag's value (kappa in (0, 1], F_max > 0 with a force unit allowed, rtol
/// as CheckRtol); throws InputError naming the flag.
void ApplyRenderFlags(const RenderFlags& r, double& haptic_scale, double& force_max, double& rtol);

/// --seed: a non-negative integer below 2^64 given as text (CLI11 would wrap "-1").
std::uint64_t ParseSeedFlag(const std::string& text, const std::string& flag = "--seed");

/// hrimpact::ValidateDepthDecel as an InputError naming `flag` (depth, deceleration and
/// the derived contact speed and stop time).
void CheckMotion(double depth, double decel, const std::string& flag);

/// Throws InputError "FLAG: must be > 0 (got X)" unless finite and > 0.
double RequirePositive(double v, const std::string& flag);

/// Stop depth h [m] from --depth LEN or --speed V (the robot's speed at contact [m/s]:
/// h = V^2 / (2 decel)); exactly one of the two texts must be non-empty.
/// Throws InputError naming the flags otherwise or when a value is not > 0.
double ResolveDepth(const std::string& depth, const std::string& speed, double decel);

/// The window: --t-end when given (checked as ParseEndTime), else the settled window of
/// the motion (hrimpact::SettledEndTime: the robot's stop + settling, at least 0.5 s).
double EndTimeOrSettled(bool given, const std::string& t_end, const RobotMotion& motion);

/// The upper end of `limit`'s search [m]: --max-depth LEN, or --max-speed V (h = V^2/(2
/// decel)), mutually exclusive; neither: `fallback`. Throws InputError naming the flag.
double ParseLimitMaxDepth(const std::string& max_depth, const std::string& max_speed, double decel,
                          double fallback);

/// Prints to stderr one line when the run leaves the models' validated domain and one
/// when its window was cut short (hrimpact::CheckRun, docs/model.md §9.4).
void WarnRun(ModelKind kind, const Scenario& sc, const Metrics& metrics);
/// The domain line alone, from a list of domain reasons.
void WarnOutsideDomain(const std::vector<std::string>& domain);

/// An options field of the library and the flag that sets it ("fit_names", "--fit").
using FieldFlag = std::pair<std::string_view, std::string_view>;
/// A library message names fields ("region: ...", "allow_other_region"); this names the
/// command-line flags instead ("--region: ...", "--allow-other-region"): the command's own
/// fields (`command`) first, then those every command shares.
std::string FieldsToFlags(const std::string& message, std::span<const FieldFlag> command = {});
/// Runs `f`, rethrowing its InputError with FieldsToFlags applied.
template <class F>
void WithFlags(F&& f, std::span<const FieldFlag> command = {}) {
  try {
    f();
  } catch (const InputError& e) {
    throw InputError(FieldsToFlags(e.what(), command));
  }
}

/// One row of a command's option table: its flag, the variable it sets (a bool: a flag
/// without a value) and its help.
struct OptionSpec {
  const char* flag;
  std::variant<std::string*, std::vector<std::string>*, double*, int*, long*, unsigned*,
               std::uint64_t*, bool*>
      target;
  const char* help;
};
/// Adds the table's options to `cmd` in order (the order of its --help).
void AddOptions(CLI::App* cmd, std::initializer_list<OptionSpec> options);

/// Progress on stderr for a long run ("WHAT: done / n ITEMS (%), elapsed, left"): at most 4
/// lines a second on a terminal (one line, rewritten), one each 5 s otherwise.
std::function<void(std::size_t, std::size_t)> ProgressPrinter(
    std::chrono::steady_clock::time_point t0, std::string_view what, std::string_view items);

/// Maps a SimResult's failure to an exit (code 3, message naming the cause and time).
void ThrowIfFailed(const SimResult& res);

}  // namespace hrimpact::cli
