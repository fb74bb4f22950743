// TOML text parsed and its tables read key by key (toml_read.hpp).
#include "util/toml_read.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hrimpact/util/error.hpp"
#include "util/message_text.hpp"

namespace hrimpact::detail {

std::string Where(std::string_view src, const toml::source_region& r) {
  if (r.begin.line == 0) return fmt::format("{}:1:1", src);
  return fmt::format("{}:{}:{}", src, r.begin.line, r.begin.column);
}

toml::table ParseTomlText(std::string_view text, std::string_view src) {
  try {
    return toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    std::string why(e.description());  // toml++ may quote a raw newline ("saw 'f\n'")
    std::replace_if(
        why.begin(), why.end(), [](unsigned char c) { return c < 0x20; }, ' ');
    throw InputError(fmt::format("{}: malformed TOML: {}", Where(src, e.source()), why));
  }
}

void ReadTomlKeys(const toml::table& t, std::string_view src, std::span<const TomlKey> keys,
                  const TomlKeysText& text) {
  for (auto&& [key, node] : t) {
    const std::string_view k = key.str();
    const auto it =
        std::find_if(keys.begin(), keys.end(), [&](const TomlKey& e) { return e.name == k; });
    if (it != keys.end()) {
      if (it->read) it->read(node);
      continue;
    }
    std::string expected;
    for (const TomlKey& e : keys) {
      const std::string_view shown = e.listed.value_or(e.name);
      if (shown.empty()) continue;
      if (!expected.empty()) expected += ", ";
      expected += shown;
    }
    const std::string_view noun =
        node.is_table() && !text.table_noun.empty() ? text.table_noun : text.noun;
    throw InputError(fmt::format("{}: unknown {} '{}'{} (expected {}{})", Where(src, key.source()),
                                 noun, ShownInMessage(k, 60, true), text.in, expected, text.hint));
  }
}

}  // namespace hrimpact::detail
