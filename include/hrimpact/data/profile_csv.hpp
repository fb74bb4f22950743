// Robot motion logs as CSV: a profile motion's knots (docs/model.md §9.3) read from a
// table, each problem named by its file:line:col.
#pragma once

#include <string>
#include <string_view>

#include "hrimpact/core/motion.hpp"

namespace hrimpact {

/// How a profile CSV's columns map onto t, s, v (like a campaign's channels): the column
/// names and the factors to SI (e.g. s in mm: s_scale = 1e-3). v_column empty: look for
/// a column "v" and use it when present.
struct ProfileColumns {
  std::string t_column = "t", s_column = "s", v_column;
  double t_scale = 1.0, s_scale = 1.0, v_scale = 1.0;
};

/// Reads a profile CSV (header row naming the columns). Throws InputError
/// "FILE:LINE:COL: reason" on a missing column, a malformed or non-finite number,
/// non-increasing t, t_0 != 0, s_0 != 0, a knot beyond kMaxEndTime or fewer than 2 rows;
/// "FILE: v_scale: ..." for a v_scale other than 1 without a v column.
ProfileKnots LoadProfileCsv(const std::string& path, const ProfileColumns& columns = {});
/// Same, from text; `source_name` is used as FILE in the messages.
ProfileKnots ParseProfileCsv(std::string_view text, std::string_view source_name,
                             const ProfileColumns& columns = {});

}  // namespace hrimpact
