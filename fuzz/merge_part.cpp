// libFuzzer target: see hrimpact::fuzz::MergePart in fuzz/targets.hpp for the input format
// and the contract checked.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hrimpact::fuzz::MergePart(data, size);
}
