// Reading a whole file into memory (private header).
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace hrimpact::detail {

/// The whole content of the file at `path`, byte for byte, or nullopt when it cannot be
/// opened. Callers say what the file is in their own error messages.
inline std::optional<std::string> ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return std::move(ss).str();
}

}  // namespace hrimpact::detail
