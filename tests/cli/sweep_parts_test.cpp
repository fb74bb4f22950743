// The part file reader merge uses (apps/sweep_parts.cpp): what it accepts reads back as
// the rows written, and each kind of damage is refused at its NAME:LINE:COL.
#include "sweep_parts.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "hrimpact/core/error.hpp"

namespace hrimpact::cli {
namespace {

const std::string kHeader = "index,model,contact,depth,peak_force,status,t_detect";

// A part of 3 rows, [10, 13) of 20, as the sweep writes one.
struct Part {
  PartInfo info{2, 3, 10, 13, 20, 0x0123456789abcdefull};
  std::vector<std::string> rows = {"10,pmla,bilateral,0.005,20.5,ok,nan",
                                   "11,pmla,bilateral,0.01,1.5e-05,too_many_steps,0.25",
                                   "12,pmla,bilateral,0.015,-3,ok,nan"};
  std::string Text() const {
    PartChecksum sum;
    std::string body = kHeader + "\n";
    for (const auto& r : rows) body += r + "\n";
    sum.Add(body);
    return PartLine(info) + body + PartEndLine(info, sum.Value());
  }
};

std::string Refusal(const std::string& text) {
  try {
    ReadPartText(text, "p.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(PartReader, ReadsBackTheRowsWritten) {
  const Part p;
  PartInfo info;
  EXPECT_EQ(ReadPartText(p.Text(), "p.csv", &info),
            p.rows[0] + "\n" + p.rows[1] + "\n" + p.rows[2] + "\n");
  EXPECT_EQ(info.k, 2u);
  EXPECT_EQ(info.fingerprint, p.info.fingerprint);
}

// The checksum is of the bytes, not of how they were handed over.
TEST(PartChecksum, SameForAnySplitDifferentForAnyChangedByte) {
  const std::string text = Part().Text();
  PartChecksum whole;
  whole.Add(text);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    PartChecksum pieces;
    for (std::size_t a = 0; a < text.size();) {
      const std::size_t n = std::min<std::size_t>(text.size() - a, rng() % 13);
      pieces.Add(std::string_view(text).substr(a, n));
      a += n;
    }
    EXPECT_EQ(pieces.Value(), whole.Value());
  }
  for (std::size_t i = 0; i < text.size(); i += 7) {
    std::string changed = text;
    changed[i] ^= 0x01;
    PartChecksum c;
    c.Add(changed);
    EXPECT_NE(c.Value(), whole.Value()) << i;
  }
  PartChecksum longer;
  longer.Add(text + std::string(1, '\0'));  // a zero byte more is another text
  EXPECT_NE(longer.Value(), whole.Value());
}

TEST(PartReader, RefusesDamagedRowsAtTheirPlace) {
  auto with_row = [](std::size_t i, const std::string& row) {
    Part p;
    p.rows[i] = row;
    return p;
  };
  struct Case {
    std::string text, says;
  };
  const Part good;
  std::string changed = good.Text();  // a value changed after the checksum was made
  changed.replace(changed.find("20.5"), 4, "20.6");
  std::string nul = good.Text();
  nul[nul.find("0.01")] = '\0';
  Part swapped;
  std::swap(swapped.rows[0], swapped.rows[1]);
  Part repeated;
  repeated.rows[2] = repeated.rows[1];
  Part gap;
  gap.rows[1] = "12" + gap.rows[1].substr(2);
  const Case cases[] = {
      {with_row(1, "hello world").Text(), "p.csv:4:1: 1 field where the header has 7"},
      {with_row(1, "11,pmla,bilateral,0.01,hello,ok,nan").Text(),
       "p.csv:4:24: peak_force: 'hello' is not a number"},
      {with_row(1, "11,pmla,bilateral,0.01,1e,ok,nan").Text(), "p.csv:4:24: peak_force: '1e'"},
      {with_row(1, "11,pmla,bilateral,0.01,inf,ok,nan").Text(), "p.csv:4:24: peak_force: 'inf'"},
      {with_row(1, "11,pmla,bilateral,0.01,1,fine,nan").Text(), "p.csv:4:26: status: 'fine'"},
      {with_row(1, "11,arm,bilateral,0.01,1,ok,nan").Text(), "p.csv:4:4: model: 'arm'"},
      {with_row(1, "11,pmla,sticky,0.01,1,ok,nan").Text(), "p.csv:4:9: contact: 'sticky'"},
      {changed, "p.csv:6:1: checksum or end line does not match the rows"},
      {nul, "p.csv:4:19: NUL byte"},
      {swapped.Text(), "p.csv:3:1: index '11' where row 1 of scenarios [10, 13) must be 10"},
      {repeated.Text(), "p.csv:5:1: index '11' where row 3 of scenarios [10, 13) must be 12"},
      {gap.Text(), "p.csv:4:1: index '12'"},
  };
  for (const Case& c : cases) {
    const std::string why = Refusal(c.text);
    EXPECT_EQ(why.rfind(c.says, 0), 0u) << why << "\n  expected: " << c.says;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
}

TEST(PartReader, RefusesMissingExtraAndForeignLines) {
  const std::string text = Part().Text();
  const std::size_t end_line = text.rfind("# hrimpact");
  const std::size_t last_row = text.rfind('\n', end_line - 2) + 1;
  struct Case {
    std::string text, says;
  };
  const Case cases[] = {
      {"", "p.csv:1:1: empty"},
      {"index,model\n0,pmla\n", "p.csv:1:1: not a part file"},
      {text.substr(0, text.find('\n') + 1), "p.csv:2:1: ends after its part line"},
      {text.substr(0, end_line), "p.csv:6:1: ends after 3 of its 3 rows, without its end line"},
      {text.substr(0, last_row) + text.substr(end_line), "p.csv:5:1: holds 2 rows"},
      {text.substr(0, end_line) + "13,pmla,bilateral,0,0,ok,nan\n" + text.substr(end_line),
       "p.csv:6:1: more rows than the 3"},
      {text.substr(0, text.size() - 1), "p.csv:6:"},  // the end line cut
      {text + "0,pmla\n", "p.csv:7:1: text after the end line"},
      {text.substr(0, last_row) + "# a note\n" + text.substr(last_row),
       "p.csv:5:1: a comment line among the rows"},
      {PartLine(Part().info) + "time,force\n", "p.csv:2:1: expected the sweep's CSV header"},
      {text.substr(0, last_row) + std::string(70000, '1') + "\n" + text.substr(last_row),
       "p.csv:5:1: line longer than 65536 bytes"},
  };
  for (const Case& c : cases) {
    const std::string why = Refusal(c.text);
    EXPECT_EQ(why.rfind(c.says, 0), 0u) << why << "\n  expected: " << c.says;
  }
}

// A part of another split names its own fingerprint: the same sweep in 2 and 3 parts
// gives two fingerprints, which merge prints.
TEST(PartFingerprint, DependsOnTheSweepAndTheSplit) {
  EXPECT_NE(PartFingerprint(42, 2), PartFingerprint(42, 3));
  EXPECT_NE(PartFingerprint(42, 2), PartFingerprint(43, 2));
  EXPECT_EQ(PartFingerprint(42, 2), PartFingerprint(42, 2));
}

}  // namespace
}  // namespace hrimpact::cli
