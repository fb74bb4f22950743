// Sweeps split into parts (a job array: `sweep --part K/N`) and merged back
// (`hrimpact merge`), byte-identical to the sweep run whole.
//
// A part file is the sweep's CSV between two lines that name the part:
//   # hrimpact sweep part 2/4: scenarios [250, 500) of 1000, fingerprint 9f3c0a1e2b4d5c6f
//   index,model,...                                   (the sweep's header and its rows)
//   # hrimpact sweep part 2/4 end: 250 rows, checksum 0b1d22c3a4f5e607
// The fingerprint hashes everything that defines the rows (the command line without
// --output/--part/--threads/--chunk/--quiet, the parameter values, the axes, the
// header) and the number of parts, so parts of different sweeps or splits are refused
// by merge. The checksum covers every byte between the two lines: a changed value is
// found even where the row still reads as a row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hrimpact::cli {

struct PartInfo {
  std::size_t k = 1, n = 1;                   ///< part k (1-based) of n
  std::size_t begin = 0, end = 0, total = 0;  ///< its scenarios [begin, end) of total
  std::uint64_t fingerprint = 0;
};

/// The part line, with its newline.
std::string PartLine(const PartInfo& p);
/// Parses a part line (without its newline); nullopt when it is not one.
std::optional<PartInfo> ParsePartLine(std::string_view line);
/// Parses --part K/N (1 <= K <= N <= 1e6). Throws InputError naming --part.
std::pair<std::size_t, std::size_t> ParsePartFlag(const std::string& text);
/// 64-bit FNV-1a hash of `text` (not cryptographic: it tells sweeps apart, no more).
std::uint64_t Fingerprint64(std::string_view text);
/// A part's fingerprint: the sweep's (SweepFingerprint) and the number of parts.
std::uint64_t PartFingerprint(std::uint64_t sweep, std::size_t n);
/// The command line as given to main() (set there), for the sweep's fingerprint.
void SetCommandLine(int argc, char** argv);
/// The words of the command line after the subcommand, without the flags (and their
/// values) named in `drop`: how a sweep is described for its fingerprint.
std::string CommandLineWithout(std::initializer_list<std::string_view> drop,
                               std::initializer_list<std::string_view> drop_flags);

/// The checksum of a part's text, fed in pieces of any size (the same value for any
/// split of the same bytes). Eight bytes a step: it keeps up with the disk. Not
/// cryptographic: it finds changed bytes, not a forger.
class PartChecksum {
 public:
  void Add(std::string_view text);
  std::uint64_t Value() const;

 private:
  void Word(std::uint64_t w);
  std::uint64_t h_ = 0x6a09e667f3bcc908ull, length_ = 0;
  char tail_[8] = {};
  std::size_t tail_size_ = 0;
};

/// The end line of a part whose header and rows gave `checksum`, with its newline.
std::string PartEndLine(const PartInfo& p, std::uint64_t checksum);

/// Reads a part file as merge does, checking every byte it passes on: the part line,
/// the CSV header (its first column `index`), every row (as many fields as the header;
/// index = begin + row number; each cell a number — decimal or nan — or, in the model,
/// contact and status columns, one of the library's names; no NUL or control byte), the
/// row count and checksum of the end line, and nothing after it. Every refusal is an
/// InputError "NAME:LINE:COL: reason" (one line, bytes escaped).
class PartReader {
 public:
  /// Fills `buf` with up to `size` bytes; 0 at the end.
  using Source = std::function<std::size_t(char* buf, std::size_t size)>;
  /// Reads and checks the part line and the header.
  PartReader(std::string name, Source source);
  const std::string& name() const { return name_; }
  const PartInfo& info() const { return info_; }
  /// The CSV header line, without its newline.
  const std::string& header() const { return header_; }
  /// Checks the rows and the end line, passing the rows' text to `sink` in pieces (in
  /// order, each piece whole rows; a refusal may come after some were passed on).
  void CopyRows(const std::function<void(std::string_view)>& sink);

 private:
  enum class Cell { kIndex, kNumber, kModel, kContact, kStatus };
  // The next line (without its newline) in `line`; false at the end of the input.
  bool NextLine(std::string_view& line);
  void Fill();
  void CheckRow(std::string_view row, std::size_t index) const;
  [[noreturn]] void Fail(std::size_t col, const std::string& why) const;

  std::string name_;
  Source source_;
  PartInfo info_;
  std::string header_;
  std::vector<Cell> cells_;
  std::vector<std::string> columns_;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;  // unread bytes buf_[pos_, end_)
  bool eof_ = false;
  std::string carry_;  // a line that runs over a buffer's end
  std::size_t line_ = 0;
};

/// The rows of a part given whole as text (the header line first): for tests and the
/// fuzzer. Throws InputError as PartReader.
std::string ReadPartText(std::string_view text, std::string_view name, PartInfo* info = nullptr);

}  // namespace hrimpact::cli
