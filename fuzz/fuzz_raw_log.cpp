// libFuzzer target for the raw-log importer (io/log_import.h) (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadRawLogBytes(data, size);
  return 0;
}
