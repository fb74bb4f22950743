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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/csv.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/safety/iso.hpp"
#include "sweep_parts.hpp"
#include "util/message_text.hpp"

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

/// What `parse()` returns, or nullopt when it refuses the input with a good message
/// (one line, prefixed by `file`).
template <class Parse>
auto Parsed(Parse parse, std::string_view file) -> std::optional<decltype(parse())> {
  try {
    return parse();
  } catch (const InputError& e) {
    CheckMessage(e, file);
    return std::nullopt;
  }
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
  const auto parsed =
      Parsed([&] { return ParseParamText(text, "fuzz.toml", expected); }, "fuzz.toml");
  if (!parsed) return 0;
  const ParamFile& f = *parsed;
  Check(f.params.Validate().empty(), "accepted parameters do not validate");
  const std::string again = FormatParamFile(f.params, f.bounds);
  const ParamFile g = ParseParamText(again, "roundtrip.toml");
  Check(g.params.kind() == f.params.kind() && g.bounds == f.bounds, "round trip changed the file");
  for (std::size_t i = 0; i < f.params.size(); ++i)
    Check(g.params.Get(i) == f.params.Get(i), "round trip changed a value");
  return 0;
}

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

/// CSV reader: ParseCsv, then every column through CsvTable::Column.
inline int Csv(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = Parsed([&] { return ParseCsv(text, "fuzz.csv"); }, "fuzz.csv");
  if (!parsed) return 0;
  const CsvTable& tab = *parsed;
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

/// Profile CSV (a robot motion's knots). First byte: the column mapping (even: the
/// default t, s[, v]; odd: time_ms, pos_mm[, vel] scaled to SI); rest: the file. Accepted
/// knots are what the engine relies on: t strictly increasing from 0, s_0 = 0, at least
/// 2 knots, every value finite, and the motion between them (each cubic piece) finite.
inline int Profile(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  ProfileColumns cols;
  if (data[0] & 1) {
    cols.t_column = "time_ms";
    cols.s_column = "pos_mm";
    cols.v_column = data[0] & 2 ? "vel" : "";
    cols.t_scale = 1e-3;
    cols.s_scale = 1e-3;
  }
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  auto parsed = Parsed([&] { return ParseProfileCsv(text, "fuzz.csv", cols); }, "fuzz.csv");
  if (!parsed) return 0;
  ProfileKnots& k = *parsed;
  const std::size_t n = k.t.size();
  Check(n >= 2 && k.s.size() == n && k.v.size() == n, "knot arrays of different lengths");
  Check(k.t[0] == 0 && k.s[0] == 0, "profile does not start at t = 0, s = 0");
  for (std::size_t i = 0; i < n; ++i) {
    Check(std::isfinite(k.t[i]) && std::isfinite(k.s[i]) && std::isfinite(k.v[i]),
          "non-finite knot");
    if (i > 0) Check(k.t[i] > k.t[i - 1], "times not strictly increasing");
  }
  const RobotMotion m = RobotMotion::Profile(std::move(k));
  Check(m.Validate().empty(), "accepted profile does not validate");
  Check(m.StopTime() == m.profile->t.back(), "stop time is not the last knot");
  return 0;
}

/// A part file of `sweep --part K/N` as merge reads it (cli::PartReader). What it accepts
/// is a well-formed part: written again from what was read (its part line, header, rows
/// and a fresh checksum) it is the same bytes, one row per scenario of its range.
inline int MergePart(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cli::PartInfo info;
  const auto rows = Parsed([&] { return cli::ReadPartText(text, "fuzz.csv", &info); }, "fuzz.csv");
  if (!rows) return 0;
  const std::size_t head = text.find('\n') + 1;
  const std::string_view header = text.substr(head, text.find('\n', head) + 1 - head);
  cli::PartChecksum sum;
  sum.Add(header);
  sum.Add(*rows);
  Check(cli::PartLine(info) + std::string(header) + *rows + cli::PartEndLine(info, sum.Value()) ==
            text,
        "an accepted part does not write back as itself");
  Check(static_cast<std::size_t>(std::count(rows->begin(), rows->end(), '\n')) ==
            info.end - info.begin,
        "rows do not match the part's range");
  Check(rows->find('\0') == std::string::npos, "a NUL byte in accepted rows");
  return 0;
}

/// Real-time tick text (`hrimpact rt`'s stdin line or UDP datagram) and the session it
/// drives. First byte: the model and contact (bit 0 human, bit 1 unilateral) and whether
/// the session starts afresh (bit 2); rest: the tick's text. A refused text has a one-line
/// reason without a control byte; an accepted one goes to a session, whose answer is
/// finite, and a refused tick leaves the session's time and steps as they were.
inline int Tick(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static RealtimeSession sessions[4] = {
      RealtimeSession({.params = ModelParams(ModelKind::kPmla)}),
      RealtimeSession({.params = ModelParams(ModelKind::kHuman)}),
      RealtimeSession({.params = ModelParams(ModelKind::kPmla), .contact = Contact::kUnilateral}),
      RealtimeSession({.params = ModelParams(ModelKind::kHuman), .contact = Contact::kUnilateral})};
  RealtimeSession& session = sessions[data[0] & 3];
  if (data[0] & 4) session.Reset();
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  TickText in;
  const std::string why = ParseTickText(text, in);
  if (!why.empty()) {
    Check(why == detail::ShownInMessage(why, why.size() + 1, true), "raw byte in the reason");
    return 0;
  }
  const double t0 = session.time();
  const long steps0 = session.metrics().steps;
  const TickResult r = session.Step(in.t, in.s, in.v);
  for (double v : {r.t, r.s, r.force, r.render_force, r.peak_force, r.x, r.disp, r.vel, r.phi1,
                   r.omega1, r.phi2, r.omega2})
    Check(std::isfinite(v), "non-finite figure in a tick's answer");
  if (r.status != TickStatus::kOk && r.status != TickStatus::kFirst) {
    Check((session.time() == t0 || (std::isnan(t0) && std::isnan(session.time()))) &&
              session.metrics().steps == steps0 && r.steps == 0,
          "a refused tick changed the state");
    const std::string reason = session.RefusalReason(r, in.t, in.s, in.v);
    Check(!reason.empty() && reason.find('\n') == std::string::npos, "refusal reason not one line");
  }
  return 0;
}

}  // namespace hrimpact::fuzz
