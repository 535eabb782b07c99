// libFuzzer target for the spec reader (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadSpecBytes(data, size);
  return 0;
}
