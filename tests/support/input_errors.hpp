// The message of an InputError, for tests of what the library refuses and how it says so.
#pragma once

#include <string>

#include "hrimpact/util/error.hpp"

namespace hrimpact::testing {

/// The InputError's message `fn` throws, or "(no error)".
inline std::string ErrorOf(auto&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace hrimpact::testing
