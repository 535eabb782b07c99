// A spec of any sensor read by one reader (io/calibration_io.h) and each
// command's work chosen by the spec's sensor in the library: compensate
// refuses a plan of another sensor whichever the spec, and writes nothing;
// a spec of a sensor a command does not take is named, not half-read.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include <regex>
#include <string>

#include "calib/calibration.h"
#include "gyrocal_runner.h"
#include "io/calibration_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::ReadText;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kGyroSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kGyroPlan = kSource + "/testplans/six_position.yaml";
const std::string kTriadPlan = kSource + "/testplans/mems_imu_acceptance.yaml";
const std::string kImuPlan = kSource + "/testplans/imu_free_rotation.yaml";
const std::string kHandSession = kSource + "/data/imu/hand_session.csv";
const std::string kPrevious = "a previous output\n";

class SpecDispatch : public ::testing::Test {
 protected:
  std::string TriadSpec() {
    return dir_.Write("triad.yaml", "gyrocal_spec: 1\nsensor: triad\ngyro: {model: MEMS-IMU}\nT_ref_C: 25\naxes:\n"
                                    "  x:\n    parameters: {eps_K_ppm: 300, bias_deg_h: 288}\n"
                                    "  y:\n    parameters: {eps_K_ppm: -250, bias_deg_h: -150, ia_Z_mrad: 3.0}\n"
                                    "  z:\n    parameters: {eps_K_ppm: 400, bias_deg_h: 40, ia_X_mrad: -2.5}\n");
  }
  std::string ImuSpec() {
    const testing::Result r =
        Gyrocal("fit --plan " + kImuPlan + " --data " + kHandSession + " --out " + dir_.File("imu.yaml"), dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return dir_.File("imu.yaml");
  }
  // compensate with spec, data and plan: refused naming the plan and `part`,
  // and the previous output left as it was.
  void ExpectPlanRefused(const std::string& spec, const std::string& data, const std::string& plan,
                         const std::string& part) {
    const std::string out = dir_.Write("out.csv", kPrevious);
    const testing::Result r =
        Gyrocal("compensate --spec " + spec + " --data " + data + " --plan " + plan + " --out " + out, dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(plan + ": " + part), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(out), kPrevious);
  }
  TempDir dir_;
};

TEST_F(SpecDispatch, CompensateRefusesAPlanOfAnotherSensorWhicheverTheSpec) {
  const std::string gyro_data = dir_.Write("g.csv", "time_s,rate_deg_h\n0,10\n0.01,11\n");
  const std::string triad_data =
      dir_.Write("t.csv", "time_s,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s\n0,0.1,0.2,0.3\n0.01,0.1,0.2,0.3\n");
  // One gyro's spec with a triad's plan: the stations' mounts are the
  // unit's axes, not the gyro's case frame; its specific force would be
  // another gyro's.
  ExpectPlanRefused(kGyroSpec, gyro_data, kTriadPlan, "one gyro's spec needs one gyro's plan");
  ExpectPlanRefused(TriadSpec(), triad_data, kGyroPlan, "a triad's spec needs a triad's plan");
  // An IMU's accelerometers give the specific force: a plan was dropped
  // unread before.
  ExpectPlanRefused(ImuSpec(), kHandSession, kTriadPlan, "an IMU's compensation takes no plan");
}

TEST_F(SpecDispatch, EachSensorsSpecIsReadAsItsOwn) {
  EXPECT_EQ(ReadCalibration(kGyroSpec).sensor, Sensor::kSingle);
  const Calibration triad = ReadCalibration(TriadSpec());
  EXPECT_EQ(triad.sensor, Sensor::kTriad);
  EXPECT_EQ(triad.Gyros(), 3);
  EXPECT_EQ(triad.triad.axes[2].Param("eps_K_ppm").value, 400.0);
  const Calibration imu = ReadCalibration(ImuSpec());
  ASSERT_EQ(imu.sensor, Sensor::kImu);
  ASSERT_TRUE(imu.imu.has_value());
  // The hand session logs counts: each accelerometer's scale as the file
  // writes it, and the gyros the triad's own.
  EXPECT_EQ(imu.imu->acc_unit, AccelUnit::kCounts);
  const YAML::Node axes = YAML::LoadFile(imu.path)["accelerometer"]["axes"];
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(imu.imu->accel[i], axes[kTriadAxisNames[i]]["parameters"]["scale_factor"]["value"].as<double>()) << i;
  EXPECT_EQ(imu.imu->gyro[0], imu.triad.axes[0].Param("eps_K_ppm").value);
}

// simulate takes one gyro's spec alone with one gyro's plan: a triad's or
// an IMU's is named as such. plan design takes it for a triad's design, and
// names a single gyro's limit against it, by the limits' line.
TEST_F(SpecDispatch, ATriadsOrAnImusSpecWhereOneGyrosIsWantedIsNamed) {
  const std::string limits = kSource + "/testplans/limits_fog_acceptance.yaml";
  for (const std::string& spec : {TriadSpec(), ImuSpec()}) {
    testing::Result r = Gyrocal("plan design --spec " + spec + " --limits " + limits + " --budget-h 1 --out " +
                                    dir_.File("p.yaml"),
                                dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(limits + ":7: limit 'eps_K_ppm' names a single gyro's quantity"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("p.yaml")));
    r = Gyrocal("simulate --spec " + spec + " --plan " + kGyroPlan + " --out " + dir_.File("s.csv"), dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("needs a triad's plan"), std::string::npos) << r.err;
  }
}

// A spec damaged the ways files are: refused by every command that reads
// it, naming the file, the line and the section, and nothing written.
TEST_F(SpecDispatch, ADamagedTriadOrImuSpecIsRefusedByName) {
  const std::string imu = ReadText(ImuSpec());
  const auto edited = [&](const std::string& name, const std::string& text, const std::string& pattern,
                          const std::string& with) {
    const std::string out = std::regex_replace(text, std::regex(pattern), with, std::regex_constants::format_first_only);
    EXPECT_NE(out, text) << pattern;
    return dir_.Write(name, out);
  };
  const auto refused = [&](const std::string& spec, const std::string& part) {
    const std::string out = dir_.Write("out.csv", kPrevious);
    for (const std::string& cmd :
         {"compensate --spec " + spec + " --data " + kHandSession + " --out " + out,
          "export --spec " + spec + " --to json --out " + out, "report --spec " + spec + " --out " + out}) {
      const testing::Result r = Gyrocal(cmd, dir_);
      EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find(spec + ":"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(part), std::string::npos) << cmd << "\n" << r.err;
      EXPECT_EQ(ReadText(out), kPrevious) << cmd;
    }
  };
  // Its sensor line lost: every gyro term read as zero, a PASS (before).
  refused(edited("nosensor.yaml", ReadText(TriadSpec()), "sensor: triad\n", ""), "'axes' is a section of a triad's");
  refused(dir_.Write("nosession.yaml", imu.substr(0, imu.find("\nimu_session:") + 1)), "'imu_session' is missing");
  // Scale 0 compensated to inf in every row, a negative one flipped an axis.
  const std::string accel_x_scale = "(\naccelerometer:(?:\n[^\n]*){6}\n +value: )[^\n]+";
  refused(edited("sf0.yaml", imu, accel_x_scale, "$010"),
          "'accelerometer.axes.x.parameters.scale_factor'");
  refused(edited("sfneg.yaml", imu, accel_x_scale, "$01-1674.05"),
          "'accelerometer.axes.x.parameters.scale_factor'");
  refused(edited("nominal0.yaml", imu, "rate_nominal_per_deg_s: [^\n]+", "rate_nominal_per_deg_s: 0"),
          "'imu_session.rate_nominal_per_deg_s'");
  refused(edited("unit.yaml", imu, "unit: counts\n  frame", "unit: furlongs\n  frame"), "'furlongs': not m_s2, g or counts");
  // yaml-cpp's "invalid node" before, without file or line.
  refused(edited("noz.yaml", imu, "\n    z:\n      parameters:\n        scale_factor:", "\n    w:\n      parameters:\n        scale_factor:"),
          "'accelerometer.axes' has no 'z'");
}

// An IMU's plan given where a table's plan is wanted is named as such, not
// by its first key another plan lacks.
TEST_F(SpecDispatch, AnImusPlanWhereATablesIsWantedIsNamed) {
  const testing::Result r =
      Gyrocal("simulate --spec " + TriadSpec() + " --plan " + kImuPlan + " --out " + dir_.File("s.csv"), dir_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("an IMU plan (sensor: imu) is for gyrocal fit and plan check"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gyrocal
