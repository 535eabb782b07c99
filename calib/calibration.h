// calibration.h: a spec in memory, whichever sensor it is for: one gyro, a
// triad, or an IMU (a triad's gyros and an accelerometer triad). What reads
// a spec (accept, compensate, the sheet, the exports, the registry) takes
// this one value, read once (io/calibration_io.h), and the sensor's kind is
// tested where the sensors differ, not by each command on the file.
#pragma once

#include <optional>
#include <string>

#include "calib/imu.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "calib/triad.h"

namespace gyrocal {

struct Calibration {
  Sensor sensor = Sensor::kSingle;
  Spec gyro;                          // kSingle: the gyro's spec
  TriadSpec triad;                    // kTriad, kImu: the gyros
  std::optional<ImuCalibration> imu;  // kImu: the accelerometers, and what compensation needs
  std::string path;                   // the file it was read from (empty: made in memory)

  // The spec that names the unit (model, serial, provenance): the gyro's,
  // or a triad's first gyro's (each gyro carries the unit's).
  const Spec& Identity() const { return sensor == Sensor::kSingle ? gyro : triad.axes[0]; }
  // The gyros: 1 or 3.
  int Gyros() const { return sensor == Sensor::kSingle ? 1 : kTriadAxes; }
};

}  // namespace gyrocal
