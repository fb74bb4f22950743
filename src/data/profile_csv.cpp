// Robot motion logs as CSV (hrimpact/data/profile_csv.hpp).
#include "hrimpact/data/profile_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "hrimpact/data/csv.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {

namespace {
ProfileKnots ProfileFromTable(const CsvTable& csv, const ProfileColumns& columns) {
  const std::string v_name = columns.v_column.empty() ? "v" : columns.v_column;
  const bool has_v = !columns.v_column.empty() || csv.Find("v") >= 0;
  // Column() reports a missing column or the first non-numeric cell as FILE:LINE:COL.
  std::vector<double> t = csv.Column(columns.t_column);
  std::vector<double> s = csv.Column(columns.s_column);
  std::vector<double> v;
  if (has_v) v = csv.Column(v_name);
  // A speed scale with no speed column to apply it to is a mistake, not a no-op.
  if (!has_v && columns.v_scale != 1.0)
    throw InputError(fmt::format(
        "{}: v_scale: the profile has no v column to scale (its knot speeds come from t and s)",
        csv.source));
  for (double& x : t) x *= columns.t_scale;
  for (double& x : s) x *= columns.s_scale;
  for (double& x : v) x *= columns.v_scale;
  const KnotProblem p = CheckProfileKnots(t, s, v);
  if (!p.why.empty()) {
    if (csv.rows() == 0) throw InputError(fmt::format("{}:1:1: {}", csv.source, p.why));
    const std::string_view col = p.column == std::string_view("t")   ? columns.t_column
                                 : p.column == std::string_view("s") ? columns.s_column
                                                                     : v_name;
    const std::size_t row = static_cast<std::size_t>(std::max(p.row, 0L));
    const CsvTable::Place at = csv.CellPlace(row, static_cast<std::size_t>(csv.Find(col)));
    throw InputError(fmt::format("{}:{}:{}: {}", csv.source, at.line, at.column, p.why));
  }
  return MakeProfileKnots(std::move(t), std::move(s), std::move(v), csv.source);
}
}  // namespace

ProfileKnots ParseProfileCsv(std::string_view text, std::string_view source_name,
                             const ProfileColumns& columns) {
  return ProfileFromTable(ParseCsv(text, source_name), columns);
}

ProfileKnots LoadProfileCsv(const std::string& path, const ProfileColumns& columns) {
  return ProfileFromTable(LoadCsv(path), columns);
}

}  // namespace hrimpact
