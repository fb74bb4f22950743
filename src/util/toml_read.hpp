// TOML text parsed and its tables read key by key, with the place of each error (private
// header).
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hrimpact::detail {

/// "file:line:col" of a TOML node or key; "file:1:1" for one without a place.
std::string Where(std::string_view src, const toml::source_region& r);

/// `text` (from `src`) parsed; malformed TOML is an InputError at its place, on one line.
toml::table ParseTomlText(std::string_view text, std::string_view src);

/// A key a table may hold and how its value is read.
struct TomlKey {
  std::string_view name;
  /// Reads the key's value (throws InputError naming its place); none: the key is
  /// accepted and ignored (free-form data).
  std::function<void(const toml::node&)> read;
  /// How the unknown-key message lists the key: its name unless given ("[meta]"); ""
  /// leaves it out of the list.
  std::optional<std::string_view> listed = std::nullopt;
};

/// The words of a table's unknown-key message:
/// "<file:line:col>: unknown <noun> '<key>'<in> (expected <the listed keys><hint>)".
struct TomlKeysText {
  std::string_view noun = "key";  ///< e.g. "experiment key"
  std::string_view table_noun{};  ///< the noun for a table-valued key, when it differs
  std::string in{};               ///< e.g. " in [region.r]"
  std::string_view hint{};        ///< e.g. "; free-form data go in [meta]"
};

/// Reads every key of `t` through its TomlKey. A key that has none is refused with an
/// InputError at the key's place that lists the keys expected, in the order given (a
/// misspelt key would otherwise silently be ignored).
void ReadTomlKeys(const toml::table& t, std::string_view src, std::span<const TomlKey> keys,
                  const TomlKeysText& text = {});
inline void ReadTomlKeys(const toml::table& t, std::string_view src,
                         std::initializer_list<TomlKey> keys, const TomlKeysText& text = {}) {
  ReadTomlKeys(t, src, std::span<const TomlKey>(keys.begin(), keys.size()), text);
}

}  // namespace hrimpact::detail
