// calibration_io.h: any spec file (docs/formats.md), one gyro's, a triad's
// or an IMU's, read into the one in-memory value (calib/calibration.h) with
// a single parse, and written back by the writer of its sensor.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "calib/calibration.h"
#include "io/spec_io.h"

namespace gyrocal {

// Throws Error(file, line, what): a file that is not a spec, of a version
// or `sensor` gyrocal does not read, or whose sections do not read. An IMU's
// spec is a triad's (`sensor: triad`) with `accelerometer` and
// `imu_session` sections.
Calibration ReadCalibration(const std::string& path);

// The gyros as a triad: a triad's or an IMU's own, or one gyro's spec taken
// for all three (a nominal for a triad's plan).
TriadSpec GyrosAsTriad(const Calibration& calibration);
TriadSpec ReadTriadOrGyroSpec(const std::string& path);  // GyrosAsTriad(ReadCalibration(path))

// A one-gyro calibration's spec, for what takes no other; else Error
// naming the file and saying `why_not` (what the spec would need).
const Spec& OneGyroSpec(const Calibration& calibration, const std::string& why_not);

// As the sensor's writer writes it (an IMU's extra sections carried through).
nlohmann::ordered_json CalibrationToJson(const Calibration& calibration);
void WriteCalibration(const Calibration& calibration, const std::string& path, SpecFormat format);

}  // namespace gyrocal
