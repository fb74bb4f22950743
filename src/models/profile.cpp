// Profile motions (docs/model.md §9.3): knots from vectors or a CSV, validated.
#include <fmt/format.h>

#include <cmath>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/data/csv.hpp"

namespace hrimpact {
namespace {

// §9.3's knot speeds without a `v` column: one-sided differences at the ends, central
// (over the two neighbours) inside.
std::vector<double> FiniteDifferenceSpeeds(const std::vector<double>& t,
                                           const std::vector<double>& s) {
  const std::size_t n = t.size();
  std::vector<double> v(n);
  v[0] = (s[1] - s[0]) / (t[1] - t[0]);
  v[n - 1] = (s[n - 1] - s[n - 2]) / (t[n - 1] - t[n - 2]);
  for (std::size_t i = 1; i + 1 < n; ++i) v[i] = (s[i + 1] - s[i - 1]) / (t[i + 1] - t[i - 1]);
  return v;
}

// The first problem of the knots, as (row index, column name, reason); row -1: none.
struct KnotProblem {
  long row = -1;
  const char* column = "t";
  std::string why;
};

KnotProblem CheckKnots(const std::vector<double>& t, const std::vector<double>& s,
                       const std::vector<double>& v) {
  KnotProblem p;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const long r = static_cast<long>(i);
    if (!std::isfinite(t[i])) return {r, "t", fmt::format("t is not finite ({})", t[i])};
    if (!std::isfinite(s[i])) return {r, "s", fmt::format("s is not finite ({})", s[i])};
    if (!v.empty() && !std::isfinite(v[i]))
      return {r, "v", fmt::format("v is not finite ({})", v[i])};
    // No simulation window reaches beyond kMaxEndTime: refused at the knot, not later
    // as a window the engine cannot run.
    if (t[i] > kMaxEndTime)
      return {r, "t",
              fmt::format("t = {:g} s is beyond the longest profile, {:g} s", t[i], kMaxEndTime)};
    if (i == 0 && t[0] != 0)
      return {0, "t", fmt::format("the profile must start at t = 0 (got {})", t[0])};
    if (i == 0 && s[0] != 0)
      return {0, "s", fmt::format("the profile must start at s = 0, the contact (got {})", s[0])};
    if (i > 0 && !(t[i] > t[i - 1]))
      return {r, "t",
              fmt::format("times must be strictly increasing (t = {} after {})", t[i], t[i - 1])};
    // Physical plausibility: beyond these a log is a unit slip or corrupt, not a robot.
    if (std::abs(s[i]) > kMaxStopDepth)
      return {r, "s",
              fmt::format("s = {:g} m is implausible (|s| at most {:g} m)", s[i], kMaxStopDepth)};
    if (!v.empty() && std::abs(v[i]) > kMaxSpeed)
      return {r, "v",
              fmt::format("v = {:g} m/s is implausible (|v| at most {:g} m/s)", v[i], kMaxSpeed)};
    if (i > 0 && t[i] - t[i - 1] < kMinKnotSpacing)
      return {r, "t",
              fmt::format("knot spacing {:g} s is below {:g} s", t[i] - t[i - 1], kMinKnotSpacing)};
    if (i > 0 && std::abs(s[i] - s[i - 1]) > kMaxSpeed * (t[i] - t[i - 1]))
      return {r, "s",
              fmt::format("the robot would move at {:.4g} m/s from the row before (at most {:g} "
                          "m/s)",
                          (s[i] - s[i - 1]) / (t[i] - t[i - 1]), kMaxSpeed)};
  }
  if (t.size() < 2)
    return {static_cast<long>(t.size()) - 1, "t",
            fmt::format("a profile needs at least 2 rows (got {})", t.size())};
  return p;
}

}  // namespace

ProfileKnots MakeProfileKnots(std::vector<double> t, std::vector<double> s, std::vector<double> v,
                              std::string_view what) {
  if (s.size() != t.size() || (!v.empty() && v.size() != t.size()))
    throw InputError(fmt::format("{}: t, s and v must have the same length ({}, {}, {})", what,
                                 t.size(), s.size(), v.size()));
  const KnotProblem p = CheckKnots(t, s, v);
  if (p.row >= 0 || !p.why.empty())
    throw InputError(fmt::format("{}: row {}: {}", what, std::max(p.row, 0L) + 1, p.why));
  ProfileKnots k;
  k.v_given = !v.empty();
  k.v = k.v_given ? std::move(v) : FiniteDifferenceSpeeds(t, s);
  k.t = std::move(t);
  k.s = std::move(s);
  return k;
}

std::string ProfileKnotsProblem(const ProfileKnots& k) {
  if (k.s.size() != k.t.size() || k.v.size() != k.t.size())
    return fmt::format("t, s and v must have the same length ({}, {}, {})", k.t.size(), k.s.size(),
                       k.v.size());
  const KnotProblem p = CheckKnots(k.t, k.s, k.v);
  if (p.row < 0 && p.why.empty()) return {};
  return fmt::format("row {}: {}", std::max(p.row, 0L) + 1, p.why);
}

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
  const KnotProblem p = CheckKnots(t, s, v);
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
