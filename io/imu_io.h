// imu_io.h: an IMU session's files (docs/imu.md): the plan (sensor: imu),
// the log, and the spec (a triad's spec for the gyros, plus the
// accelerometers and the session).
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <string>

#include "calib/imu.h"
#include "calib/imu_spec.h"
#include "io/spec_io.h"

namespace gyrocal {

// True when the YAML file's `sensor` is imu (false for any other file).
bool IsImuPlanFile(const std::string& path);
ImuPlan ReadImuPlan(const std::string& path);

// The log: time_s, acc_x_<u> .. acc_z_<u> (u = m_s2, g or counts) and
// rate_x_<u> .. rate_z_<u> (u = deg_s, rad_s, deg_h or counts). Throws Error
// naming file, line and column; time must increase.
ImuSamples ReadImuSamples(const std::string& path);
// The same columns written (tests, the demo and the benchmark's sessions).
void WriteImuSamples(const ImuSamples& s, const std::string& path);

struct ImuSpecInfo {
  std::string plan_path, data_path, data_sha256, command, time_utc, model, serial;
  int64_t rows = 0;                  // the log's samples
  std::string gyrocal_version;       // the program's, for the record (and the registry's re-judging rule)
  std::string test_date;             // as --test-date gave it; empty: the fit's date stands in (fleet)
  std::string lot;                   // fit --db D --lot L: the unit's lot; empty: none given
};
nlohmann::ordered_json ImuSpecToJson(const ImuFit& fit, const ImuPlan& plan, const ImuSpecInfo& info);
void WriteImuSpec(const ImuFit& fit, const ImuPlan& plan, const ImuSpecInfo& info, const std::string& path,
                  SpecFormat format);

// True when a spec's parsed tree is an IMU's (it has `accelerometer` and
// `imu_session`); io/calibration_io.h reads any spec file.
bool IsImuSpecTree(const YAML::Node& root);
// A written IMU spec's calibration (for compensation) from its tree and its
// gyros (TriadSpecFromYaml of the same tree).
ImuCalibration ImuCalibrationFromYaml(const YAML::Node& root, const std::string& path, const TriadSpec& gyros);

// An IMU log compensated with a calibration into out_path (atomically):
// time_s, acc_x_m_s2.., rate_x_deg_s.. in the accelerometers' frame. Throws
// Error when the log's units are not the calibration's. Returns the rows.
int64_t CompensateImuCsv(const ImuCalibration& cal, const std::string& data_path, const std::string& out_path);

}  // namespace gyrocal
