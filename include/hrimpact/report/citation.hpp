// The paper whose models hrimpact implements, as every output that names its source cites it.
#pragma once

#include <string_view>

namespace hrimpact {

/// P. Uršič, B. Povše, B. Zupančič, T. Bajd, "Modelling the human-robot impact", Ventil
/// (2010); Slovenian title "Modeliranje trka med robotom in človekom". CITATION.cff too.
inline constexpr std::string_view kSourcePaper =
    "P. Uršič, B. Povše, B. Zupančič, T. Bajd, \"Modelling the human-robot impact\", "
    "Ventil (2010)";

}  // namespace hrimpact
