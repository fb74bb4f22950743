// Parameter files (TOML): read, write, override by name.
//
// Format (one key per parameter of docs/model.md, SI units; comments carry the units):
//   model = "pmla"
//   contact_law = "hunt-crossley"   # optional (docs/model.md §12): Kh, n, lambda for Kr, br
//   J = 0.04        # [kg m^2] lower arm inertia about the elbow
//   ...
//   [bounds]        # optional: fit bounds, name = [lower, upper]
//   Kr = [100.0, 1e5]
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "hrimpact/core/params.hpp"
#include "hrimpact/util/file_io.hpp"  // WriteFileAtomic

namespace hrimpact {

/// Fit bounds by parameter name [lower, upper] in the parameter's unit.
using ParamBounds = std::map<std::string, std::pair<double, double>, std::less<>>;

/// A parameter file's content.
struct ParamFile {
  ModelParams params;
  ParamBounds bounds;  ///< only those given in the file
};

/// Reads a parameter file. Keys not given keep their defaults. `expected` (if given)
/// must match the file's `model` (or fills it when the file has none). Throws InputError
/// "FILE:LINE:COL: reason" on malformed TOML, unknown keys, wrong types, bad values.
ParamFile LoadParamFile(const std::string& path, std::optional<ModelKind> expected = {});
/// Same, from text (`source_name` is used in messages).
ParamFile ParseParamText(std::string_view text, std::string_view source_name,
                         std::optional<ModelKind> expected = {});

/// Formats a parameter file (TOML) with unit comments; `header` lines become comments.
std::string FormatParamFile(const ModelParams& params, const ParamBounds& bounds = {},
                            std::string_view header = "");

/// Applies "NAME=VALUE" (VALUE a number, optionally with the parameter's unit suffix
/// for lengths). Throws InputError naming `flag` and the reason.
void ApplySetting(ModelParams& params, std::string_view assignment, std::string_view flag);

/// Sets the parameter `name` to `value` (in its unit, ParamInfo::unit), a typed override
/// (a binding's {name: value}): the name must be the model's, and the parameters valid
/// with it (ModelParams::Validate). Throws InputError naming `field`: "FIELD: unknown pmla
/// parameter 'Kx' (expected one of ...)", "FIELD: Kr must be > 0 (got -5)".
void ApplyParam(ModelParams& params, std::string_view name, double value, std::string_view field);

/// The value text of parameter `name` ("20mm", "0.02": ApplySetting's VALUE) in its unit;
/// throws InputError naming `field` (and an unknown name as ApplyParam does).
double ParseParamValue(const ModelParams& params, std::string_view name, std::string_view text,
                       std::string_view field);

}  // namespace hrimpact
