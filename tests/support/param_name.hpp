// A parameterised test's name from its parameter's PrintTo: gtest prints a parameter it
// cannot format as its raw bytes (padding included), which would put bytes that change
// from build to build into the test names.
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace hrimpact::testing {

/// INSTANTIATE_TEST_SUITE_P's name generator: PrintTo(param), which must print only
/// letters, digits and '_'.
struct PrintedName {
  template <class T>
  std::string operator()(const ::testing::TestParamInfo<T>& info) const {
    std::ostringstream os;
    PrintTo(info.param, &os);
    return os.str();
  }
};

}  // namespace hrimpact::testing
