// TOML tables read key by key: each key to its reader, an unknown one refused at its place
// with the keys expected (util/toml_read.hpp).
#include "util/toml_read.hpp"

#include <gtest/gtest.h>

#include <string>

#include "hrimpact/util/error.hpp"
#include "input_errors.hpp"

namespace hrimpact::detail {
namespace {

using testing::ErrorOf;

TEST(TomlRead, EachKeyToItsReader) {
  const toml::table t = ParseTomlText("b = 2\na = \"x\"\nfree = [1, 2]\n", "t.toml");
  std::string a;
  double b = 0;
  ReadTomlKeys(t, "t.toml",
               {{"a", [&](const toml::node& n) { a = *n.value<std::string>(); }},
                {"b", [&](const toml::node& n) { b = *n.value<double>(); }},
                {"free", nullptr}});
  EXPECT_EQ(a, "x");
  EXPECT_EQ(b, 2);
}

TEST(TomlRead, UnknownKeyNamesItsPlaceAndTheKeysExpected) {
  const toml::table t = ParseTomlText("a = 1\n\n  colour = 3\n", "t.toml");
  auto read = [&](const TomlKeysText& text) {
    return ErrorOf([&] {
      ReadTomlKeys(t, "t.toml",
                   {{"a", nullptr}, {"hidden", nullptr, ""}, {"sub", nullptr, "[sub]"}}, text);
    });
  };
  EXPECT_EQ(read({}), "t.toml:3:3: unknown key 'colour' (expected a, [sub])");
  EXPECT_EQ(read({.noun = "thing key", .in = " in [x]", .hint = "; see the manual"}),
            "t.toml:3:3: unknown thing key 'colour' in [x] (expected a, [sub]; see the manual)");
  // A table-valued unknown key is named as a table where the words say so.
  const toml::table u = ParseTomlText("a = 1\n[colour]\nb = 2\n", "u.toml");
  EXPECT_EQ(ErrorOf([&] {
              ReadTomlKeys(u, "u.toml", {{"a", nullptr}}, {.table_noun = "table"});
            }),
            "u.toml:2:2: unknown table 'colour' (expected a)");
  // A quoted key is shown on one line.
  const toml::table q = ParseTomlText("\"x\\ny\" = 1\n", "q.toml");
  EXPECT_EQ(ErrorOf([&] {
              ReadTomlKeys(q, "q.toml", {{"a", nullptr}});
            }),
            "q.toml:1:1: unknown key 'x\\ny' (expected a)");
}

TEST(TomlRead, MalformedTomlIsOneLineAtItsPlace) {
  const std::string e = ErrorOf([] { ParseTomlText("a = 1\nb = \"x\n", "m.toml"); });
  EXPECT_EQ(e.rfind("m.toml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("malformed TOML: "), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(Where("f.toml", toml::source_region{}), "f.toml:1:1");
}

}  // namespace
}  // namespace hrimpact::detail
