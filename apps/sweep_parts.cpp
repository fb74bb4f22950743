// Part files of a split sweep: their lines, checksum and the checked reader merge uses.
#include "sweep_parts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "util/message_text.hpp"

namespace hrimpact::cli {
namespace {

std::vector<std::string> g_args;  // the command line, from main()

#define HRIMPACT_PART_LINE \
  "# hrimpact sweep part %zu/%zu: scenarios [%zu, %zu) of %zu, fingerprint "
constexpr const char* kPartFormat = HRIMPACT_PART_LINE "%016" PRIx64;
constexpr const char* kPartScan = HRIMPACT_PART_LINE "%16" SCNx64;
#undef HRIMPACT_PART_LINE
constexpr const char* kEndFormat =
    "# hrimpact sweep part %zu/%zu end: %zu rows, checksum %016" PRIx64;

constexpr std::size_t kMaxLine = std::size_t{1} << 16;  // a header or row [bytes]
constexpr std::size_t kBuffer = std::size_t{1} << 20;   // read at a time [bytes]

std::string Shown(std::string_view s) { return detail::ShownInMessage(s, 40); }

// A number as the sweep writes one (fmt's shortest form: -12, 0.5, 1.5e-05) or nan.
bool IsNumber(std::string_view s) {
  if (s == "nan") return true;
  std::size_t i = s.size() > 0 && s[0] == '-' ? 1 : 0;
  auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i > from;
  };
  if (!digits()) return false;
  if (i < s.size() && s[i] == '.' && (++i, !digits())) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (!digits()) return false;
  }
  return i == s.size();
}

bool IsStatusName(std::string_view s) {
  for (int i = 0;; ++i) {
    const std::string_view name = SimStatusName(static_cast<SimStatus>(i));
    if (name == "unknown") return false;
    if (name == s) return true;
  }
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
  if (s.find('\0') != s.npos) return std::nullopt;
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

std::uint64_t PartFingerprint(std::uint64_t sweep, std::size_t n) {
  std::uint64_t h = Fingerprint64(fmt::format("{:016x} split into {}", sweep, n));
  // splitmix64's finalizer: splits that differ in one digit look unrelated when printed.
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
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

// ---- checksum ----------------------------------------------------------------------------

void PartChecksum::Word(std::uint64_t w) {
  h_ ^= w * 0x9e3779b97f4a7c15ull;
  h_ = ((h_ << 29) | (h_ >> 35)) * 0xbf58476d1ce4e5b9ull;
}

void PartChecksum::Add(std::string_view text) {
  length_ += text.size();
  std::size_t i = 0;
  if (tail_size_ > 0) {  // complete the word the previous piece began
    const std::size_t take = std::min(text.size(), 8 - tail_size_);
    std::memcpy(tail_ + tail_size_, text.data(), take);
    tail_size_ += take;
    i = take;
    if (tail_size_ < 8) return;
    std::uint64_t w;
    std::memcpy(&w, tail_, 8);
    Word(w);
    tail_size_ = 0;
  }
  for (; i + 8 <= text.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, text.data() + i, 8);
    Word(w);
  }
  tail_size_ = text.size() - i;
  std::memcpy(tail_, text.data() + i, tail_size_);
}

std::uint64_t PartChecksum::Value() const {
  PartChecksum c = *this;
  char last[8] = {};
  std::memcpy(last, tail_, tail_size_);
  std::uint64_t w;
  std::memcpy(&w, last, 8);
  c.Word(w);
  c.Word(length_);
  std::uint64_t h = c.h_;  // splitmix64's finalizer
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

std::string PartEndLine(const PartInfo& p, std::uint64_t checksum) {
  char buf[200];
  std::snprintf(buf, sizeof buf, kEndFormat, p.k, p.n, p.end - p.begin, checksum);
  return std::string(buf) + "\n";
}

// ---- reader ------------------------------------------------------------------------------

PartReader::PartReader(std::string name, Source source)
    : name_(std::move(name)), source_(std::move(source)) {
  std::string_view line;
  if (!NextLine(line)) Fail(1, "empty (not a part file of `hrimpact sweep --part K/N`)");
  const auto info = ParsePartLine(line);
  if (!info) Fail(1, "not a part file of `hrimpact sweep --part K/N`");
  info_ = *info;
  if (!NextLine(line)) Fail(1, "ends after its part line (truncated: no CSV header)");
  if (line.find('\0') != line.npos) Fail(line.find('\0') + 1, "NUL byte in the CSV header");
  if (line.rfind("index,", 0) != 0) Fail(1, "expected the sweep's CSV header (index,...)");
  header_ = std::string(line);
  for (std::size_t a = 0; a <= header_.size();) {
    const std::size_t c = std::min(header_.find(',', a), header_.size());
    const std::string col = header_.substr(a, c - a);
    if (col.empty()) Fail(a + 1, "empty column name in the CSV header");
    columns_.push_back(col);
    cells_.push_back(columns_.size() == 1 ? Cell::kIndex
                     : col == "model"     ? Cell::kModel
                     : col == "contact"   ? Cell::kContact
                     : col == "status"    ? Cell::kStatus
                                          : Cell::kNumber);
    a = c + 1;
  }
}

void PartReader::Fail(std::size_t col, const std::string& why) const {
  throw InputError(
      fmt::format("{}:{}:{}: {}", detail::ShownInMessage(name_, 200, true), line_, col, why));
}

void PartReader::Fill() {
  if (buf_.empty()) buf_.resize(kBuffer);
  pos_ = 0;
  end_ = source_(buf_.data(), buf_.size());
  eof_ = end_ == 0;
}

bool PartReader::NextLine(std::string_view& line) {
  carry_.clear();
  ++line_;
  for (;;) {
    if (pos_ == end_) {
      if (eof_) break;
      Fill();
      if (eof_) break;
    }
    const char* from = buf_.data() + pos_;
    const void* nl = std::memchr(from, '\n', end_ - pos_);
    const std::size_t n = nl ? static_cast<const char*>(nl) - from : end_ - pos_;
    if (carry_.size() + n > kMaxLine) Fail(1, fmt::format("line longer than {} bytes", kMaxLine));
    if (nl && carry_.empty()) {  // the common case: the whole line in the buffer
      line = std::string_view(from, n);
      pos_ += n + 1;
      return true;
    }
    carry_.append(from, n);
    pos_ += n + (nl ? 1 : 0);
    if (nl) {
      line = carry_;
      return true;
    }
  }
  if (carry_.empty()) return false;
  Fail(carry_.size() + 1, "the last line has no newline (truncated?)");
}

void PartReader::CheckRow(std::string_view row, std::size_t index) const {
  const auto fields = static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')) + 1;
  if (fields != cells_.size())
    Fail(1, fmt::format("{} field{} where the header has {}", fields, fields == 1 ? "" : "s",
                        cells_.size()));
  char expected[24];
  std::size_t field = 0, a = 0;
  for (;; ++field) {
    const std::size_t c = std::min(row.find(',', a), row.size());
    const std::string_view cell = row.substr(a, c - a);
    const std::size_t nul = cell.find('\0');
    if (nul != cell.npos) Fail(a + nul + 1, "NUL byte");
    bool ok = false;
    switch (cells_[field]) {
      case Cell::kIndex: {
        const char* digits_end = std::to_chars(expected, expected + sizeof expected, index).ptr;
        if (cell != std::string_view(expected, static_cast<std::size_t>(digits_end - expected)))
          Fail(a + 1,
               fmt::format("index '{}' where row {} of scenarios [{}, {}) must be {} (a row "
                           "missing, repeated or out of order?)",
                           Shown(cell), index - info_.begin + 1, info_.begin, info_.end, index));
        ok = true;
        break;
      }
      case Cell::kNumber:
        ok = IsNumber(cell);
        break;
      case Cell::kModel:
        ok = ParseModelKind(cell).has_value();
        break;
      case Cell::kContact:
        ok = ParseContact(cell).has_value();
        break;
      case Cell::kStatus:
        ok = IsStatusName(cell);
        break;
    }
    if (!ok)
      Fail(a + 1, fmt::format("{}: '{}' is not {}", columns_[field], Shown(cell),
                              cells_[field] == Cell::kNumber ? "a number" : "a known name"));
    if (c == row.size()) break;
    a = c + 1;
  }
}

void PartReader::CopyRows(const std::function<void(std::string_view)>& sink) {
  PartChecksum sum;
  sum.Add(header_);
  sum.Add("\n");
  const std::size_t rows = info_.end - info_.begin;
  std::string out;
  std::string_view line;
  for (std::size_t r = 0;; ++r) {
    if (!NextLine(line))
      Fail(1,
           fmt::format("ends after {} of its {} rows, without its end line (truncated)", r, rows));
    if (!line.empty() && line[0] == '#') {
      if (line.find('\0') != line.npos) Fail(line.find('\0') + 1, "NUL byte");
      if (line.rfind(fmt::format("# hrimpact sweep part {}/{} end: ", info_.k, info_.n), 0) != 0)
        Fail(1, "a comment line among the rows");
      if (r != rows)
        Fail(1, fmt::format("holds {} rows, its part line says {} (truncated?)", r, rows));
      if (std::string(line) + "\n" != PartEndLine(info_, sum.Value()))
        Fail(1, "checksum or end line does not match the rows (a changed value or byte?)");
      break;
    }
    if (r >= rows) Fail(1, fmt::format("more rows than the {} its part line says", rows));
    CheckRow(line, info_.begin + r);
    sum.Add(line);
    sum.Add("\n");
    out.append(line);
    out += '\n';
    if (out.size() >= kBuffer) {
      sink(out);
      out.clear();
    }
  }
  if (!out.empty()) sink(out);
  if (pos_ == end_ && !eof_) Fill();
  if (pos_ != end_) {
    ++line_;
    Fail(1, "text after the end line");
  }
}

std::string ReadPartText(std::string_view text, std::string_view name, PartInfo* info) {
  std::size_t at = 0;
  PartReader reader(std::string(name), [&](char* buf, std::size_t size) {
    const std::size_t n = std::min(size, text.size() - at);
    std::memcpy(buf, text.data() + at, n);
    at += n;
    return n;
  });
  std::string rows;
  reader.CopyRows([&](std::string_view piece) { rows.append(piece); });
  if (info) *info = reader.info();
  return rows;
}

}  // namespace hrimpact::cli
