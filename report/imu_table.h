// imu_table.h: an IMU session's fit as console tables (the poses and
// rotations found, the accelerometers, each gyro, the angles).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "calib/imu_spec.h"
#include "estimators/imu_plan_check.h"

namespace gyrocal {

// From the spec's own tree (io/imu_io.h ImuSpecToJson) and the fit.
std::string ImuTable(const nlohmann::ordered_json& spec, const ImuFit& fit);

// The session as an SVG: the rates' magnitude (deg/s, at the nominal scale)
// and the specific force's against time, each pose a shaded band labelled
// with its number, each turn left out of the fit marked.
std::string ImuSessionSvg(const ImuFit& fit, const ImuSamples& samples);

// The sigmas an IMU plan leads to expect: a table at the plan's number of
// poses, then one line per number of poses tried.
std::string ImuPlanCheckTable(const ImuPlanCheck& check, const ImuPlan& plan);

// The same check as a tree, keyed as the table's rows are (at_plan, by_poses,
// acc_noise_m_s2): `plan check --format json` prints it, Python returns it.
nlohmann::ordered_json ImuPlanCheckJson(const ImuPlanCheck& check);

}  // namespace gyrocal
