// The fuzz targets' bodies: one function per parser, checking its contract on one input.
// Used by the libFuzzer executables (fuzz/<name>.cpp) and by the regression test
// (tests/fuzz/regression_test.cpp), which replays fuzz/corpus/<name>/ and
// fuzz/regressions/<name>/ through the same checks.
//
// A contract violation calls HRIMPACT_FUZZ_FAIL(message): std::abort() in the fuzzers
// (libFuzzer saves the input), an exception in the tests. Any exception other than
// hrimpact::InputError escapes: libFuzzer reports it as a crash, the test as a failure.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/params_io.hpp"
#if __has_include("hrimpact/safety/iso.hpp")
#include "hrimpact/safety/iso.hpp"
#define HRIMPACT_FUZZ_HAVE_ISO 1
#endif
#if __has_include("hrimpact/data/csv.hpp")
#include "hrimpact/data/csv.hpp"
#define HRIMPACT_FUZZ_HAVE_CSV 1
#endif
#if __has_include("hrimpact/data/campaign.hpp")
#include "hrimpact/data/campaign.hpp"
#define HRIMPACT_FUZZ_HAVE_CAMPAIGN 1
#endif

#if __has_include("hrimpact/report/plot.hpp")
#include "hrimpact/report/plot.hpp"
#include "util/message_text.hpp"
#define HRIMPACT_FUZZ_HAVE_PLOT 1
#endif

#ifndef HRIMPACT_FUZZ_FAIL
#define HRIMPACT_FUZZ_FAIL(msg) std::abort()
#endif

namespace hrimpact::fuzz {

inline void Check(bool ok, const char* what) {
  if (!ok) HRIMPACT_FUZZ_FAIL(what);
}

/// A message is one line and says something.
inline void CheckMessage(const InputError& e, std::string_view prefix = "") {
  const std::string_view msg = e.what();
  Check(!msg.empty(), "empty error message");
  Check(msg.find('\n') == std::string_view::npos, "error message spans several lines");
  Check(msg.substr(0, prefix.size()) == prefix, "error message does not name the source");
}

/// Unit parser. First byte: ParseLength (even) or ParseNumber with a unit; rest: text.
inline int Units(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static constexpr std::string_view kUnits[] = {"", "m/s^2", "m/s", "s", "N/m", "kg m^2", "1"};
  const unsigned sel = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    double v;
    if (sel % 2 == 0)
      v = ParseLength(text, "--depth");
    else
      v = ParseNumber(text, "--decel", kUnits[(sel / 2) % std::size(kUnits)]);
    Check(std::isfinite(v), "parser returned a non-finite value");
  } catch (const InputError& e) {
    CheckMessage(e, "--");
  }
  return 0;
}

/// Parameter file. First byte: expected model (none, pmla, human); rest: the file.
/// A valid file must survive FormatParamFile -> ParseParamText unchanged.
inline int Params(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::optional<ModelKind> expected;
  if (data[0] % 3 == 1) expected = ModelKind::kPmla;
  if (data[0] % 3 == 2) expected = ModelKind::kHuman;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  ParamFile f;
  try {
    f = ParseParamText(text, "fuzz.toml", expected);
  } catch (const InputError& e) {
    CheckMessage(e, "fuzz.toml");
    return 0;
  }
  Check(f.params.Validate().empty(), "accepted parameters do not validate");
  const std::string again = FormatParamFile(f.params, f.bounds);
  const ParamFile g = ParseParamText(again, "roundtrip.toml");
  Check(g.params.kind() == f.params.kind() && g.bounds == f.bounds, "round trip changed the file");
  for (std::size_t i = 0; i < f.params.size(); ++i)
    Check(g.params.Get(i) == f.params.Get(i), "round trip changed a value");
  return 0;
}

#ifdef HRIMPACT_FUZZ_HAVE_ISO
/// ISO/TS 15066 body-model data file.
inline int Iso(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const IsoData iso = ParseIsoText(text, "fuzz.toml");
    for (const auto& r : iso.regions) {
      Check(std::isfinite(r.force_qs) && r.force_qs > 0, "force_qs not > 0");
      Check(std::isfinite(r.stiffness) && r.stiffness > 0, "stiffness not > 0");
      Check(std::isfinite(r.mass) && r.mass > 0, "mass not > 0");
      Check(!r.sites.empty(), "region without sites");
      for (const auto& s : r.sites)
        Check(std::isfinite(s.pressure_qs) && s.pressure_qs > 0, "pressure_qs not > 0");
      (void)iso.Region(r.id);
    }
  } catch (const InputError& e) {
    CheckMessage(e);
  }
  return 0;
}
#endif

#ifdef HRIMPACT_FUZZ_HAVE_CSV
/// CSV reader: ParseCsv, then every column through CsvTable::Column.
inline int Csv(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CsvTable tab;
  try {
    tab = ParseCsv(text, "fuzz.csv");
  } catch (const InputError& e) {
    CheckMessage(e, "fuzz.csv");
    return 0;
  }
  Check(tab.columns.size() == tab.header.size(), "columns != header");
  for (std::size_t c = 0; c < tab.header.size(); ++c) {
    Check(tab.columns[c].size() == tab.rows(), "ragged column");
    Check(tab.Find(tab.header[c]) >= 0, "header name not found");
    try {
      for (double v : tab.Column(tab.header[c])) Check(std::isfinite(v), "non-finite value");
    } catch (const InputError& e) {
      CheckMessage(e, "fuzz.csv");
    }
    for (std::size_t r = 0; r < tab.rows(); ++r) {
      const auto p = tab.CellPlace(r, c);
      Check(p.line >= 1 && p.column >= 1, "bad cell place");
    }
  }
  return 0;
}
#endif

#ifdef HRIMPACT_FUZZ_HAVE_CAMPAIGN
/// Campaign folder: the input is campaign.toml, optionally followed by "\n---\n" and
/// the content of e.csv, written to a private temporary folder and loaded.
inline int CampaignFiles(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    auto p = std::filesystem::temp_directory_path() /
             ("hrimpact_fuzz_campaign_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  auto write = [](const std::filesystem::path& p, std::string_view s) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
  };
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const auto sep = all.find("\n---\n");
  write(dir / "campaign.toml", all.substr(0, sep));
  write(dir / "e.csv", sep == std::string_view::npos ? "" : all.substr(sep + 5));
  try {
    const Campaign c = LoadCampaign(dir.string());
    for (const auto& e : c.experiments) {
      for (double t : e.t) Check(std::isfinite(t), "non-finite time");
      for (const auto& q : e.q) {
        Check(q.empty() || q.size() == e.t.size(), "channel length != time length");
        for (double v : q) Check(std::isfinite(v), "non-finite channel value");
      }
    }
  } catch (const InputError& e) {
    CheckMessage(e);
  }
  return 0;
}
#endif

#ifdef HRIMPACT_FUZZ_HAVE_PLOT
/// gnuplot label literal. First byte: enhanced (odd) or plain text; rest: the label.
/// The literal is one single-quoted gnuplot string that nothing can end early (every
/// interior ' doubled), with no control byte (a newline ends a gnuplot command) and valid
/// UTF-8; read back, plain text that needed no sanitizing is the label itself.
inline int GnuplotLabel(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool enhanced = data[0] & 1;
  const std::string_view label(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string q = plot::GnuplotString(label, enhanced);
  Check(q.size() >= 2 && q.front() == '\'' && q.back() == '\'', "not one single-quoted literal");
  const std::string_view inner = std::string_view(q).substr(1, q.size() - 2);
  std::string back;
  for (std::size_t i = 0; i < inner.size();) {
    const std::size_t len = detail::Utf8Length(inner, i);
    Check(len > 0, "literal is not UTF-8");
    Check(!detail::IsControlAt(inner, i, len), "control character in the literal");
    if (inner[i] == '\'') {
      Check(i + 1 < inner.size() && inner[i + 1] == '\'', "a lone quote ends the literal early");
      back += '\'';
      i += 2;
      continue;
    }
    back.append(inner.substr(i, len));
    i += len;
  }
  const bool clean = detail::ShownInMessage(label, label.size() + 1, true) == label &&
                     label.find('\\') == std::string_view::npos;
  if (!enhanced && clean) Check(back == label, "plain text does not read back as itself");
  return 0;
}
#endif

}  // namespace hrimpact::fuzz
