#include "cli_common.hpp"

#include <fmt/format.h>
#include <stdio_ext.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <type_traits>

#include "commands.hpp"
#include "hrimpact/core/sample_columns.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::cli {

ModelKind ParseModelFlag(const std::string& text) {
  auto k = ParseModelKind(text);
  if (!k)
    throw InputError(fmt::format("--model: unknown model '{}' (expected pmla or human)", text));
  return *k;
}

Contact ParseContactFlag(const std::string& text) {
  auto c = ParseContact(text);
  if (!c)
    throw InputError(fmt::format(
        "--contact: unknown contact law '{}' (expected bilateral or unilateral)", text));
  return *c;
}

std::optional<hrimpact::ContactLaw> ParseContactLawFlag(const std::string& text) {
  if (text.empty()) return std::nullopt;
  auto l = ParseContactLaw(text);
  if (!l)
    throw InputError(fmt::format(
        "--contact-law: unknown contact law '{}' (expected kelvin-voigt or hunt-crossley)", text));
  return l;
}

ModelParams LoadModelParams(ModelKind kind, const std::string& params_file,
                            const std::vector<std::string>& sets,
                            std::optional<hrimpact::ContactLaw> law) {
  ModelParams p(kind);
  if (!params_file.empty()) p = LoadParamFile(params_file, kind).params;
  if (law) p.set_contact_law(*law);
  for (const auto& s : sets) ApplySetting(p, s, "--set");
  return p;
}

std::string SamplesCsv(ModelKind kind, const std::vector<Sample>& samples, bool robot_body) {
  std::string out;
  out.reserve(samples.size() * 120 + 100);
  if (robot_body) {  // the library's table of columns, sdot after s (docs/model.md §11)
    const auto cols = SampleColumns(kind, true);
    for (std::size_t c = 0; c < cols.size(); ++c) out += (c ? "," : "") + std::string(cols[c].name);
    out += '\n';
    auto it = std::back_inserter(out);
    for (const auto& s : samples) {
      for (std::size_t c = 0; c < cols.size(); ++c) {
        if (c) out += ',';
        if (!cols[c].value)
          fmt::format_to(it, "{}", s.*cols[c].mode);
        else if (c == 0)
          fmt::format_to(it, "{:.9g}", s.*cols[c].value);
        else
          fmt::format_to(it, "{:.12g}", s.*cols[c].value);
      }
      out += '\n';
    }
  } else if (kind == ModelKind::kPmla) {
    out += "t,s,force,x,phi,omega,disp,vel,mode\n";
    for (const auto& s : samples)
      fmt::format_to(std::back_inserter(out),
                     "{:.9g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{}\n", s.t,
                     s.s, s.force, s.x, s.phi1, s.omega1, s.disp, s.vel, s.mode1);
  } else {
    out += "t,s,force,x,phi1,omega1,phi2,omega2,disp,vel,mode1,mode2\n";
    for (const auto& s : samples)
      fmt::format_to(
          std::back_inserter(out),
          "{:.9g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{},{}\n",
          s.t, s.s, s.force, s.x, s.phi1, s.omega1, s.phi2, s.omega2, s.disp, s.vel, s.mode1,
          s.mode2);
  }
  return out;
}

Campaign LoadCampaignFlag(const std::string& dir, double filter_hz) {
  RequireNonNegative(filter_hz, "--filter-hz");
  CampaignOptions co;
  co.filter_hz = filter_hz;
  static constexpr FieldFlag kFilter[] = {{"filter_hz", "--filter-hz"}};
  Campaign c;
  WithFlags([&] { c = LoadCampaign(dir, co); }, kFilter);
  for (const auto& w : c.warnings) std::fprintf(stderr, "hrimpact: warning: %s\n", w.c_str());
  return c;
}

void WriteOutput(const std::string& path, const std::string& content) {
  if (path == "-") {
    WriteStdout(content);
    return;
  }
  WriteFileAtomic(path, content);
}

std::vector<std::string> CampaignFiles(const Campaign& c) {
  namespace fs = std::filesystem;
  std::vector<std::string> files = {(fs::path(c.dir) / "campaign.toml").string()};
  for (const Experiment& e : c.experiments) files.push_back((fs::path(c.dir) / e.file).string());
  return files;
}

void WriteStdout(std::string_view content) {
  errno = 0;
  if (std::fwrite(content.data(), 1, content.size(), stdout) != content.size() ||
      std::fflush(stdout) != 0) {
    const int err = errno;
    __fpurge(stdout);  // reported here: nothing left for the exit's check to report again
    clearerr(stdout);
    throw CliExit(2, fmt::format("cannot write to standard output: {}",
                                 err ? std::strerror(err) : "write error"));
  }
}

OutputStream::OutputStream(const std::string& path) {
  if (path == "-") return;
  try {
    file_.emplace(path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--output {}", e.what()));  // the flag, then the path
  }
}

void OutputStream::Write(std::string_view text) {
  if (file_) return file_->Write(text);
  WriteStdout(text);
}

void OutputStream::Commit() {
  if (file_) file_->Commit();
}

void OutputStream::Discard() { file_.reset(); }

double RequirePositive(double v, const std::string& flag) {
  if (!std::isfinite(v) || v <= 0)
    throw InputError(fmt::format("{}: must be a finite number > 0 (got {})", flag, v));
  return v;
}

std::optional<double> ParseArea(const std::string& text, const std::string& flag) {
  if (text.empty()) return std::nullopt;
  const double a = RequirePositive(ParseNumber(text, flag, "cm^2"), flag);
  if (a < kMinArea || a > kMaxArea)
    throw InputError(
        fmt::format("{}: {:g} cm^2 is outside [{:g}, {:g}] cm^2", flag, a, kMinArea, kMaxArea));
  return a;
}

double RequireNonNegative(double v, const std::string& flag) {
  if (!std::isfinite(v) || v < 0)
    throw InputError(fmt::format("{}: must be a finite number >= 0 (got {})", flag, v));
  return v;
}

double CheckRtol(double v, const std::string& flag) {
  if (!(v > 0 && v < 1)) throw InputError(fmt::format("{}: must be in (0, 1) (got {})", flag, v));
  if (v < kMinMeetableRtol)
    throw InputError(fmt::format("{}: {} is below what double precision can meet (>= {:g})", flag,
                                 v, kMinMeetableRtol));
  return v;
}

void AddMethodFlag(CLI::App* cmd, std::string& method) {
  cmd->add_option(
      "--method", method,
      fmt::format("integrator: dopri5 | dop853 (default {})", MethodName(SimOptions{}.method)));
}

void ApplyMethodFlag(const std::string& text, Method& method) {
  if (!text.empty()) method = MethodNamed(text, "--method");
}

void AddRenderFlags(CLI::App* cmd, RenderFlags& r, std::string_view force_max_default) {
  cmd->add_option("--haptic-scale", r.haptic_scale,
                  "haptic scale kappa of the render force, in (0, 1] (default 1)");
  cmd->add_option("--force-max", r.force_max,
                  fmt::format("render force limit F_max (20N; default {})", force_max_default));
  cmd->add_option("--rtol", r.rtol, "relative tolerance (default 1e-8)");
}

void ApplyRenderFlags(const RenderFlags& r, double& haptic_scale, double& force_max, double& rtol) {
  if (!r.haptic_scale.empty()) {
    haptic_scale = ParseNumber(r.haptic_scale, "--haptic-scale");
    if (!(haptic_scale > 0 && haptic_scale <= 1))
      throw InputError(fmt::format("--haptic-scale: must be in (0, 1] (got {})", r.haptic_scale));
  }
  if (!r.force_max.empty())
    force_max =
        RequirePositive(ParseQuantity(r.force_max, Quantity::kForce, "--force-max"), "--force-max");
  if (!r.rtol.empty()) rtol = CheckRtol(ParseNumber(r.rtol, "--rtol"));
}

std::uint64_t ParseSeedFlag(const std::string& text, const std::string& flag) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end)
    throw InputError(fmt::format("{}: '{}' is not an integer in [0, 2^64)", flag, text));
  return v;
}

void CheckMotion(double depth, double decel, const std::string& flag) {
  if (std::string why = ValidateDepthDecel(depth, decel); !why.empty())
    throw InputError(fmt::format("{}: {}", flag, why));
}

double ResolveDepth(const std::string& depth, const std::string& speed, double decel) {
  if (!depth.empty() && !speed.empty())
    throw InputError(
        "--depth and --speed are mutually exclusive (--speed V gives the depth h = V^2/(2a))");
  if (depth.empty() && speed.empty())
    throw InputError(
        "give exactly one of --depth LEN (stop depth) or --speed V (contact speed, m/s)");
  const std::string flag = depth.empty() ? "--speed" : "--depth";
  double h;
  if (!depth.empty()) {
    h = RequirePositive(ParseLength(depth, "--depth"), "--depth");
  } else {
    const double v = RequirePositive(ParseNumber(speed, "--speed", "m/s"), "--speed");
    h = v * v / (2 * RequirePositive(decel, "--decel"));
  }
  if (h > kMaxStopDepth)
    throw InputError(
        fmt::format("{}: stop depth {:g} m is implausible for a forearm impact "
                    "(at most {:g} m; lengths take units, e.g. 20mm)",
                    flag, h, kMaxStopDepth));
  return h;
}

double ParseDecel(const std::string& text, const std::string& flag) {
  const double a = RequirePositive(ParseNumber(text, flag, "m/s^2"), flag);
  if (a < kMinDeceleration)
    throw InputError(fmt::format("{}: {:g} m/s^2 is below {:g} m/s^2", flag, a, kMinDeceleration));
  if (a > kMaxDeceleration)
    throw InputError(fmt::format("{}: {:g} m/s^2 is implausible (at most {:g} m/s^2)", flag, a,
                                 kMaxDeceleration));
  return a;
}

double ParseEndTime(const std::string& text, const std::string& flag) {
  const double t_end = RequirePositive(ParseQuantity(text, Quantity::kTime, flag), flag);
  if (t_end > kMaxEndTime)
    throw InputError(fmt::format("{}: {:g} s is longer than {:g} s", flag, t_end, kMaxEndTime));
  return t_end;
}

double EndTimeOrSettled(bool given, const std::string& t_end, const RobotMotion& motion) {
  return given ? ParseEndTime(t_end, "--t-end") : SettledEndTime(motion);
}

double ParseLimitMaxDepth(const std::string& max_depth, const std::string& max_speed, double decel,
                          double fallback) {
  if (!max_depth.empty() && !max_speed.empty())
    throw InputError("--max-depth and --max-speed are mutually exclusive");
  if (!max_depth.empty())
    return RequirePositive(ParseLength(max_depth, "--max-depth"), "--max-depth");
  if (!max_speed.empty()) {
    const double v = RequirePositive(ParseNumber(max_speed, "--max-speed", "m/s"), "--max-speed");
    return v * v / (2 * decel);
  }
  return fallback;
}

void WarnOutsideDomain(const std::vector<std::string>& domain) {
  if (domain.empty()) return;
  std::string line;
  for (const auto& s : domain) line += (line.empty() ? "" : "; ") + s;
  std::fprintf(stderr, "hrimpact: warning: outside the validated domain of the models: %s\n",
               line.c_str());
}

void WarnRun(ModelKind kind, const Scenario& sc, const Metrics& metrics) {
  const RunChecks run = CheckRun(kind, sc, metrics);
  WarnOutsideDomain(run.domain);
  for (const auto& s : run.invalid)
    std::fprintf(stderr, "hrimpact: warning: %s\n", FieldsToFlags(s).c_str());
}

std::string FieldsToFlags(const std::string& message, std::span<const FieldFlag> command) {
  static constexpr FieldFlag kShared[] = {
      {"region", "--region"},   {"site", "--site"},
      {"area", "--area"},       {"robot_mass", "--robot-mass"},
      {"payload", "--payload"}, {"max_depth", "--max-depth"},
      {"t_end", "--t-end"},     {"allow_other_region", "--allow-other-region"}};
  std::string out = message;
  const std::span<const FieldFlag> tables[] = {command, kShared};
  [&] {
    for (const auto& table : tables)
      for (const auto& [field, flag] : table)
        if (out.starts_with(std::string(field) + ": ")) {
          out = std::string(flag) + out.substr(field.size());
          return;
        }
  }();
  // Field names inside the text ("needs allow_other_region", "t_end >= 2 s").
  for (const auto& table : tables)
    for (const auto& [field, flag] : table) {
      if (field.find('_') == std::string_view::npos) continue;
      for (auto p = out.find(field); p != std::string::npos; p = out.find(field, p + flag.size())) {
        if (p >= 2 && out.compare(p - 2, 2, "--") == 0) continue;
        out.replace(p, field.size(), flag);
      }
    }
  return out;
}

// Progress on stderr: at most 4 lines a second on a terminal, one each 5 s otherwise.
std::function<void(std::size_t, std::size_t)> ProgressPrinter(
    std::chrono::steady_clock::time_point t0, std::string_view what, std::string_view items) {
  const bool tty = ::isatty(2) != 0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(t0);
  return
      [=, what = std::string(what), items = std::string(items)](std::size_t done, std::size_t n) {
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - *last).count();
        if (done < n && since < (tty ? 0.25 : 5.0)) return;
        *last = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double eta =
            done > 0 ? el * static_cast<double>(n - done) / static_cast<double>(done) : 0;
        std::fprintf(
            stderr, "%s%s: %zu / %zu %s (%.1f %%), %.1f s elapsed, %.1f s left%s", tty ? "\r" : "",
            what.c_str(), done, n, items.c_str(),
            100.0 * static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, n)),
            el, eta, tty ? (done == n ? "\n" : "") : "\n");
        std::fflush(stderr);
      };
}

void AddModelFlags(CLI::App* cmd, ModelFlags& m, std::string_view role) {
  cmd->add_option("--model", m.model, "pmla | human")->required();
  cmd->add_option("--params", m.params, fmt::format("{} file (TOML), see `hrimpact params`", role));
  cmd->add_option("--set", m.sets, fmt::format("override a {}: NAME=VALUE (repeatable)", role));
  cmd->add_option("--contact", m.contact, "bilateral (default, the paper's) | unilateral");
  cmd->add_option("--contact-law", m.contact_law,
                  "kelvin-voigt (default, the paper's) | hunt-crossley (docs/model.md §12)");
}

CLI::App* AddCampaignCommand(CLI::App& app, const std::string& name, const std::string& about,
                             CampaignFlags& c) {
  CLI::App* cmd = app.add_subcommand(name, about);
  cmd->add_option("--campaign", c.campaign, "campaign folder (campaign.toml + CSVs)")->required();
  cmd->add_option("--contact", c.contact, "bilateral (default) | unilateral");
  cmd->add_option("--filter-hz", c.filter_hz, "zero-phase low-pass of the measurements [Hz]");
  return cmd;
}

void AddIsoFlags(CLI::App* cmd, IsoFlags& f, const std::string& region_help, bool required) {
  cmd->add_option("--region", f.region, region_help)->required(required);
  cmd->add_option("--area", f.area, "contact area A [cm^2] (adds the pressure limits)");
  cmd->add_option("--site", f.site, "specific area of the region (default: lowest pressure)");
  cmd->add_option("--iso-data", f.iso_data,
                  "ISO/TS 15066 body-model data file (TOML; default: the bundled iso15066.toml)");
}

void AddOptions(CLI::App* cmd, std::initializer_list<OptionSpec> options) {
  for (const OptionSpec& o : options)
    std::visit(
        [&](auto* target) {
          if constexpr (std::is_same_v<decltype(target), bool*>)
            cmd->add_flag(o.flag, *target, o.help);
          else
            cmd->add_option(o.flag, *target, o.help);
        },
        o.target);
}

void ThrowIfFailed(const SimResult& res) {
  if (res.status == SimStatus::kOk) return;
  if (res.status == SimStatus::kInvalidInput) throw InputError(res.message);
  throw CliExit(3,
                fmt::format("simulation failed ({}): {}", SimStatusName(res.status), res.message));
}

}  // namespace hrimpact::cli
