// std::from_chars for double, also where the standard library lacks the floating-point
// overload (libc++ before 17, used by the WebAssembly build of the viewer).
#pragma once

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <string>
#include <system_error>

namespace hrimpact::detail {

/// std::from_chars(b, e, v) in the general format: no leading whitespace or '+', no hex.
inline std::from_chars_result FromChars(const char* b, const char* e, double& v) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  return std::from_chars(b, e, v);
#else
  // The fallback: strtod (correctly rounded) on a NUL-terminated copy, refusing what
  // from_chars refuses and stopping where it stops (before an "x" of a hex prefix).
  const char* p = b;
  if (p != e && *p == '-') ++p;
  if (p == e ||
      !(*p == '.' || (*p >= '0' && *p <= '9') || *p == 'i' || *p == 'I' || *p == 'n' || *p == 'N'))
    return {b, std::errc::invalid_argument};
  std::string text(b, e);
  if (p + 1 < e && *p == '0' && (p[1] == 'x' || p[1] == 'X'))
    text.resize(static_cast<std::size_t>(p + 1 - b));
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return {b, std::errc::invalid_argument};
  const char* stop = b + (end - text.c_str());
  if (errno == ERANGE) return {stop, std::errc::result_out_of_range};
  v = parsed;
  return {stop, std::errc()};
#endif
}

}  // namespace hrimpact::detail
