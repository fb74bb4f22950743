// hrimpact sweep: a cartesian grid (or Monte Carlo samples) of scenarios and parameters,
// simulated in parallel, one CSV row per scenario in a deterministic order.
#include <fmt/compile.h>
#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/version.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"
#include "motion_flags.hpp"
#include "robot_flags.hpp"
#include "sweep_dist.hpp"
#include "sweep_parts.hpp"

namespace hrimpact::cli {
namespace {

// The plan's fields as flags.
constexpr FieldFlag kSweepPlanFlags[] = {{"random", "--random"}};

struct SweepArgs : IsoFlags {
  std::string model, depth, decel, params, contact = "bilateral", output = "-";
  std::string contact_law;  // --contact-law (empty: the --params file's, else Kelvin–Voigt)
  MotionArgs motion;        // --motion and the reactive inputs (each a value or a range)
  UrdfMassArgs urdf_mass;   // --urdf ...: the robot mass as the robot's m_u(q)
  std::vector<std::string> sets;
  int threads = 0;
  std::uint64_t random = 0;
  std::string seed = "1";
  std::string t_end;
  double rtol = 1e-6;
  std::string method;
  bool quiet = false;
  std::string part;         // --part K/N: this part of the scenarios only (a job array)
  std::size_t chunk = 256;  // scenarios per work unit
  // Safety column (ISO/TS 15066): --region R [--area CM2] [--site S] [--iso-data FILE].
  bool allow_other_region = false;
};

// The scenario of a row (its motion and time span), for the per-row run checks.
Scenario RowScenario(const SweepPlan& plan, const SweepRow& row) {
  ModelParams params = plan.base;
  Scenario sc;
  std::array<double, kMaxSweepAxes> inputs{};
  plan.PointAt(row.index, params, sc, inputs);
  return sc;
}

// The plan of the command line (every check of its flags).
SweepPlan BuildPlan(const SweepArgs& a) {
  const ModelKind kind = ParseModelFlag(a.model);
  const bool random = a.random > 0;
  SweepPlan plan;
  // --set NAME=A:B:STEP sweeps NAME; --set NAME=VALUE fixes it (like `simulate --set`).
  std::vector<std::string> fixed;
  std::vector<std::pair<std::string, std::string>> swept;
  for (const auto& s : a.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--set '{}': expected NAME=A:B:STEP or NAME=VALUE", s));
    if (s.find(':', eq) != std::string::npos)
      swept.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    else
      fixed.push_back(s);
  }
  plan.base = LoadModelParams(kind, a.params, fixed, ParseContactLawFlag(a.contact_law));
  plan.contact = ParseContactFlag(a.contact);
  plan.t_end = a.t_end.empty() ? 0.0 : ParseEndTime(a.t_end, "--t-end");
  plan.options.rtol = CheckRtol(a.rtol);
  ApplyMethodFlag(a.method, plan.options.method);
  plan.random = a.random;
  plan.seed = ParseSeedFlag(a.seed);
  RefuseOutputIsInput(a.output, "--output", {a.params, a.iso_data});
  AddMotionAxes(a.motion, a.depth, a.decel, kind, random, plan);
  for (const auto& [name, range] : swept) {
    const std::string flag = fmt::format("--set {}", name);
    if (name == "depth" || name == "decel")
      throw InputError(fmt::format("{}: use --{} for the robot's motion", flag, name));
    plan.axes.push_back(ParseSweepAxis(name, range, plan.base, random, flag));
  }
  if (std::string why = plan.Validate(); !why.empty())
    throw InputError(fmt::format("sweep: {}", FieldsToFlags(why, kSweepPlanFlags)));
  return plan;
}

// Everything a run needs, built in place (the extra columns point into `iso`).
struct SweepSetup {
  SweepPlan plan;
  std::vector<SweepColumn> extra;
  std::optional<IsoData> iso;
  int threads = 1;
  std::size_t chunk = 256;
  IndexRange range;
  std::optional<PartInfo> part;
  std::uint64_t fingerprint = 0;
};

// The reactive motion's own columns: when it detected the contact and how deep it went.
void AddMotionColumns(SweepSetup& s) {
  if (s.plan.motion.kind != MotionKind::kReactive) return;
  s.extra.push_back({"t_detect", [](const SweepPlan&, const SweepRow& row, std::string& o) {
                       if (row.metrics.t_detect)
                         fmt::format_to(std::back_inserter(o), FMT_COMPILE("{}"),
                                        *row.metrics.t_detect);
                       else
                         o += "nan";
                     }});
  s.extra.push_back({"stop_depth", [](const SweepPlan&, const SweepRow& row, std::string& o) {
                       fmt::format_to(std::back_inserter(o), FMT_COMPILE("{}"),
                                      row.metrics.stop_depth);
                     }});
}

// in_domain (1/0) for every row; with --region, the verdict's pass/fail and margin
// (data loaded once). A row without a verdict (failed, truncated window, geometry
// left) gets nan.
void AddRegionColumns(const SweepArgs& a, SweepSetup& s) {
  const ModelKind kind = s.plan.base.kind();
  // valid: the run can carry a verdict (not truncated, geometry kept), as assess says.
  s.extra.push_back({"valid", [kind](const SweepPlan& p, const SweepRow& row, std::string& o) {
                       o += row.status != SimStatus::kOk ? "nan"
                            : (RunFlags(kind, RowScenario(p, row), row.metrics) & kRunInvalidMask)
                                ? "0"
                                : "1";
                     }});
  s.extra.push_back({"in_domain", [kind](const SweepPlan& p, const SweepRow& row, std::string& o) {
                       o += row.status != SimStatus::kOk ? "nan"
                            : (RunFlags(kind, RowScenario(p, row), row.metrics) & kRunDomainMask)
                                ? "0"
                                : "1";
                     }});
  if (a.region.empty()) {
    if (!a.site.empty() || !a.area.empty()) throw InputError("--site/--area: need --region");
    return;
  }
  s.iso = LoadIsoData(a.iso_data.empty() ? DefaultIsoDataPath() : a.iso_data);
  const std::optional<double> area = ParseArea(a.area);
  const BodyRegion* region = &ResolveRegion(*s.iso, {.region = a.region,
                                                     .site = a.site,
                                                     .area = area,
                                                     .allow_other_region = a.allow_other_region});
  const SpecificArea* site = &region->Site(a.site);
  auto judge = [=](const SweepPlan& p, const SweepRow& row) {
    return JudgeSummary(kind, *region, *site, RowScenario(p, row), row.metrics, area);
  };
  s.extra.push_back({"iso_pass", [=](const SweepPlan& p, const SweepRow& row, std::string& o) {
                       const Verdict v =
                           row.status != SimStatus::kOk ? Verdict::kInvalid : judge(p, row).verdict;
                       o += v == Verdict::kInvalid ? "nan" : v == Verdict::kPass ? "1" : "0";
                     }});
  s.extra.push_back({"iso_margin", [=](const SweepPlan& p, const SweepRow& row, std::string& o) {
                       const VerdictSummary v =
                           row.status != SimStatus::kOk ? VerdictSummary{} : judge(p, row);
                       if (v.verdict == Verdict::kInvalid) {
                         o += "nan";
                         return;
                       }
                       fmt::format_to(std::back_inserter(o), "{:.6g}", v.margin);
                     }});
}

// What defines the rows, hashed: the version, the command line without the flags that do not change
// them, the resolved parameter values (from --params files), the axes and the header.
std::uint64_t SweepFingerprint(const SweepSetup& s) {
  std::string d = fmt::format("hrimpact {}\n", kVersion);
  d += CommandLineWithout({"--output", "--part", "--threads", "--chunk"}, {"--quiet"});
  d += FormatParamFile(s.plan.base);
  for (const auto& x : s.plan.axes)
    d += fmt::format("{} {:a} {:a} {:a}\n", x.name, x.lo, x.hi, x.step);
  d += fmt::format("{} {} {} {:a} {:a} {}\n", s.plan.random, s.plan.seed,
                   ContactName(s.plan.contact), s.plan.t_end, s.plan.options.rtol, s.plan.size());
  d += SweepCsvHeader(s.plan, s.extra);
  return Fingerprint64(d);
}

void Setup(const SweepArgs& a, const MpiJob& job, SweepSetup& s) {
  s.plan = BuildPlan(a);
  AddMotionColumns(s);
  AddRegionColumns(a, s);
  if (a.threads < 0) throw InputError(fmt::format("--threads: must be >= 1 (got {})", a.threads));
  s.threads = a.threads;
  if (s.threads == 0 && job.size() > 1) {
    // The cores this rank may use, shared with the other ranks on its node.
    cpu_set_t cpus;
    const int usable = ::sched_getaffinity(0, sizeof cpus, &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
    s.threads = std::max(1, usable / std::max(1, job.local_size()));
  }
  if (s.threads == 0)
    s.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (a.chunk < 1 || a.chunk > 1'000'000)
    throw InputError(fmt::format("--chunk: must be in [1, 1000000] (got {})", a.chunk));
  s.chunk = a.chunk;
  const std::size_t total = s.plan.size();
  s.range = {0, total};
  s.fingerprint = SweepFingerprint(s);
  if (!a.part.empty()) {
    const auto [k, n] = ParsePartFlag(a.part);
    if (n > total)
      throw InputError(fmt::format("--part {}: more parts than the {} scenarios", a.part, total));
    s.range = PartRange(total, k, n);
    s.part = PartInfo{k, n, s.range.begin, s.range.end, total, PartFingerprint(s.fingerprint, n)};
  }
}

// Runs the rows on this process's threads or over the MPI job; rank 0 writes them.
// Returns the number of failed simulations (on rank 0).
std::uint64_t RunRows(const SweepSetup& s, const MpiJob& job, const SweepRunOptions& ro,
                      const std::function<void(std::string_view)>& write) {
  // One formatting for every driver, so the text does not depend on which one runs.
  auto format_rows = [&](std::span<const SweepRow> rows, std::string& text) {
    AppendSweepCsv(s.plan, rows, text, s.extra);
  };
  std::uint64_t failed = 0;
  if (job.size() == 1) {
    RunSweepFormatted(s.plan, ro, format_rows,
                      [&](std::span<const SweepRow> rows, std::string_view text) {
                        for (const auto& r : rows) failed += r.status != SimStatus::kOk;
                        write(text);
                      });
    return failed;
  }
  struct Scratch {
    SimData ws;
    std::vector<SweepRow> rows;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(s.threads));
  DistOptions dist;
  dist.threads = s.threads;
  dist.chunk = s.chunk;
  dist.progress = ro.progress;
  return DistributeSweep(
      job, s.range, dist,
      [&](IndexRange r, int t, ChunkText& chunk) {
        Scratch& sc = scratch[static_cast<std::size_t>(t)];
        sc.rows.clear();
        RunChunk(s.plan, r, sc.ws, sc.rows);
        format_rows(sc.rows, chunk.text);
        for (const auto& row : sc.rows) chunk.failed += row.status != SimStatus::kOk;
      },
      write);
}

void RunSweepCommand(const SweepArgs& a) {
  const MpiJob& job = MpiJob::Current();
  const auto s = std::make_unique<SweepSetup>();
  std::optional<OutputStream> out;
  std::exception_ptr error;
  try {
    Setup(a, job, *s);
    if (job.rank() == 0) out.emplace(a.output);
  } catch (...) {
    error = std::current_exception();
  }
  // Bad input on any rank: every rank exits with the first failing rank's message.
  job.AgreeOnSetup(error, s->fingerprint);

  const auto t0 = std::chrono::steady_clock::now();
  SweepRunOptions ro;
  ro.threads = s->threads;
  ro.chunk = s->chunk;
  ro.range = s->range;
  if (!a.quiet && job.rank() == 0) ro.progress = ProgressPrinter(t0, "sweep", "scenarios");
  std::uint64_t failed = 0;
  try {
    // A part's header and rows go through its checksum, which its end line states.
    PartChecksum sum;
    auto write = [&](std::string_view text) {
      if (s->part) sum.Add(text);
      out->Write(text);
    };
    if (out && s->part) out->Write(PartLine(*s->part));
    if (out) write(SweepCsvHeader(s->plan, s->extra));
    failed = RunRows(*s, job, ro, write);
    if (out && s->part) out->Write(PartEndLine(*s->part, sum.Value()));
    if (out) out->Commit();
  } catch (...) {
    if (job.size() == 1) throw;
    // Drop the partial output first: ending the job kills this process too.
    if (out) out->Discard();
    const auto [code, message] = ExitOf(std::current_exception());
    job.Abort(code, message);
  }
  if (job.rank() != 0) return;
  const std::size_t total = s->range.end - s->range.begin;
  if (!a.quiet) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string where =
        job.size() == 1 ? fmt::format("{} thread{}", s->threads, s->threads == 1 ? "" : "s")
                        : fmt::format("{} ranks x {} thread{}", job.size(), s->threads,
                                      s->threads == 1 ? "" : "s");
    std::fprintf(stderr, "sweep: %zu scenarios in %.2f s on %s (%.1f us each)\n", total, el,
                 where.c_str(), 1e6 * el / static_cast<double>(std::max<std::size_t>(1, total)));
  }
  if (failed > 0)
    std::fprintf(stderr,
                 "hrimpact: warning: %" PRIu64
                 " of %zu simulations failed (see the status column)\n",
                 failed, total);
}
}  // namespace

void RegisterSweep(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sweep",
      "Simulate a grid (or Monte Carlo samples) of scenarios/parameters, one CSV row each");
  auto a = std::make_shared<SweepArgs>();
  cmd->add_option("--model", a->model, "pmla | human")->required();
  AddMotionAxisFlags(cmd, a->depth, a->decel, a->motion);
  AddUrdfMassFlags(cmd, a->urdf_mass);
  cmd->add_option(
      "--set", a->sets,
      "sweep a parameter NAME=A:B:STEP (repeatable, cartesian grid), or fix NAME=VALUE");
  cmd->add_option("--params", a->params, "parameter file (TOML) for the values not swept");
  cmd->add_option("--contact", a->contact, "bilateral (default) | unilateral");
  cmd->add_option("--contact-law", a->contact_law,
                  "kelvin-voigt | hunt-crossley (default: the --params file's, else kelvin-voigt)");
  cmd->add_option("--threads", a->threads,
                  "worker threads (default: all cores; under MPI, the rank's share of its node)");
  cmd->add_option("--random", a->random,
                  "Monte Carlo: N samples, each input uniform in its range A:B (no step)");
  cmd->add_option("--seed", a->seed,
                  "seed of --random (default 1); sample i depends on (seed, i) only");
  cmd->add_option("--t-end", a->t_end,
                  "end time (500ms, 0.5s or 0.5 [s]); default: each row's settled window (the "
                  "robot's stop + 0.5 s), as simulate and assess");
  cmd->add_option("--rtol", a->rtol, "relative tolerance (default 1e-6)");
  AddMethodFlag(cmd, a->method);
  cmd->add_option("--output", a->output,
                  "CSV file (written atomically), or - for stdout (default)");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->add_option("--part", a->part,
                  "K/N: only the K-th of N parts (1 <= K <= N), with a part line for `merge`");
  cmd->add_option("--chunk", a->chunk,
                  "scenarios per work unit (default 256; see docs/cluster.md); the output "
                  "does not depend on it");
  AddIsoFlags(cmd, *a,
              "add iso_pass (1/0, nan: no verdict) and iso_margin [%] columns: ISO/TS 15066 body "
              "region (e.g. lower-arm; see `hrimpact iso regions`)",
              false);
  cmd->add_flag("--allow-other-region", a->allow_other_region,
                "judge a region other than lower-arm with the forearm models");
  cmd->callback([a] {
    WithFlags([&] {
      ApplyUrdfMass(a->urdf_mass, a->motion);
      RunSweepCommand(*a);
    });
  });
}

}  // namespace hrimpact::cli
