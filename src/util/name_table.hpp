// Enum <-> name through one table per enum, as MuJoCo's mjt* name arrays: the names are
// listed in the enum's declaration order, so a value is its own index. The enum's last
// value is named where the table is made, which checks at compile time that every value
// has a name (a value added to the enum without one does not compile).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace hrimpact::util {

template <class Enum, std::size_t N>
struct NameTable {
  std::array<std::string_view, N> names;

  /// The value's name; `fallback` for a value outside the enum (a cast integer).
  constexpr std::string_view Name(Enum value, std::string_view fallback = "unknown") const {
    const auto i = static_cast<std::size_t>(value);
    return i < N ? names[i] : fallback;
  }
  /// The value of a name; nullopt when no value has it.
  constexpr std::optional<Enum> Parse(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i)
      if (names[i] == name) return static_cast<Enum>(i);
    return std::nullopt;
  }
};

/// MakeNameTable<Enum::kLast>("first", ..., "last"): one name per value, in order.
template <auto kLast, class... Names>
constexpr NameTable<decltype(kLast), sizeof...(Names)> MakeNameTable(Names... names) {
  static_assert(sizeof...(Names) == static_cast<std::size_t>(kLast) + 1,
                "one name per enum value, in declaration order");
  return {{std::string_view(names)...}};
}

}  // namespace hrimpact::util
