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

// The lab-log readers. The first byte picks how the log is read (its bits:
// 1 a decimal comma with ';' between fields, 2 a --columns map to lab names,
// 4 a --scale of the output, 8 one line before the header); the log is the
// bytes after it. Each reads against a small plan of its own.
void ReadRawLogBytes(const uint8_t* data, size_t size);    // io/log_import.h, one gyro
void ReadTriadLogBytes(const uint8_t* data, size_t size);  // io/triad_import.h
void ReadImuLogBytes(const uint8_t* data, size_t size);    // io/imu_io.h (the whole input is the log)

// A spec read, then exported to Kalibr, MATLAB and JSON and drawn as the
// sheet; each export must parse back (yaml-cpp, nlohmann) with its keys.
void ExportSpecBytes(const uint8_t* data, size_t size);

}  // namespace gyrocal::fuzz
