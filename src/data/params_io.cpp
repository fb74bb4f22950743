// Parameter files (TOML) and atomic file writes.
#include "hrimpact/data/params_io.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"
#include "util/message_text.hpp"
#include "util/toml_read.hpp"

namespace hrimpact {
namespace {

constexpr std::size_t kMaxParamFileBytes = 1u << 20;  // 1 MiB: a parameter file is < 2 KiB

// Text as it may appear in a one-line message (UTF-8 passes: the text was validated).
std::string Shown(std::string_view s, std::size_t limit = 60) {
  return detail::ShownInMessage(s, limit, /*keep_utf8=*/true);
}

// A message is one line, whatever toml++ or the file's keys put in it.
std::string OneLine(std::string_view s) { return Shown(s, 400); }

using detail::Where;

// "m\0o\0d\0" (or "\0m\0o\0d"): ASCII text in UTF-16 without a byte order mark.
bool LooksUtf16(std::string_view text) {
  const std::size_t n = std::min<std::size_t>(text.size(), 64) & ~std::size_t{1};
  if (n < 4) return false;
  for (std::size_t zero = 0; zero < 2; ++zero) {
    bool all = true;
    for (std::size_t i = 0; i < n && all; i += 2) {
      const unsigned char z = static_cast<unsigned char>(text[i + zero]);
      const unsigned char c = static_cast<unsigned char>(text[i + 1 - zero]);
      all = z == 0 && (c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7f));
    }
    if (all) return true;
  }
  return false;
}

// Encoding checks before TOML parsing, with the position of the first offending byte:
// UTF-16/32 (by BOM or NUL bytes), binary content, invalid UTF-8.
void CheckEncoding(std::string_view text, std::string_view src) {
  auto starts = [&](std::string_view bom) { return text.substr(0, bom.size()) == bom; };
  if (starts(std::string_view("\xFF\xFE\0\0", 4)) || starts(std::string_view("\0\0\xFE\xFF", 4)))
    throw InputError(
        fmt::format("{}:1:1: file is UTF-32 encoded (expected UTF-8 TOML; convert "
                    "with iconv -f UTF-32 -t UTF-8)",
                    src));
  if (starts("\xFF\xFE") || starts("\xFE\xFF"))
    throw InputError(
        fmt::format("{}:1:1: file is UTF-16 encoded (expected UTF-8 TOML; convert "
                    "with iconv -f UTF-16 -t UTF-8)",
                    src));
  int line = 1, col = 1;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0) {
      const bool utf16 = LooksUtf16(text);
      throw InputError(fmt::format(
          "{}:{}:{}: NUL byte: {} (expected UTF-8 TOML text)", src, line, col,
          utf16 ? "the file looks UTF-16 encoded" : "this is a binary file, not a parameter file"));
    }
    std::size_t len = 1;
    if (c >= 0x80) {
      if (c >= 0xC2 && c <= 0xDF)
        len = 2;
      else if (c >= 0xE0 && c <= 0xEF)
        len = 3;
      else if (c >= 0xF0 && c <= 0xF4)
        len = 4;
      else
        len = 0;
      bool ok = len != 0 && i + len <= text.size();
      for (std::size_t k = 1; ok && k < len; ++k)
        ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
      if (ok && len == 3) {
        const unsigned char c1 = static_cast<unsigned char>(text[i + 1]);
        ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);  // overlong, surrogate
      }
      if (ok && len == 4) {
        const unsigned char c1 = static_cast<unsigned char>(text[i + 1]);
        ok = !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);
      }
      if (!ok)
        throw InputError(
            fmt::format("{}:{}:{}: invalid UTF-8 byte 0x{:02X} (expected UTF-8 "
                        "TOML text; convert e.g. with iconv -f LATIN1 -t UTF-8)",
                        src, line, col, c));
    }
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
}

// toml++'s description, reworded where it is cryptic.
std::string TomlReason(std::string_view d) {
  // "cannot redefine existing integer 'Kr'" (a duplicate key or table).
  if (auto p = d.find("cannot redefine existing"); p != std::string_view::npos) {
    const auto q1 = d.find('\'', p), q2 = q1 == std::string_view::npos ? q1 : d.find('\'', q1 + 1);
    if (q2 != std::string_view::npos)
      return fmt::format("duplicate key '{}' (each key may be given once)",
                         OneLine(d.substr(q1 + 1, q2 - q1 - 1)));
    return "duplicate key (each key may be given once)";
  }
  if (d.find("end-of-file") != std::string_view::npos)
    return fmt::format("malformed TOML: {} (is the file truncated?)", OneLine(d));
  return fmt::format("malformed TOML: {}", OneLine(d));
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
  throw InputError(fmt::format("{}: {} must be a number{} (got {})", Where(src, n.source()), key,
                               info ? fmt::format(" in {}", info->unit) : "", type.str()));
}

}  // namespace

ParamFile ParseParamText(std::string_view text, std::string_view src,
                         std::optional<ModelKind> expected) {
  if (text.size() > kMaxParamFileBytes)
    throw InputError(fmt::format("{}: {} bytes is too large for a parameter file (max 1 MiB)", src,
                                 text.size()));
  CheckEncoding(text, src);
  toml::table tbl;
  try {
    tbl = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: {}", Where(src, e.source()), TomlReason(e.description())));
  }
  if (tbl.empty())
    throw InputError(fmt::format(
        "{}:1:1: empty parameter file (expected model = \"pmla\" or \"human\" and parameter "
        "values; `hrimpact params --model pmla` prints a complete one)",
        src));
  ModelKind kind = expected.value_or(ModelKind::kPmla);
  if (auto node = tbl.get("model")) {
    auto s = node->value_exact<std::string>();
    auto k = s ? ParseModelKind(*s) : std::nullopt;
    if (!k)
      throw InputError(fmt::format("{}: model must be \"pmla\" or \"human\"{}",
                                   Where(src, node->source()),
                                   s ? fmt::format(" (got \"{}\")", Shown(*s)) : ""));
    if (expected && *k != *expected)
      throw InputError(fmt::format("{}: file is for model '{}' but '{}' was asked for",
                                   Where(src, node->source()), ModelName(*k),
                                   ModelName(*expected)));
    kind = *k;
  } else if (!expected) {
    throw InputError(fmt::format("{}:1:1: missing key 'model' (\"pmla\" or \"human\")", src));
  }
  ContactLaw law = ContactLaw::kKelvinVoigt;
  if (auto node = tbl.get("contact_law")) {
    auto s = node->value_exact<std::string>();
    auto l = s ? ParseContactLaw(*s) : std::nullopt;
    if (!l)
      throw InputError(fmt::format(
          "{}: contact_law must be \"kelvin-voigt\" or \"hunt-crossley\"{}",
          Where(src, node->source()), s ? fmt::format(" (got \"{}\")", Shown(*s)) : ""));
    law = *l;
  }
  ParamFile out{ModelParams(kind, law), {}};
  ModelParams& p = out.params;
  auto known = [&] {
    std::string names;
    for (const auto& i : p.Info()) names += (names.empty() ? "" : ", ") + std::string(i.name);
    return names;
  };
  for (auto&& [key, node] : tbl) {
    const std::string_view k = key.str();
    if (k == "model" || k == "contact_law") continue;
    if (k == "bounds" || k == "meta") {
      if (!node.is_table())
        throw InputError(fmt::format("{}: '{}' must be a table", Where(src, node.source()), k));
      if (k == "meta") continue;  // free-form provenance (fit statistics, generator, ...)
      for (auto&& [bk, bn] : *node.as_table()) {
        const int idx = p.IndexOf(bk.str());
        if (idx < 0)
          throw InputError(
              fmt::format("{}: unknown parameter '{}' in [bounds] (expected one of {})",
                          Where(src, bk.source()), Shown(bk.str()), known()));
        const toml::array* arr = bn.as_array();
        if (!arr || arr->size() != 2)
          throw InputError(fmt::format("{}: bounds.{} must be [lower, upper]",
                                       Where(src, bn.source()), bk.str()));
        const auto& info = p.Info()[static_cast<std::size_t>(idx)];
        const std::string name = fmt::format("bounds.{}", bk.str());
        const double lo = NumberOf((*arr)[0], src, name, &info);
        const double hi = NumberOf((*arr)[1], src, name, &info);
        if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > lo && hi <= 1e12))
          throw InputError(
              fmt::format("{}: bounds.{} = [{}, {}] must satisfy 0 < lower < upper <= 1e12 [{}]",
                          Where(src, bn.source()), bk.str(), lo, hi, info.unit));
        out.bounds[std::string(bk.str())] = {lo, hi};
      }
      continue;
    }
    const int idx = p.IndexOf(k);
    if (idx < 0 && ModelParams(kind, law == ContactLaw::kKelvinVoigt ? ContactLaw::kHuntCrossley
                                                                     : ContactLaw::kKelvinVoigt)
                           .IndexOf(k) >= 0)
      throw InputError(fmt::format(
          "{}: parameter '{}' belongs to the {} contact law, but the file's "
          "contact_law is \"{}\"",
          Where(src, key.source()), Shown(k),
          law == ContactLaw::kKelvinVoigt ? "hunt-crossley" : "kelvin-voigt", ContactLawName(law)));
    if (idx < 0) {
      const bool other =
          ModelParams(kind == ModelKind::kPmla ? ModelKind::kHuman : ModelKind::kPmla).IndexOf(k) >=
          0;
      throw InputError(fmt::format(
          "{}: unknown {} parameter '{}'{} (expected one of {}, bounds, meta)",
          Where(src, key.source()), ModelName(kind), Shown(k),
          other
              ? fmt::format(" (it is a {} parameter)", kind == ModelKind::kPmla ? "human" : "pmla")
              : "",
          known()));
    }
    const auto& info = p.Info()[static_cast<std::size_t>(idx)];
    const double v = NumberOf(node, src, k, &info);
    p.Set(static_cast<std::size_t>(idx), v);
    ModelParams probe = ModelParams(kind, law);
    probe.Set(static_cast<std::size_t>(idx), v);
    if (std::string why = probe.Validate(); !why.empty())
      throw InputError(fmt::format("{}: {}", Where(src, node.source()), why));
  }
  if (std::string why = p.Validate(); !why.empty()) {
    // A consistency check across parameters (human: r <= l2): point at the first of the
    // parameters the reason names that the file gives.
    std::string where = fmt::format("{}:1:1", src);
    for (const auto& i : p.Info()) {
      if (why.find(fmt::format(" {} =", i.name)) == std::string::npos) continue;
      if (auto n = tbl.get(i.name)) {
        where = Where(src, n->source());
        break;
      }
    }
    throw InputError(fmt::format("{}: {}", where, why));
  }
  return out;
}

ParamFile LoadParamFile(const std::string& path, std::optional<ModelKind> expected) {
  if (path.empty()) throw InputError("parameter file: empty path");
  return ParseParamText(ReadFileBounded(path, kMaxParamFileBytes, "a parameter file"), path,
                        expected);
}

std::string FormatParamFile(const ModelParams& p, const ParamBounds& bounds,
                            std::string_view header) {
  std::string out;
  std::istringstream hs{std::string(header)};
  for (std::string line; std::getline(hs, line);) out += "# " + line + "\n";
  out += fmt::format("model = \"{}\"\n", ModelName(p.kind()));
  if (p.contact_law() != ContactLaw::kKelvinVoigt)
    out += fmt::format("contact_law = \"{}\"\n", ContactLawName(p.contact_law()));
  out += "\n";
  const auto info = p.Info();
  std::size_t width = 6;  // the names and a space ("lambda" is Hunt–Crossley's longest)
  for (const auto& i : info) width = std::max(width, i.name.size() + 1);
  for (std::size_t i = 0; i < info.size(); ++i) {
    const std::string val = fmt::format("{}", p.Get(i));  // shortest round-trip
    // Keep integers readable as floats for TOML ("5000.0").
    const bool needs_dot = val.find_first_of(".eE") == std::string::npos;
    out += fmt::format("{:<{}}= {:<22} # [{}] {}{}\n", info[i].name, width,
                       val + (needs_dot ? ".0" : ""), info[i].unit, info[i].meaning,
                       info[i].fitted ? " (fitted)" : "");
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
    throw InputError(fmt::format("{} '{}': unknown {} parameter '{}' (expected one of {})", flag, a,
                                 ModelName(p.kind()), name, known));
  }
  const auto& info = p.Info()[static_cast<std::size_t>(idx)];
  const std::string what = fmt::format("{} {}", flag, name);
  const double v =
      info.unit == "m" ? ParseLength(value, what) : ParseNumber(value, what, info.unit);
  ModelParams probe = p;
  probe.Set(static_cast<std::size_t>(idx), v);
  if (std::string why = probe.Validate(); !why.empty())
    throw InputError(fmt::format("{} '{}': {}", flag, a, why));
  p = probe;
}

namespace {
std::size_t KnownParam(const ModelParams& p, std::string_view name, std::string_view field) {
  const int idx = p.IndexOf(name);
  if (idx >= 0) return static_cast<std::size_t>(idx);
  std::string known;
  for (const auto& i : p.Info()) known += (known.empty() ? "" : ", ") + std::string(i.name);
  throw InputError(fmt::format("{}: unknown {} parameter '{}' (expected one of {})", field,
                               ModelName(p.kind()), detail::ShownInMessage(name), known));
}
}  // namespace

void ApplyParam(ModelParams& p, std::string_view name, double value, std::string_view field) {
  const std::size_t idx = KnownParam(p, name, field);
  ModelParams probe = p;
  probe.Set(idx, value);
  if (std::string why = probe.Validate(); !why.empty())
    throw InputError(fmt::format("{}: {}", field, why));
  p = probe;
}

double ParseParamValue(const ModelParams& p, std::string_view name, std::string_view text,
                       std::string_view field) {
  const auto& info = p.Info()[KnownParam(p, name, field)];
  const std::string what = fmt::format("{} {}", field, name);
  return info.unit == "m" ? ParseLength(text, what) : ParseNumber(text, what, info.unit);
}

}  // namespace hrimpact
