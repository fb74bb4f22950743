#include "common.hpp"

#include <fmt/format.h>

#include "args.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {
PyObject* g_input_error = nullptr;
PyObject* g_simulation_error = nullptr;
std::string g_iso_data;
}  // namespace

void RegisterErrors(pb::module_& m) {
  static pb::exception<InputError> input(m, "InputError", PyExc_ValueError);
  static pb::exception<std::domain_error> simulation(m, "SimulationError", PyExc_RuntimeError);
  g_input_error = input.ptr();
  g_simulation_error = simulation.ptr();
  input.doc() =
      "Bad input (a file, a field, an argument). The message is the library's one line and "
      "names the place, e.g. 'p.toml:3:1: unknown parameter ...'.";
  simulation.doc() =
      "A simulation failed numerically. `status` is the library's status name "
      "(too_many_steps, step_underflow, non_finite, too_many_switches).";
  pb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      // Every byte a message echoes (a value, a file's text) shown escaped: no terminal
      // control reaches the user.
      PyErr_SetString(g_input_error, ShownMessage(e.what()).c_str());
    }
  });
}

void RaiseSimulationError(SimStatus status, const std::string& message) {
  const std::string text =
      fmt::format("simulation failed ({}): {}", SimStatusName(status), ShownMessage(message));
  pb::object err = pb::reinterpret_borrow<pb::object>(g_simulation_error)(text);
  err.attr("status") = std::string(SimStatusName(status));
  PyErr_SetObject(g_simulation_error, err.ptr());
  throw pb::error_already_set();
}

void ThrowIfFailed(const SimResult& res) {
  if (res.status == SimStatus::kOk) return;
  if (res.status == SimStatus::kInvalidInput) throw InputError(res.message);
  RaiseSimulationError(res.status, res.message);
}

pb::object JsonToPy(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
      return pb::none();
    case T::boolean:
      return pb::bool_(j.get<bool>());
    case T::number_integer:
      return pb::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return pb::int_(j.get<std::uint64_t>());
    case T::number_float:
      return pb::float_(j.get<double>());
    case T::string:
      return pb::str(j.get_ref<const std::string&>());
    case T::array: {
      pb::list out(j.size());
      for (std::size_t i = 0; i < j.size(); ++i) out[i] = JsonToPy(j[i]);
      return out;
    }
    case T::object: {
      pb::dict out;
      for (const auto& [k, v] : j.items()) out[pb::str(k)] = JsonToPy(v);
      return out;
    }
    default:
      return pb::none();
  }
}

ModelKind ModelArg(const std::string& model) {
  if (auto k = ParseModelKind(model)) return *k;
  throw InputError(fmt::format("model: unknown model '{}' (expected pmla or human)", Shown(model)));
}

Contact ContactArg(const std::string& contact) {
  if (auto c = ParseContact(contact)) return *c;
  throw InputError(fmt::format(
      "contact: unknown contact law '{}' (expected bilateral or unilateral)", Shown(contact)));
}

ModelParams ParamsArg(ModelKind kind, const pb::handle& params, std::optional<ContactLaw> law) {
  ModelParams p(kind, law.value_or(ContactLaw::kKelvinVoigt));
  if (params.is_none()) return p;
  if (PyDict_Check(params.ptr())) {
    for (const auto& [key, value] : pb::reinterpret_borrow<pb::dict>(params)) {
      const std::string name = Str(key, "params: a parameter name");
      const std::string field = fmt::format("params['{}']", Shown(name));
      // A number in the parameter's unit, or a str with a unit ("12cm"), as --set takes it.
      const double v = PyUnicode_Check(value.ptr())
                           ? ParseParamValue(p, name, Str(value, field), "params")
                           : [&] {
                               try {
                                 return Float(value, field);
                               } catch (const pb::type_error&) {
                                 WrongType(field, "a number or a str with a unit", value);
                               }
                             }();
      ApplyParam(p, name, v, "params");
    }
    return p;
  }
  if (!PyUnicode_Check(params.ptr()) && !pb::hasattr(params, "__fspath__"))
    WrongType("params", "None, a parameter file path or a dict name -> value", params);
  p = LoadParamFile(Path(params, "params"), kind).params;
  if (law) p.set_contact_law(*law);  // as the CLI's --contact-law over --params
  return p;
}

std::string PathArg(const pb::handle& path) { return Path(path, "path"); }

std::string DefaultIsoData() { return g_iso_data.empty() ? DefaultIsoDataPath() : g_iso_data; }
void SetDefaultIsoData(const std::string& path) { g_iso_data = path; }

}  // namespace hrimpact::py
