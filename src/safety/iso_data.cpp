// ISO/TS 15066 body-model data: the regions, their sites and the data-file parser (iso.hpp).
#include <fmt/format.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/message_text.hpp"
#include "util/toml_read.hpp"

#ifndef HRIMPACT_DATA_DIR
#define HRIMPACT_DATA_DIR "data"
#endif

namespace hrimpact {

std::string_view ContactTypeName(ContactType c) {
  return c == ContactType::kTransient ? "transient" : "quasi-static";
}

std::optional<ContactType> ParseContactType(std::string_view name) {
  if (name == "transient") return ContactType::kTransient;
  if (name == "quasi-static" || name == "quasistatic" || name == "qs")
    return ContactType::kQuasiStatic;
  return std::nullopt;
}

double BodyRegion::ForceLimit(ContactType c) const {
  if (c == ContactType::kQuasiStatic) return force_qs;
  RequireTransientAllowed();
  return transient_factor * force_qs;
}

double BodyRegion::PressureLimit(ContactType c, const SpecificArea& site) const {
  if (c == ContactType::kQuasiStatic) return site.pressure_qs;
  RequireTransientAllowed();
  return transient_factor * site.pressure_qs;
}

const SpecificArea& BodyRegion::Site(std::string_view want) const {
  if (sites.empty()) throw InputError(fmt::format("region '{}' has no specific areas", id));
  if (want.empty()) {
    const SpecificArea* best = &sites.front();
    for (const auto& s : sites)
      if (s.pressure_qs < best->pressure_qs) best = &s;
    return *best;
  }
  for (const auto& s : sites)
    if (s.id == want || s.name == want) return s;
  std::string known;
  for (const auto& s : sites) known += (known.empty() ? "" : ", ") + s.id;
  throw InputError(fmt::format(
      "site: unknown specific area '{}' of region '{}' (expected one of {})", want, id, known));
}

void BodyRegion::RequireTransientAllowed() const {
  if (!transient_allowed)
    throw InputError(
        fmt::format("region: transient contact with the {} ({}) is not permitted "
                    "({}, Table A.2): no transient limit exists; only quasi-static "
                    "contact can be judged",
                    name, id, edition));
}

const BodyRegion& IsoData::Region(std::string_view want) const {
  for (const auto& r : regions)
    if (r.id == want || r.name == want) return r;
  std::string known;
  for (const auto& r : regions) known += (known.empty() ? "" : ", ") + r.id;
  throw InputError(fmt::format("region: unknown body region '{}' (expected one of {}; data: {})",
                               want, known, source));
}

// ---------------------------------------------------------------------------------------
// Data file.
namespace {

using detail::ReadTomlKeys;
using detail::Where;

std::string TypeName(const toml::node& n) {
  std::ostringstream os;
  os << n.type();
  return os.str();
}

double PositiveNumber(const toml::node& n, std::string_view src, std::string_view key) {
  double v = 0;
  if (auto d = n.value_exact<double>())
    v = *d;
  else if (auto i = n.value_exact<int64_t>())
    v = static_cast<double>(*i);
  else
    throw InputError(
        fmt::format("{}: {} must be a number (got {})", Where(src, n.source()), key, TypeName(n)));
  if (!std::isfinite(v) || v <= 0)
    throw InputError(
        fmt::format("{}: {} must be a finite number > 0 (got {})", Where(src, n.source()), key, v));
  // Annex A figures are O(1)–O(1e3) in their units (N, N/cm^2, N/mm, kg, factor).
  if (v > 1e6)
    throw InputError(fmt::format("{}: {} = {:g} is implausibly large (at most 1e6)",
                                 Where(src, n.source()), key, v));
  return v;
}

std::string String(const toml::node& n, std::string_view src, std::string_view key) {
  auto s = n.value_exact<std::string>();
  if (!s)
    throw InputError(
        fmt::format("{}: {} must be a string (got {})", Where(src, n.source()), key, TypeName(n)));
  if (s->empty())
    throw InputError(fmt::format("{}: {} must not be empty", Where(src, n.source()), key));
  return *s;
}

const toml::table& Table(const toml::node& n, std::string_view src, std::string_view key) {
  const toml::table* t = n.as_table();
  if (!t)
    throw InputError(
        fmt::format("{}: {} must be a table (got {})", Where(src, n.source()), key, TypeName(n)));
  return *t;
}

// The key `name` of a table as a string, or a number > 0 times `scale` (to SI).
detail::TomlKey StringKey(std::string_view name, std::string_view src, std::string& to) {
  return {name, [name, src, &to](const toml::node& n) { to = String(n, src, name); }};
}
detail::TomlKey NumberKey(std::string_view name, std::string_view src, double& to,
                          double scale = 1) {
  return {name, [name, src, &to, scale](const toml::node& n) {
            to = scale * PositiveNumber(n, src, name);
          }};
}

void Require(const toml::table& t, std::string_view src, std::string_view what,
             std::initializer_list<std::string_view> keys) {
  for (auto k : keys)
    if (!t.contains(k))
      throw InputError(fmt::format("{}: {} is missing key '{}'", Where(src, t.source()), what, k));
}

SpecificArea ParseSite(const toml::table& t, std::string_view src, std::string_view region) {
  const std::string what = fmt::format("region.{}.site", region);
  SpecificArea s;
  auto number = [&](const toml::node& node) {
    auto i = node.value_exact<int64_t>();
    if (!i || *i <= 0)
      throw InputError(fmt::format("{}: number must be a positive integer (Figure A.2 no.)",
                                   Where(src, node.source())));
    s.number = static_cast<int>(*i);
  };
  ReadTomlKeys(t, src,
               {{"id", [&](const toml::node& n) { s.id = String(n, src, "site id"); }},
                {"name", [&](const toml::node& n) { s.name = String(n, src, "site name"); }},
                {"number", number},
                NumberKey("pressure_qs", src, s.pressure_qs)},
               {.in = fmt::format(" in [[{}]]", what)});
  Require(t, src, fmt::format("[[{}]]", what), {"id", "pressure_qs"});
  if (s.name.empty()) s.name = s.id;
  return s;
}

BodyRegion ParseRegion(const toml::table& t, std::string_view src, std::string_view id,
                       double factor, const std::string& standard) {
  BodyRegion r;
  r.id = std::string(id);
  r.transient_factor = factor;
  r.edition = standard;
  auto transient = [&](const toml::node& node) {
    auto b = node.value_exact<bool>();
    if (!b)
      throw InputError(fmt::format("{}: transient must be true or false (got {})",
                                   Where(src, node.source()), TypeName(node)));
    r.transient_allowed = *b;
  };
  auto site = [&](const toml::node& node) {
    const toml::array* arr = node.as_array();
    if (!arr || !arr->is_array_of_tables() || arr->empty())
      throw InputError(
          fmt::format("{}: region.{}.site must be an array of tables "
                      "([[region.{}.site]])",
                      Where(src, node.source()), id, id));
    for (auto&& e : *arr) {
      SpecificArea s = ParseSite(*e.as_table(), src, id);
      for (const auto& o : r.sites)
        if (o.id == s.id)
          throw InputError(fmt::format("{}: duplicate site id '{}' in region '{}'",
                                       Where(src, e.source()), s.id, id));
      r.sites.push_back(std::move(s));
    }
  };
  ReadTomlKeys(t, src,
               {StringKey("name", src, r.name),
                StringKey("edition", src, r.edition),
                NumberKey("force_qs", src, r.force_qs),
                NumberKey("stiffness", src, r.stiffness, 1e3),
                NumberKey("mass", src, r.mass),
                {"transient", transient},
                {"site", site}},
               {.in = fmt::format(" in [region.{}]", id)});
  Require(t, src, fmt::format("[region.{}]", id), {"force_qs", "stiffness", "mass", "site"});
  if (r.name.empty()) r.name = r.id;
  return r;
}

}  // namespace

IsoData ParseIsoText(std::string_view text, std::string_view src) {
  const toml::table tbl = detail::ParseTomlText(text, src);
  IsoData d;
  d.source = std::string(src);
  double factor = 2.0;
  const toml::table* regions = nullptr;
  auto sources = [&](const toml::node& node) {
    const toml::array* arr = node.as_array();
    if (!arr || arr->empty())
      throw InputError(fmt::format("{}: sources must be a non-empty array of strings",
                                   Where(src, node.source())));
    for (auto&& e : *arr) d.sources.push_back(String(e, src, "sources entry"));
  };
  auto transient_factor = [&](const toml::node& node) {
    factor = PositiveNumber(node, src, "transient_factor");
    if (factor < 1)
      throw InputError(fmt::format("{}: transient_factor must be >= 1 (got {})",
                                   Where(src, node.source()), factor));
  };
  ReadTomlKeys(tbl, src,
               {StringKey("standard", src, d.standard),
                StringKey("also_in", src, d.also_in),
                StringKey("tables", src, d.tables),
                {"sources", sources},
                {"transient_factor", transient_factor},
                {"region", [&](const toml::node& n) { regions = &Table(n, src, "region"); }}});
  if (d.standard.empty())
    throw InputError(
        fmt::format("{}:1:1: missing key 'standard' (cite the standard's version)", src));
  if (!regions || regions->empty())
    throw InputError(fmt::format("{}:1:1: no body regions ([region.<id>] tables)", src));
  for (auto&& [key, node] : *regions)
    d.regions.push_back(ParseRegion(Table(node, src, fmt::format("region.{}", key.str())), src,
                                    key.str(), factor, d.standard));
  return d;
}

IsoData LoadIsoData(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(fmt::format("{}: no such file (ISO/TS 15066 body-model data, see --iso-data)",
                                 detail::ShownInMessage(path, 200, true)));
  const std::string text = ReadFileBounded(path, kMaxSmallFileBytes, "an ISO/TS 15066 data file");
  if (text.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}: is a binary file, not TOML", path));
  return ParseIsoText(text, path);
}

std::string DefaultIsoDataPath() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("HRIMPACT_DATA_DIR"); env && *env)
    return (fs::path(env) / "iso15066.toml").string();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "hrimpact" / "iso15066.toml";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  return (fs::path(HRIMPACT_DATA_DIR) / "iso15066.toml").string();
}

}  // namespace hrimpact
