// libFuzzer target for the plan reader (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadPlanBytes(data, size);
  return 0;
}
