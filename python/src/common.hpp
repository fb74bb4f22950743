// Shared pieces of the Python binding: the exceptions, JSON -> Python conversion, and the
// mapping of keyword arguments to library values. No physics and no checks of their own:
// values go to the library, which validates them and names what is wrong.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::py {

namespace pb = pybind11;

/// One read-only attribute of a bound struct: its name, the member and the docstring
/// (with the unit).
template <class T, class M>
struct Field {
  const char* name;
  M T::*member;
  const char* doc;
};
/// Adds the fields of a table as read-only attributes of `cls`.
template <class Class, class T, class M, std::size_t N>
Class& DefFields(Class& cls, const Field<T, M> (&fields)[N]) {
  for (const auto& f : fields) cls.def_readonly(f.name, f.member, f.doc);
  return cls;
}

/// Adds read-only attributes without a docstring to `cls`: name, member, name, member, ...
/// (members of any type: one bin-packed table instead of a chain of def_readonly calls).
template <class Class>
Class& DefReadonly(Class& cls) {
  return cls;
}
template <class Class, class M, class... Rest>
Class& DefReadonly(Class& cls, const char* name, M member, Rest... rest) {
  cls.def_readonly(name, member);
  return DefReadonly(cls, rest...);
}

/// Registers hrimpact.InputError (a ValueError) and hrimpact.SimulationError (a
/// RuntimeError with a `status` attribute) and the translation of the library's
/// InputError into the first.
void RegisterErrors(pb::module_& m);

/// Raises hrimpact.SimulationError "simulation failed (STATUS): message".
[[noreturn]] void RaiseSimulationError(SimStatus status, const std::string& message);
/// InputError for kInvalidInput, SimulationError for any other failure; nothing for kOk.
void ThrowIfFailed(const SimResult& res);

/// A JSON value as the equivalent Python object (dict, list, float, int, str, None).
pb::object JsonToPy(const nlohmann::json& j);

/// "pmla" / "human"; InputError naming `what` otherwise.
ModelKind ModelArg(const std::string& model);
/// "bilateral" / "unilateral"; InputError otherwise.
Contact ContactArg(const std::string& contact);

/// The model's parameters: the defaults (None), a parameter file (str or os.PathLike),
/// or the defaults overridden by a dict name -> value (a number in the parameter's unit,
/// or a str with a unit suffix as `--set` takes it), each through ApplyParam. `law`
/// (contact_law=): the tissue law, set before the dict's names and over a file's own.
ModelParams ParamsArg(ModelKind kind, const pb::handle& params,
                      std::optional<ContactLaw> law = std::nullopt);

/// A filesystem path given as str or os.PathLike.
std::string PathArg(const pb::handle& path);

/// The path of the bundled ISO data file (the package's copy when installed).
std::string DefaultIsoData();
void SetDefaultIsoData(const std::string& path);

}  // namespace hrimpact::py
