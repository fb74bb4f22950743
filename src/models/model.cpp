// Model: validated parameters and the engine's derived constants (docs/model.md §3, §4).
#include "hrimpact/core/model.hpp"

#include "hrimpact/core/error.hpp"

namespace hrimpact {

Model::Model(const ModelParams& params) : params_(params) {
  if (std::string why = params.Validate(); !why.empty()) throw InputError(why);
  if (params.kind() == ModelKind::kPmla)
    constants_ = detail::DerivePmla(params.pmla(), params.contact_law());
  else
    constants_ = detail::DeriveHuman(params.human(), params.contact_law());
}

}  // namespace hrimpact
