// Campaign loading: TOML description, channel mapping, onset detection, alignment, filter.
#include "hrimpact/data/campaign.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>

#include "hrimpact/core/units.hpp"
#include "hrimpact/data/csv.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/message_text.hpp"
#include "util/toml_read.hpp"

namespace hrimpact {
namespace {

constexpr std::array<std::string_view, kNumChannels> kChannelNames{"force", "omega", "vel", "disp"};
constexpr std::array<std::string_view, kNumChannels> kChannelUnits{"N", "rad/s", "m/s", "m"};

using detail::ReadTomlKeys;
using detail::TomlKey;
using detail::Where;

double TomlNumber(const toml::node& n, std::string_view src, std::string_view key,
                  std::string_view unit) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
  if (auto s = n.value_exact<std::string>()) {
    const std::string what = fmt::format("{}: {}", Where(src, n.source()), key);
    if (unit == "m") return ParseLength(*s, what);
    return ParseNumber(*s, what, unit);
  }
  throw InputError(fmt::format("{}: {} must be a number", Where(src, n.source()), key));
}

std::string TomlString(const toml::node& n, std::string_view src, std::string_view key) {
  if (auto s = n.value_exact<std::string>()) return *s;
  throw InputError(fmt::format("{}: {} must be a string", Where(src, n.source()), key));
}

// A column mapping: the CSV column and the factor (scale * sign) to SI.
struct Source {
  std::string column;
  double factor = 1.0;
  bool explicit_map = false;
};
using ChannelMapping = std::map<std::string, Source, std::less<>>;  // "t", "force", ...

// One channel's mapping: a column name or { column = ..., scale = ..., sign = ... }.
Source ReadSource(const toml::node& val, std::string_view src, std::string_view k) {
  Source s;
  s.explicit_map = true;
  if (val.is_string()) {
    s.column = *val.value<std::string>();
  } else if (const toml::table* m = val.as_table()) {
    double scale = 1, sign = 1;
    s.column = std::string(k);
    auto read_scale = [&](const toml::node& n) {
      scale = TomlNumber(n, src, "scale", "");
      if (!(std::isfinite(scale) && scale != 0))
        throw InputError(
            fmt::format("{}: scale must be finite and nonzero", Where(src, n.source())));
    };
    auto read_sign = [&](const toml::node& n) {
      sign = TomlNumber(n, src, "sign", "");
      if (sign != 1 && sign != -1)
        throw InputError(fmt::format("{}: sign must be 1 or -1", Where(src, n.source())));
    };
    ReadTomlKeys(*m, src,
                 {{"column", [&](const toml::node& n) { s.column = TomlString(n, src, "column"); }},
                  {"scale", read_scale},
                  {"sign", read_sign}},
                 {.in = fmt::format(" in channel '{}'", k)});
    s.factor = scale * sign;
  } else {
    throw InputError(
        fmt::format("{}: channel '{}' must be a column name or "
                    "{{ column = ..., scale = ..., sign = ... }}",
                    Where(src, val.source()), k));
  }
  if (s.column.empty())
    throw InputError(
        fmt::format("{}: channel '{}': empty column name", Where(src, val.source()), k));
  return s;
}

void ReadMapping(const toml::node& node, std::string_view src, ChannelMapping& map) {
  const toml::table* tbl = node.as_table();
  if (!tbl)
    throw InputError(fmt::format("{}: channels must be a table", Where(src, node.source())));
  std::array<TomlKey, kNumChannels + 1> keys;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string_view k = i == 0 ? "t" : kChannelNames[i - 1];
    keys[i] = {
        k, [&map, src, k](const toml::node& n) { map[std::string(k)] = ReadSource(n, src, k); }};
  }
  ReadTomlKeys(*tbl, src, keys, {.noun = "channel"});
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

// Plausible measured impact forces [N] and sample rates [Hz]: outside them a channel's
// scale or sign is most likely wrong (kN read as N, N scaled as kN, ms read as s).
constexpr double kMinPeakForce = 1.0, kMaxPeakForce = 5000.0, kMinSampleRate = 200.0;

// DetectOnset with the plausibility checks of the force channel: a force swinging
// negative (a sign error) and a peak outside [1 N, 5 kN] are warnings, and a failed
// onset detection on a negative force says so.
Onset DetectOnsetChecked(const std::vector<double>& f, const std::string& where, double threshold,
                         std::vector<std::string>& warnings) {
  const auto [lo_it, hi_it] = std::minmax_element(f.begin(), f.end());
  const double start = Median(std::vector<double>(
      f.begin(), f.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(1, f.size() / 10))));
  const bool negative = start - *lo_it > *hi_it - start;
  const std::string sign_hint = fmt::format(
      "force peaks at {:.4g} N, below its start {:.4g} N: a sign error in the channel mapping? "
      "(force pressing on the arm is positive; check the force channel's scale or sign)",
      *lo_it, start);
  Onset on;
  try {
    on = DetectOnset(f, where, threshold);
  } catch (const InputError& e) {
    if (!negative) throw;
    throw InputError(fmt::format("{}; {}", e.what(), sign_hint));
  }
  const double peak = *hi_it - on.baseline;
  if (negative)
    warnings.push_back(fmt::format("{}: {}", where, sign_hint));
  else if (peak < kMinPeakForce || peak > kMaxPeakForce)
    warnings.push_back(fmt::format(
        "{}: peak force {:.4g} N is {} {:g} N: implausible for an arm impact ({}? check the "
        "force channel's scale)",
        where, peak, peak < kMinPeakForce ? "below" : "above",
        peak < kMinPeakForce ? kMinPeakForce : kMaxPeakForce,
        peak < kMinPeakForce ? "a force in kN read as N" : "a force in N scaled as kN"));
  return on;
}

}  // namespace

std::string_view ChannelName(Channel c) { return kChannelNames[static_cast<int>(c)]; }
std::string_view ChannelUnit(Channel c) { return kChannelUnits[static_cast<int>(c)]; }

const Experiment* Campaign::Find(std::string_view name) const {
  for (const auto& e : experiments)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::size_t> Campaign::Select(const std::vector<std::string>& names,
                                          std::string_view flag) const {
  std::vector<std::size_t> out;
  for (const auto& n : names) {
    std::size_t i = 0;
    while (i < experiments.size() && experiments[i].name != n) ++i;
    if (i == experiments.size()) {
      std::string known;
      for (const auto& e : experiments) known += (known.empty() ? "" : ", ") + e.name;
      throw InputError(
          fmt::format("{}: no experiment '{}' in {} (experiments: {})", flag, n, dir, known));
    }
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  return out;
}

Onset DetectOnset(std::span<const double> f, std::string_view where, double threshold) {
  const std::size_t n = f.size();
  if (n < 3) throw InputError(fmt::format("{}: no onset found (only {} samples)", where, n));
  const auto ipk = static_cast<std::size_t>(std::max_element(f.begin(), f.end()) - f.begin());
  const double peak = f[ipk];
  // Baseline: the first three quarters of the samples before the force first reaches a
  // tenth of its rise (median and MAD below are robust to a few contact samples in it).
  const double lo = *std::min_element(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(ipk + 1));
  std::size_t rough = 0;
  while (rough < ipk && f[rough] < lo + 0.1 * (peak - lo)) ++rough;
  const std::size_t nb = std::max<std::size_t>(1, rough * 3 / 4);
  std::vector<double> base_v(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nb));
  Onset o;
  o.baseline = Median(base_v);
  for (double& v : base_v) v = std::abs(v - o.baseline);
  o.noise = 1.4826 * Median(base_v);
  const double rise = peak - o.baseline;
  if (!(rise > 0) || !(rise > 5 * o.noise))
    throw InputError(
        fmt::format("{}: no onset found (the force never rises clearly above its "
                    "baseline {:.4g} N; noise {:.3g} N)",
                    where, o.baseline, o.noise));
  o.threshold = o.baseline + (threshold > 0 ? threshold : std::max(5 * o.noise, 0.05 * rise));
  std::size_t ic = 0;
  while (ic < n && !(f[ic] > o.threshold)) ++ic;
  if (ic == n)
    throw InputError(
        fmt::format("{}: no onset found (force never exceeds {:.4g} N)", where, o.threshold));
  if (ic == 0)
    throw InputError(
        fmt::format("{}: no onset found (force is above the threshold {:.4g} N from "
                    "the first sample: no pre-contact baseline)",
                    where, o.threshold));
  // Back to the sample before the rise: the last one within the noise of the baseline.
  std::size_t j = ic - 1;
  const double quiet = o.baseline + std::max(3 * o.noise, 1e-12 * std::abs(rise));
  while (j > 0 && f[j] > quiet) --j;
  o.index = j;
  return o;
}

std::vector<double> LowPassZeroPhase(std::span<const double> x, double fs, double fc) {
  const std::size_t n = x.size();
  if (n == 0) return {};
  // 2nd-order Butterworth by the bilinear transform with prewarping.
  const double k = std::tan(std::numbers::pi * fc / fs);
  const double q = std::numbers::sqrt2;
  const double norm = 1.0 / (1.0 + q * k + k * k);
  const double b0 = k * k * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (k * k - 1) * norm, a2 = (1 - q * k + k * k) * norm;
  // Odd reflection padding at both ends.
  const std::size_t pad =
      std::min<std::size_t>(n - 1, static_cast<std::size_t>(std::ceil(3 * fs / fc)) + 6);
  std::vector<double> y;
  y.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) y.push_back(2 * x[0] - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2 * x[n - 1] - x[n - 1 - i]);
  auto pass = [&](std::vector<double>& v) {
    const double x0 = v.front();
    double z2 = (b2 - a2) * x0, z1 = (b1 + b2 - a1 - a2) * x0;
    for (double& s : v) {
      const double in = s;
      const double out = b0 * in + z1;
      z1 = b1 * in - a1 * out + z2;
      z2 = b2 * in - a2 * out;
      s = out;
    }
  };
  pass(y);
  std::reverse(y.begin(), y.end());
  pass(y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(pad),
                             y.begin() + static_cast<std::ptrdiff_t>(pad + n));
}

namespace {

toml::table ParseCampaignToml(const std::string& dir, std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: not a campaign folder (no such folder)", dir));
  path = (fs::path(dir) / "campaign.toml").string();
  if (!fs::exists(path, ec))
    throw InputError(fmt::format("{}: no such file (a campaign folder holds campaign.toml)", path));
  const std::string text = ReadFileBounded(path, kMaxSmallFileBytes, "a campaign.toml");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(fmt::format("{}:1:1: empty file", path));
  return detail::ParseTomlText(text, path);
}

// The top level of campaign.toml: the model, the flags, the common [channels]; returns
// the [[experiment]] array (never empty).
const toml::array& ReadCampaignTop(const toml::table& tbl, const std::string& path, Campaign& c,
                                   ChannelMapping& common) {
  const toml::node* mnode = tbl.get("model");
  if (!mnode)
    throw InputError(fmt::format("{}:1:1: missing key 'model' (\"pmla\" or \"human\")", path));
  {
    auto s = mnode->value_exact<std::string>();
    auto k = s ? ParseModelKind(*s) : std::nullopt;
    if (!k)
      throw InputError(
          fmt::format("{}: model must be \"pmla\" or \"human\"", Where(path, mnode->source())));
    c.model = *k;
  }
  const toml::array* exps = nullptr;
  const toml::node* exps_node = nullptr;
  auto meta = [&](const toml::node& node) {  // free-form provenance (generator settings, ...)
    if (!node.is_table())
      throw InputError(fmt::format("{}: meta must be a table", Where(path, node.source())));
  };
  auto synthetic = [&](const toml::node& node) {
    auto b = node.value_exact<bool>();
    c.synthetic = b ? *b : true;  // a table or a note: generator information
  };
  auto experiment = [&](const toml::node& node) {
    exps = node.as_array();
    exps_node = &node;
    if (!exps)
      throw InputError(fmt::format("{}: experiment must be an array of tables ([[experiment]])",
                                   Where(path, node.source())));
  };
  ReadTomlKeys(
      tbl, path,
      {{"model", nullptr},
       {"synthetic", synthetic},
       {"synthetic_note", nullptr, ""},
       {"description", nullptr},
       {"channels", [&](const toml::node& n) { ReadMapping(n, path, common); }, "[channels]"},
       {"meta", meta, "[meta]"},
       {"experiment", experiment, "[[experiment]]"}},
      {.table_noun = "table", .hint = "; free-form data go in [meta]"});
  if (!exps || exps->empty())
    throw InputError(fmt::format("{}: no [[experiment]] entries",
                                 exps_node ? Where(path, exps_node->source()) : path + ":1:1"));
  return *exps;
}

// A robot figure of an experiment: a number > 0 and at most `max` (`max_suffix` follows
// the maximum in the message).
double RobotNumber(const toml::node& node, const std::string& path, std::string_view key,
                   std::string_view unit, double max, std::string_view max_suffix) {
  const double v = TomlNumber(node, path, key, unit);
  if (!(v > 0 && std::isfinite(v)))
    throw InputError(fmt::format("{}: {} must be > 0", Where(path, node.source()), key));
  if (v > max)
    throw InputError(fmt::format("{}: {} {:g} {} is implausible (at most {:g}{})",
                                 Where(path, node.source()), key, v, unit, max, max_suffix));
  return v;
}

// One [[experiment]] table's keys into `e` and its channel mapping `map`.
void ReadExperimentKeys(const toml::table& et, const std::string& path, const std::string& here,
                        const Campaign& c, Experiment& e, ChannelMapping& map) {
  namespace fs = std::filesystem;
  bool have_depth = false, have_decel = false;
  auto text = [&](std::string_view key, std::string& to) -> TomlKey {
    return {key, [&to, &path, key](const toml::node& n) { to = TomlString(n, path, key); }};
  };
  // A note on the experiment: one value (a table or an array belongs in meta).
  auto note = [&](std::string_view key) -> TomlKey {
    return {key, [&path, key](const toml::node& n) {
              if (n.is_table() || n.is_array())
                throw InputError(fmt::format(
                    "{}: {} must be a single value (free-form data go in meta = {{ ... }})",
                    Where(path, n.source()), key));
            }};
  };
  ReadTomlKeys(et, path,
               {text("name", e.name),
                text("file", e.file),
                {"depth",
                 [&](const toml::node& n) {
                   e.robot.depth = RobotNumber(n, path, "depth", "m", kMaxStopDepth, " m");
                   have_depth = true;
                 }},
                {"decel",
                 [&](const toml::node& n) {
                   e.robot.decel = RobotNumber(n, path, "decel", "m/s^2", kMaxDeceleration, "");
                   have_decel = true;
                 }},
                text("subject", e.subject),
                {"channels", [&](const toml::node& n) { ReadMapping(n, path, map); }},
                note("note"),
                note("comment"),
                note("description"),
                note("date"),
                note("operator"),
                note("trial"),
                {"meta", nullptr, ""}},
               {.noun = "experiment key", .hint = "; free-form data go in meta = { ... }"});
  if (e.name.empty()) throw InputError(fmt::format("{}: experiment without a name", here));
  if (c.Find(e.name))
    throw InputError(fmt::format("{}: duplicate experiment name '{}'", here, e.name));
  if (e.file.empty()) e.file = e.name + ".csv";
  // Measurements live in the campaign folder: no absolute path, no '..' (a campaign
  // from elsewhere cannot make the tool read files outside it).
  {
    const fs::path f(e.file);
    const bool up = std::any_of(f.begin(), f.end(), [](const fs::path& p) { return p == ".."; });
    if (f.is_absolute() || up)
      throw InputError(
          fmt::format("{}: experiment '{}': file '{}' must be a path inside the "
                      "campaign folder (no absolute path, no '..')",
                      here, e.name, detail::ShownInMessage(e.file, 60, true)));
  }
  if (!have_depth) throw InputError(fmt::format("{}: experiment '{}' has no depth", here, e.name));
  if (!have_decel) throw InputError(fmt::format("{}: experiment '{}' has no decel", here, e.name));
}

// A channel's source: its mapping, or the column of the channel's own name.
Source SourceOf(const ChannelMapping& map, std::string_view ch) {
  auto it = map.find(ch);
  return it != map.end() ? it->second : Source{std::string(ch), 1.0, false};
}

// The experiment's CSV: time and channels in SI; returns the raw (unshifted) time.
std::vector<double> ReadExperimentChannels(const CsvTable& tab, const std::string& csv_path,
                                           const ChannelMapping& map, Experiment& e) {
  auto source_of = [&](std::string_view ch) { return SourceOf(map, ch); };
  // Time.
  const Source ts = source_of("t");
  const std::vector<double>& traw = tab.Column(ts.column);
  const int tcol = tab.Find(ts.column);
  std::vector<double> t(traw.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = traw[i] * ts.factor;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) {
      const auto pl = tab.CellPlace(i, static_cast<std::size_t>(tcol));
      throw InputError(fmt::format("{}:{}:{}: time not strictly increasing ({} after {})", csv_path,
                                   pl.line, pl.column, traw[i], traw[i - 1]));
    }
  // Channels.
  for (int ci = 0; ci < kNumChannels; ++ci) {
    const auto ch = static_cast<Channel>(ci);
    const Source s = source_of(ChannelName(ch));
    if (!s.explicit_map && tab.Find(s.column) < 0) {
      if (ch == Channel::kForce) tab.Column("force");  // throws: missing column
      continue;
    }
    const std::vector<double>& raw = tab.Column(s.column);
    auto& v = e.q[ci];
    v.resize(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) v[i] = raw[i] * s.factor;
  }
  if (t.size() < 3)
    throw InputError(fmt::format("{}:{}:1: too few samples ({}; at least 3)", csv_path,
                                 tab.row_line.back() + 1, t.size()));
  return t;
}

// The measurements: channels, onset, alignment on the onset, optional filter and baseline.
void LoadExperimentData(const std::string& dir, const ChannelMapping& map,
                        const CampaignOptions& opt, Campaign& c, Experiment& e) {
  namespace fs = std::filesystem;
  const std::string csv_path = (fs::path(dir) / e.file).string();
  const CsvTable tab = LoadCsv(csv_path);
  const std::vector<double> t = ReadExperimentChannels(tab, csv_path, map, e);
  {
    std::vector<double> d(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
    e.dt = Median(d);
  }
  // The human model has no single gyroscope channel: it compares vel [m/s].
  if (c.model == ModelKind::kHuman) e.q[static_cast<int>(Channel::kOmega)].clear();
  // Onset on the raw force, then alignment.
  const int fcol = tab.Find(SourceOf(map, "force").column);
  const auto fplace = tab.header_place[static_cast<std::size_t>(fcol)];
  const std::string fwhere = fmt::format("{}:{}:{}", csv_path, fplace.line, fplace.column);
  const Onset on =
      DetectOnsetChecked(e.Get(Channel::kForce), fwhere, opt.onset_threshold, c.warnings);
  if (const double fs = 1.0 / e.dt; fs < kMinSampleRate)
    c.warnings.push_back(fmt::format(
        "{}: sample rate {:.4g} Hz is below {:g} Hz: an impact's force peak (a few ms) is not "
        "resolved (time in ms read as s? check the t channel's scale)",
        csv_path, fs, kMinSampleRate));
  e.onset = on.index;
  e.clock_onset = t[on.index];
  e.t.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) e.t[i] = t[i] - e.clock_onset;
  e.t[on.index] = 0.0;
  if (opt.filter_hz > 0) {
    const double fs = 1.0 / e.dt;
    if (!(opt.filter_hz < 0.5 * fs))
      throw InputError(
          fmt::format("filter_hz: {} Hz must be below half the sample rate of {} "
                      "({:.6g} Hz)",
                      opt.filter_hz, csv_path, 0.5 * fs));
    for (auto& v : e.q)
      if (!v.empty()) v = LowPassZeroPhase(v, fs, opt.filter_hz);
  }
  if (opt.zero_baseline && e.onset > 0) {
    for (auto& v : e.q) {
      if (v.empty()) continue;
      double m = 0;
      for (std::size_t i = 0; i < e.onset; ++i) m += v[i];
      m /= static_cast<double>(e.onset);
      for (double& x : v) x -= m;
    }
  }
}

}  // namespace

Campaign LoadCampaign(const std::string& dir, const CampaignOptions& opt) {
  std::string path;
  const toml::table tbl = ParseCampaignToml(dir, path);
  Campaign c;
  c.dir = dir;
  ChannelMapping common;
  const toml::array& exps = ReadCampaignTop(tbl, path, c, common);
  for (auto&& enode : exps) {
    const toml::table* et = enode.as_table();
    const std::string here = Where(path, enode.source());
    if (!et) throw InputError(fmt::format("{}: each experiment must be a table", here));
    Experiment e;
    ChannelMapping map = common;
    ReadExperimentKeys(*et, path, here, c, e, map);
    LoadExperimentData(dir, map, opt, c, e);
    c.experiments.push_back(std::move(e));
  }
  return c;
}

}  // namespace hrimpact
