// A store-only ZIP archive writer (no compression), enough for an FMU: an FMU is a ZIP
// file (FMI 2.0 §2.3) and importers accept the "stored" method. Deterministic bytes:
// every entry carries the same fixed DOS timestamp, so equal inputs give equal archives.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace hrimpact {

/// One file of the archive: its path inside the archive ('/'-separated) and content.
struct ZipEntry {
  std::string name;
  std::string_view data;
};

/// CRC-32 (IEEE 802.3, the one ZIP uses) of `data`.
std::uint32_t Crc32(std::string_view data);

/// The bytes of a ZIP archive holding `entries` in the given order, each stored
/// uncompressed. Throws InputError when an entry or the archive exceeds the 4 GiB /
/// 65535-entry limits of the classic (non-ZIP64) format.
std::string ZipStore(std::span<const ZipEntry> entries);

}  // namespace hrimpact
