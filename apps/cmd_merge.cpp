// hrimpact merge: the parts of a sweep (`sweep --part K/N`) joined into the file the
// sweep run whole writes, byte for byte. Parts of another sweep or split, missing or
// repeated parts are refused before anything is written; every row is checked as it is
// copied (apps/sweep_parts.hpp), and a refused row leaves no output.
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/file_io.hpp"
#include "sweep_parts.hpp"

namespace hrimpact::cli {
namespace {

struct PartFile {
  std::unique_ptr<InputFile> file;
  std::unique_ptr<PartReader> reader;
  const PartInfo& info() const { return reader->info(); }
  const std::string& path() const { return file->path(); }
};

PartFile OpenPart(const std::string& path) {
  PartFile p;
  p.file = std::make_unique<InputFile>(path, "a part file of `hrimpact sweep --part K/N`");
  InputFile* f = p.file.get();
  p.reader = std::make_unique<PartReader>(
      path, [f](char* buf, std::size_t size) { return f->Read(buf, size); });
  return p;
}

// Every part of one sweep and split exactly once; sorted by part number.
void CheckParts(std::vector<PartFile>& parts) {
  const PartFile& a = parts.front();
  for (const PartFile& p : parts) {
    if (p.info().fingerprint != a.info().fingerprint)
      throw InputError(fmt::format(
          "{}:1:1: part of a different sweep than {} (fingerprint {:016x}, not {:016x}{})",
          p.path(), a.path(), p.info().fingerprint, a.info().fingerprint,
          p.info().n != a.info().n
              ? fmt::format("; split into {} parts, not {}", p.info().n, a.info().n)
              : ""));
    // The fingerprint covers these too: they differ only in a changed file.
    if (p.info().n != a.info().n || p.info().total != a.info().total)
      throw InputError(fmt::format(
          "{}:1:1: its part line disagrees with {}'s though the fingerprints agree (a changed "
          "part line?)",
          p.path(), a.path()));
    if (p.reader->header() != a.reader->header())
      throw InputError(fmt::format(
          "{}:2:1: its CSV header differs from {}'s though the fingerprints agree (a changed "
          "header?)",
          p.path(), a.path()));
    const IndexRange r = PartRange(p.info().total, p.info().k, p.info().n);
    if (p.info().begin != r.begin || p.info().end != r.end)
      throw InputError(fmt::format("{}:1:1: part {}/{} should hold scenarios [{}, {})", p.path(),
                                   p.info().k, p.info().n, r.begin, r.end));
  }
  std::sort(parts.begin(), parts.end(),
            [](const PartFile& x, const PartFile& y) { return x.info().k < y.info().k; });
  for (std::size_t i = 1; i < parts.size(); ++i)
    if (parts[i].info().k == parts[i - 1].info().k)
      throw InputError(fmt::format("merge: part {}/{} given twice ({} and {})", parts[i].info().k,
                                   a.info().n, parts[i - 1].path(), parts[i].path()));
  for (std::size_t k = 1; k <= a.info().n; ++k)
    if (k > parts.size() || parts[k - 1].info().k != k)
      throw InputError(fmt::format("merge: part {}/{} is missing ({} of {} parts given)", k,
                                   a.info().n, parts.size(), a.info().n));
}

void RunMerge(const std::vector<std::string>& files, const std::string& output) {
  RefuseOutputIsInput(output, "--output", files);
  std::vector<PartFile> parts;
  for (const auto& f : files) parts.push_back(OpenPart(f));
  CheckParts(parts);
  // Every row is checked as it is copied; a refusal drops the output unwritten.
  OutputStream out(output);
  out.Write(parts.front().reader->header() + "\n");
  for (PartFile& p : parts) p.reader->CopyRows([&](std::string_view rows) { out.Write(rows); });
  out.Commit();
}

}  // namespace

void RegisterMerge(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "merge", "Join the part files of `sweep --part K/N` into the sweep's CSV (byte-identical)");
  auto files = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>("-");
  cmd->add_option("parts", *files, "the part files (any order), every part exactly once")
      ->required();
  cmd->add_option("--output", *output,
                  "CSV file (written atomically; not one of the parts), or - for stdout "
                  "(default)");
  cmd->callback([files, output] { RunMerge(*files, *output); });
}

}  // namespace hrimpact::cli
