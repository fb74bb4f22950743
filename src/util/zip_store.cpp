#include "util/zip_store.hpp"

#include <fmt/format.h>

#include <array>
#include <limits>

#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

void Put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
void Put32(std::string& out, std::uint32_t v) {
  Put16(out, v & 0xFFFF);
  Put16(out, v >> 16);
}

// 1980-01-01 00:00:00, the earliest DOS date: a fixed stamp keeps archives reproducible.
constexpr std::uint32_t kDosTime = 0;
constexpr std::uint32_t kDosDate = (0 << 9) | (1 << 5) | 1;

// Fields shared by the local header and the central directory record, from "version
// needed" through the name length (APPNOTE.TXT 4.3.7 / 4.3.12).
void PutCommon(std::string& out, const ZipEntry& e, std::uint32_t crc) {
  Put16(out, 10);  // version needed to extract: 1.0 (stored)
  Put16(out, 0);   // flags
  Put16(out, 0);   // method: stored
  Put16(out, kDosTime);
  Put16(out, kDosDate);
  Put32(out, crc);
  Put32(out, static_cast<std::uint32_t>(e.data.size()));  // compressed size
  Put32(out, static_cast<std::uint32_t>(e.data.size()));  // uncompressed size
  Put16(out, static_cast<std::uint32_t>(e.name.size()));
}

}  // namespace

std::uint32_t Crc32(std::string_view data) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (unsigned char b : data) c = kCrcTable[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

std::string ZipStore(std::span<const ZipEntry> entries) {
  constexpr std::uint64_t kMax32 = std::numeric_limits<std::uint32_t>::max();
  if (entries.size() > 0xFFFF)
    throw InputError(fmt::format("zip: {} entries exceed the 65535 of the format", entries.size()));
  std::string out, central;
  for (const ZipEntry& e : entries) {
    if (e.name.empty() || e.name.size() > 0xFFFF || e.data.size() >= kMax32)
      throw InputError(
          fmt::format("zip: entry '{}' has an empty, too long name or is >= 4 GiB", e.name));
    const std::uint32_t crc = Crc32(e.data);
    const std::uint64_t offset = out.size();
    if (offset >= kMax32) throw InputError("zip: archive exceeds 4 GiB");
    Put32(out, 0x04034b50);  // local file header
    PutCommon(out, e, crc);
    Put16(out, 0);  // extra field length
    out += e.name;
    out += e.data;

    Put32(central, 0x02014b50);     // central directory file header
    Put16(central, (3 << 8) | 20);  // made by: UNIX, spec 2.0 (so the mode bits count)
    PutCommon(central, e, crc);
    Put16(central, 0);               // extra field length
    Put16(central, 0);               // comment length
    Put16(central, 0);               // disk number
    Put16(central, 0);               // internal attributes
    Put32(central, 0100644U << 16);  // external attributes: a regular file, rw-r--r--
    Put32(central, static_cast<std::uint32_t>(offset));
    central += e.name;
  }
  const std::uint64_t cd_offset = out.size();
  if (cd_offset + central.size() >= kMax32) throw InputError("zip: archive exceeds 4 GiB");
  out += central;
  Put32(out, 0x06054b50);  // end of central directory
  Put16(out, 0);           // this disk
  Put16(out, 0);           // disk with the central directory
  Put16(out, static_cast<std::uint32_t>(entries.size()));
  Put16(out, static_cast<std::uint32_t>(entries.size()));
  Put32(out, static_cast<std::uint32_t>(central.size()));
  Put32(out, static_cast<std::uint32_t>(cd_offset));
  Put16(out, 0);  // comment length
  return out;
}

}  // namespace hrimpact
