// harness.h: one entry per reader, shared by the libFuzzer targets and the
// regression test that replays the inputs fuzzing found. A reader may throw
// gyrocal::Error (a clear message for bad input); anything else escaping,
// a crash, a hang or an unbounded allocation is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gyrocal::fuzz {

// Writes the bytes to a scratch file (the readers take paths) and reads it.
void ReadCsvBytes(const uint8_t* data, size_t size);
void ReadPlanBytes(const uint8_t* data, size_t size);
void ReadSpecBytes(const uint8_t* data, size_t size);
void ReadLimitsBytes(const uint8_t* data, size_t size);

}  // namespace gyrocal::fuzz
