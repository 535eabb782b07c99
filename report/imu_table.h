// imu_table.h: an IMU session's fit as console tables (the poses and
// rotations found, the accelerometers, each gyro, the angles).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "calib/imu_spec.h"

namespace gyrocal {

// From the spec's own tree (io/imu_io.h ImuSpecToJson) and the fit.
std::string ImuTable(const nlohmann::ordered_json& spec, const ImuFit& fit);

}  // namespace gyrocal
