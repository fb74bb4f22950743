// hrimpact merge: the parts of a sweep (`sweep --part K/N`) joined into the file the
// sweep run whole writes, byte for byte; parts of another sweep, missing, repeated or
// truncated parts are refused before anything is written.
#include <fmt/format.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "sweep_parts.hpp"

namespace hrimpact::cli {
namespace {

std::vector<std::string> g_args;  // the command line, from main()

#define HRIMPACT_PART_LINE \
  "# hrimpact sweep part %zu/%zu: scenarios [%zu, %zu) of %zu, fingerprint "
constexpr const char* kPartFormat = HRIMPACT_PART_LINE "%016" PRIx64;
constexpr const char* kPartScan = HRIMPACT_PART_LINE "%16" SCNx64;
#undef HRIMPACT_PART_LINE

struct PartFile {
  std::string path;
  PartInfo info;
  std::string header;  // the CSV header line
  std::unique_ptr<std::ifstream> in;
};

std::string ReadLine(std::ifstream& in, std::size_t limit) {
  std::string line;
  char c;
  while (line.size() < limit && in.get(c) && c != '\n') line += c;
  return line;
}

PartFile OpenPart(const std::string& path) {
  PartFile p;
  p.path = path;
  p.in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*p.in) throw InputError(fmt::format("{}: cannot read", path));
  const auto info = ParsePartLine(ReadLine(*p.in, 200));
  if (!info)
    throw InputError(fmt::format("{}:1:1: not a part file of `hrimpact sweep --part K/N`", path));
  p.info = *info;
  p.header = ReadLine(*p.in, 1 << 16);
  if (p.header.rfind("index,", 0) != 0)
    throw InputError(fmt::format("{}:2:1: expected the sweep's CSV header", path));
  return p;
}

// Every part of one sweep exactly once; sorted by part number.
void CheckParts(std::vector<PartFile>& parts) {
  const PartFile& a = parts.front();
  for (const PartFile& p : parts) {
    if (p.info.fingerprint != a.info.fingerprint || p.info.n != a.info.n ||
        p.info.total != a.info.total || p.header != a.header)
      throw InputError(fmt::format(
          "{}:1:1: part of a different sweep than {} (fingerprint {:016x}, not {:016x})", p.path,
          a.path, p.info.fingerprint, a.info.fingerprint));
    const IndexRange r = PartRange(p.info.total, p.info.k, p.info.n);
    if (p.info.begin != r.begin || p.info.end != r.end)
      throw InputError(fmt::format("{}:1:1: part {}/{} should hold scenarios [{}, {})", p.path,
                                   p.info.k, p.info.n, r.begin, r.end));
  }
  std::sort(parts.begin(), parts.end(),
            [](const PartFile& x, const PartFile& y) { return x.info.k < y.info.k; });
  for (std::size_t i = 1; i < parts.size(); ++i)
    if (parts[i].info.k == parts[i - 1].info.k)
      throw InputError(fmt::format("merge: part {}/{} given twice ({} and {})", parts[i].info.k,
                                   a.info.n, parts[i - 1].path, parts[i].path));
  for (std::size_t k = 1; k <= a.info.n; ++k)
    if (k > parts.size() || parts[k - 1].info.k != k)
      throw InputError(fmt::format("merge: part {}/{} is missing ({} of {} parts given)", k,
                                   a.info.n, parts.size(), a.info.n));
}

// Copies the part's rows (streamed), checking it holds as many lines as it says.
void CopyRows(PartFile& p, OutputStream& out) {
  std::vector<char> buf(1 << 20);
  std::size_t lines = 0;
  bool ends_in_newline = true;
  while (*p.in) {
    p.in->read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(p.in->gcount());
    if (got == 0) break;
    lines += static_cast<std::size_t>(std::count(buf.data(), buf.data() + got, '\n'));
    ends_in_newline = buf[got - 1] == '\n';
    out.Write(std::string_view(buf.data(), got));
  }
  if (p.in->bad()) throw InputError(fmt::format("{}: read failed", p.path));
  const std::size_t rows = p.info.end - p.info.begin;
  if (lines != rows || !ends_in_newline)
    throw InputError(
        fmt::format("{}: holds {} rows, its part line says {} (truncated?)", p.path, lines, rows));
}

void RunMerge(const std::vector<std::string>& files, const std::string& output) {
  std::vector<PartFile> parts;
  for (const auto& f : files) parts.push_back(OpenPart(f));
  CheckParts(parts);
  OutputStream out(output);
  out.Write(parts.front().header + "\n");
  for (PartFile& p : parts) CopyRows(p, out);
  out.Commit();
}

}  // namespace

std::string PartLine(const PartInfo& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, kPartFormat, p.k, p.n, p.begin, p.end, p.total, p.fingerprint);
  return std::string(buf) + "\n";
}

std::optional<PartInfo> ParsePartLine(std::string_view line) {
  PartInfo p;
  const std::string s(line);
  if (std::sscanf(s.c_str(), kPartScan, &p.k, &p.n, &p.begin, &p.end, &p.total, &p.fingerprint) !=
      6)
    return std::nullopt;
  if (PartLine(p) != s + "\n") return std::nullopt;  // nothing before or after it
  if (p.n == 0 || p.k == 0 || p.k > p.n || p.begin > p.end || p.end > p.total) return std::nullopt;
  return p;
}

std::pair<std::size_t, std::size_t> ParsePartFlag(const std::string& text) {
  std::size_t k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%c", &k, &n, &tail) != 2 || text.find('-') != text.npos ||
      k < 1 || k > n || n > 1'000'000)
    throw InputError(
        fmt::format("--part: '{}' is not K/N with 1 <= K <= N <= 1000000", text.substr(0, 40)));
  return {k, n};
}

std::uint64_t Fingerprint64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

void SetCommandLine(int argc, char** argv) { g_args.assign(argv, argv + argc); }

std::string CommandLineWithout(std::initializer_list<std::string_view> drop,
                               std::initializer_list<std::string_view> drop_flags) {
  std::string out;
  for (std::size_t i = 2; i < g_args.size(); ++i) {
    const std::string_view w = g_args[i];
    const std::string_view name = w.substr(0, w.find('='));
    if (std::find(drop_flags.begin(), drop_flags.end(), w) != drop_flags.end()) continue;
    if (std::find(drop.begin(), drop.end(), name) != drop.end()) {
      if (name.size() == w.size()) ++i;  // "--flag value": skip the value too
      continue;
    }
    out.append(w);
    out += '\0';
  }
  return out;
}

void RegisterMerge(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "merge", "Join the part files of `sweep --part K/N` into the sweep's CSV (byte-identical)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>("-");
  cmd->add_option("parts", *files, "the part files (any order), every part exactly once")
      ->required();
  cmd->add_option("--output", *output, "CSV file (written atomically), or - for stdout (default)");
  cmd->callback([files, output] { RunMerge(*files, *output); });
}

}  // namespace hrimpact::cli
