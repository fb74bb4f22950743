// Parameter files (TOML) and atomic file writes.
#include "hrimpact/params_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "hrimpact/error.hpp"
#include "hrimpact/units.hpp"

namespace hrimpact {
namespace {

std::string Where(std::string_view src, const toml::source_region& r) {
  return fmt::format("{}:{}:{}", src, r.begin.line, r.begin.column);
}

// A TOML number (integer or float) or a string with a unit suffix.
double NumberOf(const toml::node& n, std::string_view src, std::string_view key,
                const ParamInfo* info) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
  if (auto s = n.value_exact<std::string>()) {
    const std::string what = fmt::format("{}: {}", Where(src, n.source()), key);
    if (info && info->unit == "m") return ParseLength(*s, what);
    return ParseNumber(*s, what, info ? info->unit : "");
  }
  std::ostringstream type;
  type << n.type();
  throw InputError(fmt::format("{}: {} must be a number (got {})", Where(src, n.source()), key,
                               type.str()));
}

}  // namespace

ParamFile ParseParamText(std::string_view text, std::string_view src,
                         std::optional<ModelKind> expected) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: malformed TOML: {}", Where(src, e.source()),
                                 e.description()));
  }
  ModelKind kind = expected.value_or(ModelKind::kPmla);
  if (auto node = tbl.get("model")) {
    auto s = node->value_exact<std::string>();
    auto k = s ? ParseModelKind(*s) : std::nullopt;
    if (!k)
      throw InputError(fmt::format("{}: model must be \"pmla\" or \"human\"",
                                   Where(src, node->source())));
    if (expected && *k != *expected)
      throw InputError(fmt::format("{}: file is for model '{}' but '{}' was asked for",
                                   Where(src, node->source()), ModelName(*k),
                                   ModelName(*expected)));
    kind = *k;
  } else if (!expected) {
    throw InputError(fmt::format("{}:1:1: missing key 'model' (\"pmla\" or \"human\")", src));
  }
  ParamFile out{ModelParams(kind), {}};
  ModelParams& p = out.params;
  for (auto&& [key, node] : tbl) {
    const std::string_view k = key.str();
    if (k == "model") continue;
    if (k == "bounds" || k == "meta") {
      if (!node.is_table())
        throw InputError(fmt::format("{}: '{}' must be a table", Where(src, node.source()), k));
      if (k == "meta") continue;  // free-form provenance (fit statistics, generator, ...)
      for (auto&& [bk, bn] : *node.as_table()) {
        const int idx = p.IndexOf(bk.str());
        if (idx < 0)
          throw InputError(fmt::format("{}: unknown parameter '{}' in [bounds]",
                                       Where(src, bk.source()), bk.str()));
        const toml::array* arr = bn.as_array();
        if (!arr || arr->size() != 2)
          throw InputError(fmt::format("{}: bounds.{} must be [lower, upper]",
                                       Where(src, bn.source()), bk.str()));
        const auto& info = p.Info()[static_cast<std::size_t>(idx)];
        const double lo = NumberOf((*arr)[0], src, bk.str(), &info);
        const double hi = NumberOf((*arr)[1], src, bk.str(), &info);
        if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > lo))
          throw InputError(fmt::format("{}: bounds.{} = [{}, {}] must satisfy 0 < lower < upper",
                                       Where(src, bn.source()), bk.str(), lo, hi));
        out.bounds[std::string(bk.str())] = {lo, hi};
      }
      continue;
    }
    const int idx = p.IndexOf(k);
    if (idx < 0) {
      std::string known;
      for (const auto& i : p.Info()) known += (known.empty() ? "" : ", ") + std::string(i.name);
      throw InputError(fmt::format("{}: unknown {} parameter '{}' (expected one of {}, bounds)",
                                   Where(src, key.source()), ModelName(kind), k, known));
    }
    const auto& info = p.Info()[static_cast<std::size_t>(idx)];
    const double v = NumberOf(node, src, k, &info);
    p.Set(static_cast<std::size_t>(idx), v);
    ModelParams probe = ModelParams(kind);
    probe.Set(static_cast<std::size_t>(idx), v);
    if (std::string why = probe.Validate(); !why.empty())
      throw InputError(fmt::format("{}: {}", Where(src, node.source()), why));
  }
  if (std::string why = p.Validate(); !why.empty())
    throw InputError(fmt::format("{}: {}", src, why));
  return out;
}

ParamFile LoadParamFile(const std::string& path, std::optional<ModelKind> expected) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(fmt::format("{}: no such file", path));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a folder, not a parameter file", path));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > (1u << 20))
    throw InputError(fmt::format("{}: {} bytes is too large for a parameter file (max 1 MiB)",
                                 path, size));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}: is a binary file, not TOML", path));
  return ParseParamText(text, path, expected);
}

std::string FormatParamFile(const ModelParams& p, const ParamBounds& bounds,
                            std::string_view header) {
  std::string out;
  std::istringstream hs{std::string(header)};
  for (std::string line; std::getline(hs, line);) out += "# " + line + "\n";
  out += fmt::format("model = \"{}\"\n\n", ModelName(p.kind()));
  const auto info = p.Info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    const std::string val = fmt::format("{}", p.Get(i));  // shortest round-trip
    // Keep integers readable as floats for TOML ("5000.0").
    const bool needs_dot = val.find_first_of(".eE") == std::string::npos;
    out += fmt::format("{:<6}= {:<22} # [{}] {}{}\n", info[i].name, val + (needs_dot ? ".0" : ""),
                       info[i].unit, info[i].meaning, info[i].fitted ? " (fitted)" : "");
  }
  if (!bounds.empty()) {
    out += "\n[bounds]  # fit bounds [lower, upper]\n";
    for (const auto& [name, b] : bounds)
      out += fmt::format("{} = [{}, {}]\n", name, b.first, b.second);
  }
  return out;
}

void ApplySetting(ModelParams& p, std::string_view a, std::string_view flag) {
  const auto eq = a.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(fmt::format("{} '{}': expected NAME=VALUE", flag, a));
  const std::string_view name = a.substr(0, eq), value = a.substr(eq + 1);
  const int idx = p.IndexOf(name);
  if (idx < 0) {
    std::string known;
    for (const auto& i : p.Info()) known += (known.empty() ? "" : ", ") + std::string(i.name);
    throw InputError(fmt::format("{} '{}': unknown {} parameter '{}' (expected one of {})", flag,
                                 a, ModelName(p.kind()), name, known));
  }
  const auto& info = p.Info()[static_cast<std::size_t>(idx)];
  const std::string what = fmt::format("{} {}", flag, name);
  const double v = info.unit == "m" ? ParseLength(value, what) : ParseNumber(value, what, info.unit);
  ModelParams probe = p;
  probe.Set(static_cast<std::size_t>(idx), v);
  if (std::string why = probe.Validate(); !why.empty())
    throw InputError(fmt::format("{} '{}': {}", flag, a, why));
  p = probe;
}

void WriteFileAtomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: folder '{}' does not exist", path, dir.string()));
  const fs::path tmp = dir / fmt::format(".{}.tmp{}", target.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("{}: cannot write (permission?)", path));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(fmt::format("{}: write failed (disk full?)", path));
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot replace file: {}", path, ec.message()));
  }
}

}  // namespace hrimpact
