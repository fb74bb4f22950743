#include "args.hpp"

#include <fmt/format.h>

#include <cstring>

#include "hrimpact/core/error.hpp"
#include "util/message_text.hpp"

namespace hrimpact::py {

std::string Shown(std::string_view s) { return detail::ShownInMessage(s, 200, true); }

std::string ShownMessage(std::string_view message) {
  return detail::ShownInMessage(message, 100000, true);
}

std::string TypeName(const pb::handle& v) { return Py_TYPE(v.ptr())->tp_name; }

void WrongType(std::string_view name, std::string_view what, const pb::handle& v) {
  throw pb::type_error(fmt::format("{}: expected {} (got {})", name, what, TypeName(v)));
}

double Float(const pb::handle& v, std::string_view name) {
  PyObject* o = v.ptr();
  if (PyFloat_Check(o)) return PyFloat_AS_DOUBLE(o);
  const bool is_bool = PyBool_Check(o) || std::strcmp(Py_TYPE(o)->tp_name, "numpy.bool_") == 0;
  if (!is_bool && !PyUnicode_Check(o) && !PyBytes_Check(o) &&
      (PyLong_Check(o) || Py_TYPE(o)->tp_as_number != nullptr)) {
    const double d = PyFloat_AsDouble(o);
    if (!(d == -1.0 && PyErr_Occurred())) return d;
    PyErr_Clear();
  }
  WrongType(name, "a number", v);
}

long long Int(const pb::handle& v, std::string_view name) {
  PyObject* o = v.ptr();
  if (!PyBool_Check(o) && PyIndex_Check(o)) {
    const long long i =
        PyLong_AsLongLong(pb::reinterpret_steal<pb::object>(PyNumber_Index(o)).ptr());
    if (!(i == -1 && PyErr_Occurred())) return i;
    PyErr_Clear();
    throw InputError(fmt::format("{}: {} is out of range", name, pb::repr(v).cast<std::string>()));
  }
  WrongType(name, "an integer", v);
}

bool Bool(const pb::handle& v, std::string_view name) {
  PyObject* o = v.ptr();
  if (PyBool_Check(o)) return o == Py_True;
  if (std::strcmp(Py_TYPE(o)->tp_name, "numpy.bool_") == 0) return PyObject_IsTrue(o) == 1;
  WrongType(name, "True or False", v);
}

std::string Str(const pb::handle& v, std::string_view name) {
  if (!PyUnicode_Check(v.ptr())) WrongType(name, "a str", v);
  Py_ssize_t len = 0;
  const char* c = PyUnicode_AsUTF8AndSize(v.ptr(), &len);
  if (!c) throw pb::error_already_set();  // a lone surrogate: Python's UnicodeEncodeError
  std::string s(c, static_cast<std::size_t>(len));
  if (s.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}: '{}' contains a NUL character", name, Shown(s)));
  return s;
}

std::string Path(const pb::handle& v, std::string_view name) {
  if (!PyUnicode_Check(v.ptr()) && !pb::hasattr(v, "__fspath__"))
    WrongType(name, "a path (str or os.PathLike)", v);
  const pb::object p = pb::module_::import("os").attr("fspath")(v);
  if (!PyUnicode_Check(p.ptr())) WrongType(name, "a path (str or os.PathLike)", v);
  return Str(p, name);
}

double QuantityArg(const pb::handle& v, std::string_view name, Quantity q) {
  if (PyUnicode_Check(v.ptr())) return ParseQuantity(Str(v, name), q, name);
  PyObject* o = v.ptr();
  if (PyFloat_Check(o)) return PyFloat_AS_DOUBLE(o);
  try {
    return Float(v, name);
  } catch (const pb::type_error&) {
    WrongType(name, fmt::format("a number or a str with a unit of {}", QuantityName(q)), v);
  }
}

std::optional<double> OptQuantity(const pb::handle& v, std::string_view name, Quantity q) {
  if (v.is_none()) return std::nullopt;
  return QuantityArg(v, name, q);
}

std::string_view KeyName(const pb::handle& key) {
  Py_ssize_t len = 0;
  const char* c = PyUnicode_AsUTF8AndSize(key.ptr(), &len);
  if (!c) throw pb::error_already_set();
  return {c, static_cast<std::size_t>(len)};
}

void UnexpectedKwarg(std::string_view fn, std::string_view name,
                     std::initializer_list<Names> expected) {
  std::string list;
  for (const auto& group : expected)
    for (std::string_view e : group) list += fmt::format("{}{}", list.empty() ? "" : ", ", e);
  throw pb::type_error(fmt::format(
      "{}() got an unexpected keyword argument '{}' (expected one of {})", fn, Shown(name), list));
}

void CheckSignals() {
  if (PyErr_CheckSignals() != 0) throw pb::error_already_set();
}

}  // namespace hrimpact::py
