// Numeric CSV tables (measurement logs): a header row, then one row per sample.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace hrimpact {

/// A parsed CSV file. Cells are parsed as numbers; a cell that is not a finite number is
/// stored as NaN and remembered, so that using its column reports FILE:LINE:COL.
class CsvTable {
 public:
  /// Where a cell came from (1-based line and column in the file).
  struct Place {
    int line = 0;
    int column = 0;
  };

  std::string source;                        ///< file name used in messages
  std::vector<std::string> header;           ///< column names (trimmed)
  std::vector<Place> header_place;           ///< where each column name is
  std::vector<std::vector<double>> columns;  ///< columns[c][row]
  std::vector<int> row_line;                 ///< file line of each data row
  char delimiter = ',';                      ///< the cell separator found in the header
  bool decimal_comma = false;                ///< ';'- or tab-separated: "0,25" is 0.25

  std::size_t rows() const { return row_line.size(); }
  /// Index of the column called `name`, or -1.
  int Find(std::string_view name) const;
  /// The values of column `name`; throws InputError "FILE:1:1: missing column 'NAME'
  /// (columns: ...)" if absent, or "FILE:LINE:COL: ..." naming the first cell that is
  /// not a finite number (non-numeric text, NaN, inf, empty).
  const std::vector<double>& Column(std::string_view name) const;
  /// Place of the cell (row, column index).
  Place CellPlace(std::size_t row, std::size_t col) const;

  // Internal bookkeeping of bad cells (first per column) and cell start columns.
  struct BadCell {
    std::size_t row;
    std::string text;
  };
  std::vector<std::vector<BadCell>> bad;      ///< per column, at most the first one
  std::vector<std::vector<int>> cell_column;  ///< cell_column[c][row]: 1-based char column
};

/// Parses CSV text (lines starting with '#' and blank lines are skipped; an optional
/// UTF-8 BOM is ignored). Cells are separated by commas, or by semicolons (or tabs) when
/// the header line has those and no comma: such files (decimal-comma locales) may write
/// numbers with a decimal comma ("0,25"), read as 0.25. Throws InputError "SOURCE:LINE:COL:
/// reason" for an empty file, a missing header, duplicate column names, or a row with
/// the wrong number of cells.
CsvTable ParseCsv(std::string_view text, std::string_view source);

/// Reads and parses a CSV file (throws InputError naming the path if it cannot be read).
CsvTable LoadCsv(const std::string& path, std::string_view display_name = "");

}  // namespace hrimpact
