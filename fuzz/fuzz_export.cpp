// libFuzzer target for the exporters on a fuzzed spec, report/export.h (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ExportSpecBytes(data, size);
  return 0;
}
