// Text quoted in one-line error messages (private header).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace hrimpact::detail {

/// `s` as it may appear inside a one-line message: \n, \t, \r and other control bytes
/// escaped, bytes >= 0x80 escaped too unless `keep_utf8` (text already validated as
/// UTF-8), and cut with "..." after `limit` characters.
inline std::string ShownInMessage(std::string_view s, std::size_t limit = 60,
                                  bool keep_utf8 = false) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f || (c >= 0x80 && !keep_utf8)) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return out;
}

}  // namespace hrimpact::detail
