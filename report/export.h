// export.h: a spec in the formats of other tools (Kalibr, MATLAB, JSON).
#pragma once

#include <optional>
#include <string>

#include "calib/spec.h"

namespace gyrocal {

enum class ExportFormat { kKalibr, kMatlab, kJson };

struct ExportOptions {
  std::optional<double> update_rate_hz;  // Kalibr's update_rate (the spec does not hold it)
  std::string rostopic = "/imu0";
  // Kalibr's imu.yaml also needs the accelerometer's noise (not part of a gyro
  // spec): written when given, else the file says to add them.
  std::optional<double> accel_noise_density;  // m/s^2/sqrt(Hz)
  std::optional<double> accel_random_walk;    // m/s^3/sqrt(Hz)
  // An undetermined K: Kalibr's random walk from its upper bound (with a
  // comment), unless strict, which refuses as for any undetermined value.
  bool strict = false;
};

// Throws Error naming the spec key when the target needs a value the spec
// does not hold (undetermined), or a required option is missing.
std::string ExportSpec(const Spec& spec, const std::string& spec_path, ExportFormat format,
                       const ExportOptions& options);

}  // namespace gyrocal
