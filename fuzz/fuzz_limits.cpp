// libFuzzer target for the limits reader (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadLimitsBytes(data, size);
  return 0;
}
