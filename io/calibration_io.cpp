#include "io/calibration_io.h"

#include <yaml-cpp/yaml.h>

#include "calib/error.h"
#include "io/imu_io.h"
#include "io/triad_spec_io.h"
#include "io/yaml_util.h"

namespace gyrocal {

Calibration ReadCalibration(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_spec", kSpecMajorVersion, path);
  const std::string sensor = ReadSensorKind(root, path);
  Calibration c;
  c.path = path;
  if (sensor == "single") {
    c.gyro = SpecFromYaml(root, path);
    return c;
  }
  if (sensor != "triad")
    throw Error(path, LineOf(root["sensor"]),
                "'sensor: " + sensor + "' names no spec: an IMU's spec says 'sensor: triad' and has 'accelerometer' "
                "and 'imu_session' sections");
  c.sensor = Sensor::kTriad;
  c.triad = TriadSpecFromYaml(root, path);
  if (root["accelerometer"] || root["imu_session"]) {
    const char* missing = root["accelerometer"] ? "imu_session" : "accelerometer";
    if (!IsImuSpecTree(root))
      throw Error(path, LineOf(root[root["accelerometer"] ? "accelerometer" : "imu_session"]),
                  std::string("an IMU's spec has both 'accelerometer' and 'imu_session' sections: '") + missing +
                      "' is missing (a file cut short?)");
    c.sensor = Sensor::kImu;
    c.imu = ImuCalibrationFromYaml(root, path, c.triad);
  }
  return c;
}

TriadSpec GyrosAsTriad(const Calibration& c) {
  if (c.sensor != Sensor::kSingle) return c.triad;
  TriadSpec t = SameGyroTriad(c.gyro);
  t.path = c.path;
  return t;
}

TriadSpec ReadTriadOrGyroSpec(const std::string& path) { return GyrosAsTriad(ReadCalibration(path)); }

const Spec& OneGyroSpec(const Calibration& c, const std::string& why_not) {
  if (c.sensor != Sensor::kSingle)
    throw Error(c.path, 0, std::string(c.sensor == Sensor::kImu ? "an IMU's" : "a triad's") + " spec: " + why_not);
  return c.gyro;
}

nlohmann::ordered_json CalibrationToJson(const Calibration& c) {
  return c.sensor == Sensor::kSingle ? SpecToJson(c.gyro) : TriadSpecToJson(c.triad);
}

void WriteCalibration(const Calibration& c, const std::string& path, SpecFormat format) {
  if (c.sensor == Sensor::kSingle)
    WriteSpec(c.gyro, path, format);
  else
    WriteTriadSpec(c.triad, path, format);
}

}  // namespace gyrocal
