// The driver's two steppers by SimOptions::method (private header): the one place that
// maps a Method to its stepper.
#pragma once

#include <cstddef>

#include "engine/dop853.hpp"
#include "engine/dopri5.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// f.template operator()<St>() with St the stepper `method` names (Dopri5, Dop853).
template <class F>
decltype(auto) WithStepper(Method method, F&& f) {
  if (method == Method::kDop853) return f.template operator()<Dop853>();
  return f.template operator()<Dopri5>();
}

}  // namespace hrimpact::detail
