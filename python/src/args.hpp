// Keyword arguments to typed values: each conversion names the argument it reads, and a
// wrong type is a TypeError, a wrong value the library's InputError (hrimpact.InputError).
// No physics and no range checks here: the library checks the values it is given.
#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hrimpact/core/units.hpp"

namespace hrimpact::py {

namespace pb = pybind11;

/// `s` as it may appear in a one-line message: control bytes (NUL, ESC, newlines, ...)
/// escaped (\x1b, \n), long text cut.
std::string Shown(std::string_view s);
/// A whole message so (the library's text, which may quote a file's or a value's bytes).
std::string ShownMessage(std::string_view message);

/// The Python type's name of a value ("list", "NoneType").
std::string TypeName(const pb::handle& v);

/// Raises TypeError "NAME: expected WHAT (got TYPE)".
[[noreturn]] void WrongType(std::string_view name, std::string_view what, const pb::handle& v);

/// A real number: an int, a float or anything with __float__ but not __index__ (numpy
/// scalars); not a bool or a str. TypeError naming `name` otherwise.
double Float(const pb::handle& v, std::string_view name);
/// An integer (int or numpy integer; not a bool); TypeError naming `name` otherwise.
long long Int(const pb::handle& v, std::string_view name);
/// True or False (or a numpy bool); TypeError naming `name` otherwise.
bool Bool(const pb::handle& v, std::string_view name);
/// A str (its full UTF-8 text, NUL characters included, refused by InputError naming the
/// whole value: a C string would end there); TypeError naming `name` otherwise.
std::string Str(const pb::handle& v, std::string_view name);
/// A path: a str or os.PathLike (NUL refused as Str).
std::string Path(const pb::handle& v, std::string_view name);

/// A quantity in SI units: a number, or a str with a unit of `q` ("20mm", "10ms") read by
/// the library's ParseQuantity. TypeError naming `name` for another type.
double QuantityArg(const pb::handle& v, std::string_view name, Quantity q);
/// None: not given.
std::optional<double> OptQuantity(const pb::handle& v, std::string_view name, Quantity q);

/// The keyword's name (a str: Python makes every keyword one).
std::string_view KeyName(const pb::handle& key);

/// Raises TypeError "FN() got an unexpected keyword argument 'NAME' (expected one of
/// A, B, ...)".
using Names = std::span<const std::string_view>;
[[noreturn]] void UnexpectedKwarg(std::string_view fn, std::string_view name,
                                  std::initializer_list<Names> expected);

/// Calls Python's signal handlers while the call runs without the GIL: a pending Ctrl-C
/// raises KeyboardInterrupt (pb::error_already_set) here.
void CheckSignals();

}  // namespace hrimpact::py
