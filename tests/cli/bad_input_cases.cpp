// The bad-input battery's cases, read from tests/cli/bad_input/*.toml: one file an input
// kind, one [[case]] a defect. A case file holds
//
//   base = "KIND"         the input kind its cases break: BaseFilesAreAccepted runs
//                         `command` on its valid base (omitted where only flags break)
//   command = "..."       the command line of the cases that give none ({d}: the case's
//                         folder, {o}: the output file)
//   [[case]]
//   name = "Name"         the test: Battery/BadInput.ExitTwoOneLineNoOutput/Name
//   command = "..."       this case's command line, if not the file's
//   expect = ["..."]      substrings of the one-line message (at least one)
//   known_defect = "..."  a known defect: skipped while the CLI misbehaves
//
// and at most one way of setting up the case's folder (none: it stays empty):
//
//   folder = "PATH"       a folder where the command expects a file
//   setup = "NAME"        a setup that is a procedure (Setups() below)
//   file = "KIND"         the kind's file, written from its valid base changed by
//     text = "..."          the whole text instead of the base
//     replace = [FROM, TO]  the first FROM replaced by TO
//     append = "..."        text appended
//     cell = { line = L, column = C, text = "..." }   (CSV) one cell replaced, 1-based
//     truncate = N          only the first N bytes kept
//     encoding = "E"        the characters written as "utf-16le" or "utf-16le-bom" (an
//                           ASCII text) or "latin-1" (one byte each, up to U+00FF)
//
// KIND is "params" (p.toml), "campaign" (c/campaign.toml, beside the measured log
// c/h20_a3.csv), "csv" (c/h20_a3.csv, beside the valid campaign.toml) or "iso" (iso.toml).
// An entry that cannot be read stays in the battery as a case that fails with the reason
// (file, line, case), so that a typo can neither pass unnoticed nor drop a case.
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {
namespace {

// ---- Input kinds and their valid bases ----------------------------------------------

struct Kind {
  std::string_view name, path, beside;  ///< beside: a file written unchanged with it
};
constexpr Kind kKinds[] = {{"params", "p.toml", ""},
                           {"campaign", "c/campaign.toml", "c/h20_a3.csv"},
                           {"csv", "c/h20_a3.csv", "c/campaign.toml"},
                           {"iso", "iso.toml", ""}};

const Kind* FindKind(std::string_view name) {
  for (const Kind& k : kKinds)
    if (k.name == name) return &k;
  return nullptr;
}

// The valid text of the file at `path` (a Kind's path).
std::string BaseText(std::string_view path) {
  if (path == "p.toml") return kParams;
  if (path == "c/campaign.toml") return kCampaign;
  if (path == "iso.toml") return kIso;
  return MeasuredCsv();
}

void WriteAt(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  WriteText(p, text);
}

// Writes the kind's file with `text` and the file beside it with its base.
void WriteKind(const Kind& k, const fs::path& dir, const std::string& text) {
  if (!k.beside.empty()) WriteAt(dir / k.beside, BaseText(k.beside));
  WriteAt(dir / k.path, text);
}

// ---- Changes of a base text ---------------------------------------------------------

struct Cell {
  int line = 0, column = 0;
  std::string text;
};

struct Change {
  std::optional<std::string> text;
  std::optional<std::pair<std::string, std::string>> replace;
  std::string append;
  std::optional<Cell> cell;
  std::optional<std::size_t> truncate;
  std::string encoding;
  bool any = false;  ///< some change is given
};

// `text` with line `line` (1-based) changed by `change`; every line ends in '\n'.
std::string WithLine(const std::string& text, int line,
                     const std::function<std::string(std::string)>& change) {
  std::istringstream in(text);
  std::string out, l;
  int n = 1;
  for (; std::getline(in, l); ++n) out += (n == line ? change(l) : l) + "\n";
  if (line >= n) ADD_FAILURE() << "the text has no line " << line;
  return out;
}

std::string WithCell(const std::string& text, const Cell& c) {
  return WithLine(text, c.line, [&](std::string l) {
    std::size_t start = 0;
    for (int col = 1; col < c.column; ++col, ++start)
      if ((start = l.find(',', start)) == std::string::npos) {
        ADD_FAILURE() << "line " << c.line << " has no column " << c.column;
        return l;
      }
    return l.replace(start, l.find(',', start) - start, c.text);
  });
}

std::string Encoded(const std::string& s, const std::string& encoding) {
  if (encoding.empty()) return s;
  std::string out = encoding == "utf-16le-bom" ? std::string("\xFF\xFE", 2) : std::string();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (encoding != "latin-1") {
      out += {static_cast<char>(b), '\0'};
    } else if (b < 0x80) {
      out += static_cast<char>(b);
    } else if ((b & 0xFE) == 0xC2 && i + 1 < s.size()) {  // U+0080..U+00FF
      out += static_cast<char>(((b & 0x03) << 6) | (static_cast<unsigned char>(s[++i]) & 0x3F));
    } else {
      ADD_FAILURE() << "latin-1: a character above U+00FF at byte " << i;
    }
  }
  return out;
}

std::string Changed(const Change& c, std::string s) {
  if (c.text) s = *c.text;
  if (c.replace) {
    const auto p = s.find(c.replace->first);
    if (p == std::string::npos)
      ADD_FAILURE() << "the base text lacks '" << c.replace->first << "'";
    else
      s.replace(p, c.replace->first.size(), c.replace->second);
  }
  s += c.append;
  if (c.cell) s = WithCell(s, *c.cell);
  if (c.truncate) s.resize(std::min(s.size(), *c.truncate));
  return Encoded(s, c.encoding);
}

// ---- Setups that are procedures -----------------------------------------------------

using Setup = std::function<void(const fs::path& dir)>;

void WriteCampaignWithCsv(const fs::path& d, const std::string& csv) {
  WriteAt(d / "c" / "campaign.toml", kCampaign);
  WriteAt(d / "c" / "h20_a3.csv", csv);
}

// Inputs that are not a change of one base text: another file type where the folder is
// expected, a missing companion file, a CSV changed by its structure, an oversized file.
const std::map<std::string, Setup, std::less<>>& Setups() {
  static const std::map<std::string, Setup, std::less<>> setups{
      {"campaign_is_a_file", [](const fs::path& d) { WriteText(d / "c", "x"); }},
      {"campaign_without_csv",
       [](const fs::path& d) { WriteAt(d / "c/campaign.toml", kCampaign); }},
      {"csv_without_header",
       [](const fs::path& d) {
         const std::string& csv = MeasuredCsv();
         WriteCampaignWithCsv(d, csv.substr(csv.find('\n') + 1));
       }},
      {"csv_short_row",  // row 40 loses its last cell
       [](const fs::path& d) {
         WriteCampaignWithCsv(d, WithLine(MeasuredCsv(), 40, [](const std::string& l) {
                                return l.substr(0, l.rfind(','));
                              }));
       }},
      {"csv_truncated_row",  // the log ends inside a row half-way through
       [](const fs::path& d) {
         const std::string& csv = MeasuredCsv();
         WriteCampaignWithCsv(d, csv.substr(0, csv.rfind(',', csv.size() / 2)));
       }},
      {"csv_without_onset",  // 100 ms of rest: no force ever rises
       [](const fs::path& d) {
         std::string s = "t,force,omega,disp\n";
         for (int i = 0; i < 100; ++i) s += std::to_string(i * 0.001) + ",0,0,0\n";
         WriteCampaignWithCsv(d, s);
       }},
      {"params_huge_file",  // 3 MiB: above the parameter reader's size limit
       [](const fs::path& d) {
         WriteText(d / "p.toml", "model = \"pmla\"\n" + std::string(3u << 20, '#') + "\n");
       }},
  };
  return setups;
}

// ---- Reading the case files ---------------------------------------------------------

// Why an entry cannot be read, and where.
struct Malformed {
  std::string what;
  std::size_t line = 0;
};

std::string Str(const toml::node& n, std::string_view key) {
  if (const auto* s = n.as_string()) return s->get();
  throw Malformed{std::string(key) + " must be a string", n.source().begin.line};
}

std::vector<std::string> Strings(const toml::node& n, std::string_view key) {
  std::vector<std::string> v;
  const auto* a = n.as_array();
  if (a == nullptr) throw Malformed{std::string(key) + " must be an array", n.source().begin.line};
  for (const toml::node& e : *a) v.push_back(Str(e, key));
  return v;
}

int WholeNumber(const toml::node& n, std::string_view key) {
  const auto v = n.value<int64_t>();
  if (!n.is_integer() || !v || *v < 0 || *v > (1 << 30))
    throw Malformed{std::string(key) + " must be a whole number >= 0", n.source().begin.line};
  return static_cast<int>(*v);
}

Cell ReadCell(const toml::node& n) {
  const auto* t = n.as_table();
  if (t == nullptr || t->size() != 3 || !t->contains("line") || !t->contains("column") ||
      !t->contains("text"))
    throw Malformed{"cell must be { line = L, column = C, text = \"...\" }", n.source().begin.line};
  return {WholeNumber(*t->get("line"), "cell.line"), WholeNumber(*t->get("column"), "cell.column"),
          Str(*t->get("text"), "cell.text")};
}

// Reads `key` into `c` when it names a change of the base text; false when it does not.
bool ReadChange(std::string_view key, const toml::node& v, Change& c) {
  if (key == "text") {
    c.text = Str(v, key);
  } else if (key == "replace") {
    const auto pair = Strings(v, key);
    if (pair.size() != 2 || pair[0].empty())
      throw Malformed{"replace must be [FROM, TO]", v.source().begin.line};
    c.replace = {pair[0], pair[1]};
  } else if (key == "append") {
    c.append = Str(v, key);
  } else if (key == "cell") {
    c.cell = ReadCell(v);
  } else if (key == "truncate") {
    c.truncate = WholeNumber(v, key);
  } else if (key == "encoding") {
    c.encoding = Str(v, key);
    if (c.encoding != "utf-16le" && c.encoding != "utf-16le-bom" && c.encoding != "latin-1")
      throw Malformed{"unknown encoding '" + c.encoding + "'", v.source().begin.line};
  } else {
    return false;
  }
  c.any = true;
  return true;
}

// The case's setup from its folder, setup or file key (at most one).
Setup ReadSetup(const toml::table& t, const Change& change) {
  const auto line = t.source().begin.line;
  const int ways = t.contains("folder") + t.contains("setup") + t.contains("file");
  if (ways > 1) throw Malformed{"give at most one of folder, setup, file", line};
  if (change.any && !t.contains("file"))
    throw Malformed{"a change of a base text needs file = \"KIND\"", line};
  if (const toml::node* n = t.get("folder")) {
    const std::string folder = Str(*n, "folder");
    return [folder](const fs::path& d) { fs::create_directories(d / folder); };
  }
  if (const toml::node* n = t.get("setup")) {
    const std::string name = Str(*n, "setup");
    const auto it = Setups().find(name);
    if (it == Setups().end())
      throw Malformed{"unknown setup '" + name + "'", n->source().begin.line};
    return it->second;
  }
  if (const toml::node* n = t.get("file")) {
    const Kind* k = FindKind(Str(*n, "file"));
    if (k == nullptr)
      throw Malformed{"unknown file kind '" + Str(*n, "file") + "'", n->source().begin.line};
    return [k, change](const fs::path& d) { WriteKind(*k, d, Changed(change, BaseText(k->path))); };
  }
  return [](const fs::path&) {};
}

// One [[case]] entry; its name is already in `c`.
void ReadCase(const toml::table& t, BadCase& c) {
  Change change;
  for (auto&& [k, v] : t) {
    const std::string_view key = k.str();
    if (key == "name") continue;
    if (key == "command")
      c.args = Str(v, key);
    else if (key == "expect")
      c.expect = Strings(v, key);
    else if (key == "known_defect")
      c.known_defect = Str(v, key);
    else if (key != "folder" && key != "setup" && key != "file" && !ReadChange(key, v, change))
      throw Malformed{"unknown key '" + std::string(key) + "'", v.source().begin.line};
  }
  const auto line = t.source().begin.line;
  if (c.args.empty()) throw Malformed{"no command (nor one for the whole file)", line};
  if (c.expect.empty()) throw Malformed{"expect must name at least one substring", line};
  for (const auto& e : c.expect)
    if (e.empty()) throw Malformed{"expect holds an empty substring", line};
  c.setup = ReadSetup(t, change);
}

bool ValidName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  });
}

// The file's top-level keys and cases into `b` (names already taken are in `names`).
void ReadEntries(const toml::table& top, CaseFile& f, Battery& b, std::set<std::string>& names) {
  const auto where = [&](std::size_t line) { return f.path + ":" + std::to_string(line) + ": "; };
  for (auto&& [k, v] : top) {
    const std::string_view key = k.str();
    if (key == "base" && v.is_string() && FindKind(*v.value<std::string>()))
      f.base = *v.value<std::string>();
    else if (key == "command" && v.is_string())
      f.command = *v.value<std::string>();
    else if (key != "case" || !v.is_array_of_tables())
      b.errors.push_back(where(v.source().begin.line) + "bad top-level key '" + std::string(key) +
                         "'");
  }
  const toml::array* entries = top["case"].as_array();
  if (entries == nullptr || !entries->is_array_of_tables()) return;
  for (std::size_t i = 0; i < entries->size(); ++i) {
    const toml::table& t = *entries->get(i)->as_table();
    BadCase c;
    c.args = f.command;
    c.name = t["name"].value_or(std::string());
    if (!ValidName(c.name) || !names.insert(c.name).second) {
      b.errors.push_back(where(t.source().begin.line) + "case #" + std::to_string(i + 1) +
                         ": name '" + c.name + "' is missing, not [A-Za-z0-9_]+ or taken");
      continue;
    }
    try {
      ReadCase(t, c);
    } catch (const Malformed& m) {
      c.error = where(m.line) + "case '" + c.name + "': " + m.what;
      c.setup = [](const fs::path&) {};
    }
    b.cases.push_back(std::move(c));
    ++f.cases;
  }
}

}  // namespace

Battery ReadBattery(const fs::path& dir, const std::string& label) {
  Battery b;
  std::vector<fs::path> paths;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".toml") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) b.errors.push_back(label + ": no case files (*.toml)");
  std::set<std::string> names;
  for (const fs::path& p : paths) {
    CaseFile f;
    f.path = label + "/" + p.filename().string();
    const std::string text = Slurp(p);
    std::istringstream lines(text);
    for (std::string l; std::getline(lines, l);) f.headers += l == "[[case]]";
    try {
      ReadEntries(toml::parse(text, f.path), f, b, names);
    } catch (const toml::parse_error& e) {
      // Its cases are lost: a case in their place fails with the reason (`ctest -R Battery`
      // shows it too).
      BadCase lost;
      lost.name = "UnreadableCaseFile_" + p.stem().string();
      std::replace_if(
          lost.name.begin(), lost.name.end(),
          [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
      lost.error = f.path + ":" + std::to_string(e.source().begin.line) + ": " +
                   std::string(e.description());
      lost.setup = [](const fs::path&) {};
      b.errors.push_back(lost.error);
      if (names.insert(lost.name).second) b.cases.push_back(std::move(lost));
    }
    b.files.push_back(f);
  }
  return b;
}

const Battery& TheBattery() {
  static const Battery b =
      ReadBattery(fs::path(HRIMPACT_SOURCE_DIR) / "tests/cli/bad_input", "tests/cli/bad_input");
  return b;
}

void WriteBase(const std::string& kind, const fs::path& dir) {
  if (const Kind* k = FindKind(kind))
    WriteKind(*k, dir, BaseText(k->path));
  else
    ADD_FAILURE() << "unknown input kind '" << kind << "'";
}

}  // namespace hrimpact::badinput
