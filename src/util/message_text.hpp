// Text quoted in one-line error messages and labels (private header).
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace hrimpact::detail {

/// Length of the valid UTF-8 sequence starting at s[i] (1-4), or 0 when the bytes there
/// are not UTF-8 (stray continuation byte, overlong form, surrogate, > U+10FFFF, cut).
inline std::size_t Utf8Length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  unsigned cp;
  if (c >= 0xc2 && c <= 0xdf)
    n = 2, cp = c & 0x1fu;
  else if (c >= 0xe0 && c <= 0xef)
    n = 3, cp = c & 0x0fu;
  else if (c >= 0xf0 && c <= 0xf4)
    n = 4, cp = c & 0x07u;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
      (cp >= 0xd800 && cp <= 0xdfff))
    return 0;
  return n;
}

/// True for a terminal control: C0 bytes, DEL, and the C1 range U+0080-U+009F.
inline bool IsControlAt(std::string_view s, std::size_t i, std::size_t len) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if (len == 1) return c < 0x20 || c == 0x7f;
  return len == 2 && c == 0xc2 && static_cast<unsigned char>(s[i + 1]) < 0xa0;
}

/// `s` as it may appear inside a one-line message: \n, \t, \r and other control bytes
/// (C0, DEL, C1) escaped, bytes that are not valid UTF-8 escaped as \xHH (all bytes >= 0x80
/// unless `keep_utf8`), and cut with "..." after `limit` characters. Every byte that the
/// tool echoes to a terminal passes through here.
inline std::string ShownInMessage(std::string_view s, std::size_t limit = 60,
                                  bool keep_utf8 = false) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const std::size_t len = keep_utf8 || c < 0x80 ? Utf8Length(s, i) : 0;
    if (len == 0 || IsControlAt(s, i, len)) {
      if (c == '\n')
        out += "\\n";
      else if (c == '\t')
        out += "\\t";
      else if (c == '\r')
        out += "\\r";
      else
        out += fmt::format("\\x{:02x}", c);
      ++i;
      continue;
    }
    out.append(s.substr(i, len));
    i += len;
  }
  return out;
}

}  // namespace hrimpact::detail
