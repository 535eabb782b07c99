// libFuzzer target for the triad log reader (io/triad_import.h) (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadTriadLogBytes(data, size);
  return 0;
}
