// Numeric CSV parsing with exact error positions.
#include "hrimpact/data/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/from_chars.hpp"
#include "util/message_text.hpp"

namespace hrimpact {
namespace {

std::string_view Trim(std::string_view s, int* lead = nullptr) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  if (lead) *lead = static_cast<int>(a);
  return s.substr(a, b - a);
}

std::string_view Unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

// Finite number, or nullopt-like (returns false). With `decimal_comma` one ',' is the
// decimal separator ("0,25").
bool ParseCell(std::string_view s, double& v, bool decimal_comma) {
  s = Unquote(s);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  std::string swapped;
  if (decimal_comma && s.find(',') != std::string_view::npos) {
    if (s.find(',') != s.rfind(',') || s.find('.') != std::string_view::npos) return false;
    swapped = std::string(s);
    swapped[swapped.find(',')] = '.';
    s = swapped;
  }
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto [p, ec] = detail::FromChars(b, e, v);
  return ec == std::errc() && p == e && std::isfinite(v);
}

// The cell separator, from the header line: ',' unless the header has none and has ';'
// (a decimal-comma locale's CSV) or tabs.
char DetectDelimiter(std::string_view header) {
  if (header.find(',') != std::string_view::npos) return ',';
  if (header.find(';') != std::string_view::npos) return ';';
  if (header.find('\t') != std::string_view::npos) return '\t';
  return ',';
}

}  // namespace

int CsvTable::Find(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable::Place CsvTable::CellPlace(std::size_t row, std::size_t col) const {
  return Place{row_line.at(row), cell_column.at(col).at(row)};
}

const std::vector<double>& CsvTable::Column(std::string_view name) const {
  const int c = Find(name);
  if (c < 0) {
    // The column names are quoted only when the first line looks like a header: a line
    // of another kind of file (a password file, a binary) is never echoed.
    const bool header_like = header.size() >= 2 && header.size() <= 64 &&
                             std::all_of(header.begin(), header.end(),
                                         [](const std::string& h) { return h.size() <= 32; });
    std::string cols;
    for (std::size_t i = 0; header_like && i < header.size() && i < 12; ++i)
      cols += (cols.empty() ? "" : ", ") + detail::ShownInMessage(header[i], 32);
    if (header_like && header.size() > 12) cols += ", ...";
    throw InputError(fmt::format(
        "{}:1:1: missing column '{}' ({})", source, detail::ShownInMessage(name, 40),
        header_like ? "columns: " + cols
                    : fmt::format("the first line has {} cell{} and is not a CSV header",
                                  header.size(), header.size() == 1 ? "" : "s")));
  }
  const auto ci = static_cast<std::size_t>(c);
  if (!bad[ci].empty()) {
    const BadCell& b = bad[ci].front();
    const Place pl = CellPlace(b.row, ci);
    std::string what;
    const std::string_view t = Unquote(b.text);
    if (t.empty()) {
      what = "empty cell";
    } else {
      double v = 0;
      const char* beg = t.data() + (t.front() == '+' ? 1 : 0);
      auto [p, ec] = detail::FromChars(beg, t.data() + t.size(), v);
      const bool parsed = ec == std::errc() && p == t.data() + t.size();
      if (parsed && std::isnan(v))
        what = "NaN";
      else if (parsed)
        what = "infinite value";
      else
        what = fmt::format("non-numeric cell '{}'",
                           t.size() > 40 ? std::string(t.substr(0, 40)) + "..." : std::string(t));
    }
    throw InputError(fmt::format("{}:{}:{}: {} in column '{}' (expected a finite number)", source,
                                 pl.line, pl.column, what, name));
  }
  return columns[ci];
}

CsvTable ParseCsv(std::string_view text, std::string_view source) {
  CsvTable t;
  t.source = std::string(source);
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  int line_no = 0;
  bool have_header = false;
  std::size_t pos = 0;
  std::vector<std::string_view> cells;
  std::vector<int> starts;
  while (pos <= text.size()) {
    if (pos == text.size()) break;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    // Split on the delimiter (no embedded ones in quoted fields: loggers do not write them).
    if (!have_header) {
      t.delimiter = DetectDelimiter(trimmed);
      t.decimal_comma = t.delimiter != ',';
    }
    cells.clear();
    starts.clear();
    std::size_t a = 0;
    while (true) {
      std::size_t c = line.find(t.delimiter, a);
      const std::size_t end = c == std::string_view::npos ? line.size() : c;
      int lead = 0;
      cells.push_back(Trim(line.substr(a, end - a), &lead));
      starts.push_back(static_cast<int>(a) + lead + 1);
      if (c == std::string_view::npos) break;
      a = c + 1;
    }
    if (!have_header) {
      have_header = true;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string name(Unquote(cells[i]));
        if (name.empty())
          throw InputError(
              fmt::format("{}:{}:{}: empty column name in the header", source, line_no, starts[i]));
        if (t.Find(name) >= 0)
          throw InputError(fmt::format("{}:{}:{}: duplicate column name '{}'", source, line_no,
                                       starts[i], name));
        t.header.push_back(name);
        t.header_place.push_back({line_no, starts[i]});
      }
      t.columns.resize(t.header.size());
      t.bad.resize(t.header.size());
      t.cell_column.resize(t.header.size());
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(
          fmt::format("{}:{}:{}: {} cells in this row, the header has {}{}", source, line_no,
                      cells.size() > t.header.size() ? starts[t.header.size()]
                                                     : static_cast<int>(line.size()) + 1,
                      cells.size(), t.header.size(),
                      t.delimiter == ',' && cells.size() > t.header.size()
                          ? " (decimal commas? cells of such a file must be separated by ';')"
                          : ""));
    const std::size_t row = t.row_line.size();
    t.row_line.push_back(line_no);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double v = 0;
      if (!ParseCell(cells[i], v, t.decimal_comma)) {
        v = std::nan("");
        if (t.bad[i].empty()) t.bad[i].push_back({row, std::string(cells[i])});
      }
      t.columns[i].push_back(v);
      t.cell_column[i].push_back(starts[i]);
    }
  }
  if (!have_header)
    throw InputError(fmt::format("{}:1:1: empty file (expected a header row)", source));
  if (t.row_line.empty())
    throw InputError(fmt::format("{}:{}:1: no data rows after the header", source, line_no + 1));
  return t;
}

CsvTable LoadCsv(const std::string& path, std::string_view display_name) {
  const std::string name = display_name.empty() ? path : std::string(display_name);
  std::string text;
  try {
    text = ReadFileBounded(path, kMaxCsvFileBytes, "a CSV file");
  } catch (const InputError& e) {  // named as the caller shows it
    const std::string_view msg = e.what();
    throw InputError(msg.rfind(path, 0) == 0 ? name + std::string(msg.substr(path.size()))
                                             : std::string(msg));
  }
  if (text.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}:1:1: is a binary file, not CSV", name));
  return ParseCsv(text, name);
}

}  // namespace hrimpact
