// Exports: every unit conversion against hand-computed values.
#include <Eigen/LU>

#include "report/export.h"
#include "calib/model.h"
#include "calib/units.h"
#include "report/rounding.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "io/number.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

Spec Sample() {
  Spec s;
  s.gyro_model = "FOG";
  s.gyro_serial = "SN7";
  s.Param("bias_deg_h").value = 6.0;
  s.Param("eps_K_ppm").value = 2000;
  s.Param("eps_K_T1_ppm_per_C").value = 4.5;
  s.Param("bias_T1_deg_h_per_C").value = 0.03;
  s.Param("theta_x_mrad").value = 5;
  s.Param("theta_y_mrad").value = -5;
  s.noise[kN_deg_rt_h].value = 0.6;
  s.noise[kK_deg_h_rt_h].value = 0.5;
  s.noise[kB_deg_h].value = 0.05;
  return s;
}

// The number after "key:" (YAML) or in "'Key', [0 0 x]" (MATLAB).
double YamlValue(const std::string& text, const std::string& key) {
  const size_t at = text.find("\n" + key + ": ");
  EXPECT_NE(at, std::string::npos) << key;
  double x = NAN;
  ParseDouble(text.substr(at + key.size() + 3, text.find('\n', at + 1) - at - key.size() - 3), &x);
  return x;
}
double MatlabValue(const std::string& text, const std::string& name) {
  const size_t at = text.find("'" + name + "', [0 0 ");
  EXPECT_NE(at, std::string::npos) << name;
  const size_t b = at + name.size() + 9;
  double x = NAN;
  ParseDouble(text.substr(b, text.find(']', b) - b), &x);
  return x;
}

TEST(Export, KalibrUnitsByHand) {
  ExportOptions o;
  o.update_rate_hz = 200;
  // Kalibr requires the accelerometer fields, which a gyro's spec does not
  // hold: without them the file Kalibr cannot load is not written.
  testing::ExpectError([&] { ExportSpec(Sample(), "s.yaml", ExportFormat::kKalibr, o); }, "s.yaml", 0,
                       "Kalibr's imu.yaml requires accelerometer_noise_density (m/s^2/sqrt(Hz)) and "
                       "accelerometer_random_walk (m/s^3/sqrt(Hz)), which a gyro's or a gyro triad's spec does not "
                       "hold: give --accelerometer-noise ND,RW");
  o.accel_noise_density = 2e-3;
  testing::ExpectError([&] { ExportSpec(Sample(), "s.yaml", ExportFormat::kKalibr, o); }, "s.yaml", 0,
                       "requires accelerometer_random_walk (m/s^3/sqrt(Hz)), which a gyro's or a gyro triad's spec "
                       "does not hold: give --accel-random-walk RW");
  o.accel_random_walk = 3e-4;
  const std::string y = ExportSpec(Sample(), "s.yaml", ExportFormat::kKalibr, o);
  // 0.6 deg/sqrt(h) = 0.6 * 60 deg/h/sqrt(Hz) = 36 deg/h/sqrt(Hz) = 36/3600 deg/s/sqrt(Hz)
  //                 = 0.01 * pi/180 rad/s/sqrt(Hz) = 1.745329e-4 rad/s/sqrt(Hz).
  EXPECT_NEAR(YamlValue(y, "gyroscope_noise_density"), 1.7453292519943e-4, 1e-15);
  // 0.5 deg/h/sqrt(h) = 0.5/60 deg/h/sqrt(s) = 0.5/60/3600 deg/s^2/sqrt(Hz) = 4.0401e-8 rad/s^2/sqrt(Hz).
  EXPECT_NEAR(YamlValue(y, "gyroscope_random_walk"), 0.5 / 60.0 / 3600.0 * M_PI / 180.0, 1e-20);
  EXPECT_NEAR(YamlValue(y, "gyroscope_random_walk"), 4.0401e-8, 1e-12);
  EXPECT_EQ(YamlValue(y, "update_rate"), 200.0);
  EXPECT_NE(y.find("rostopic: \"/imu0\"\n"), std::string::npos);  // quoted, as every string of the file
  // The accelerometer's figures as given, said to be supplied, not measured.
  EXPECT_NE(y.find("# accelerometer_noise_density and accelerometer_random_walk: SUPPLIED by the user"),
            std::string::npos)
      << y;
  EXPECT_EQ(YamlValue(y, "accelerometer_noise_density"), 2e-3);
  EXPECT_EQ(YamlValue(y, "accelerometer_random_walk"), 3e-4);
}

TEST(Export, KalibrNeedsNAndKAndTheRate) {
  Spec s = Sample();
  ExportOptions o;
  o.accel_noise_density = 2e-3, o.accel_random_walk = 3e-4;
  EXPECT_THROW(ExportSpec(s, "s.yaml", ExportFormat::kKalibr, o), Error);  // no update rate
  o.update_rate_hz = 100;
  s.noise[kK_deg_h_rt_h].undetermined = true;
  testing::ExpectError([&] { ExportSpec(s, "s.yaml", ExportFormat::kKalibr, o); }, "s.yaml", 0,
                       "K_deg_h_rt_h is undetermined in the spec, and Kalibr's gyroscope_random_walk needs it");
  // With an upper bound, the random walk is that bound, said so in a comment;
  // --strict refuses it all the same.
  s.noise[kK_deg_h_rt_h].upper_bound = 60.0;  // 60 deg/h/sqrt(h) = 1 deg/h/sqrt(s) = pi/180/3600 rad/s^2/sqrt(Hz)
  const std::string y = ExportSpec(s, "s.yaml", ExportFormat::kKalibr, o);
  EXPECT_NEAR(YamlValue(y, "gyroscope_random_walk"), M_PI / 180 / 3600, 1e-15);
  EXPECT_NE(y.find("K is undetermined in the spec"), std::string::npos) << y;
  o.strict = true;
  EXPECT_THROW(ExportSpec(s, "s.yaml", ExportFormat::kKalibr, o), Error);
}

TEST(Export, MatlabGyroparamsUnitsByHand) {
  const std::string m = ExportSpec(Sample(), "s.yaml", ExportFormat::kMatlab, {});
  EXPECT_NE(m.find("params = gyroparams("), std::string::npos);
  // 6 deg/h = 6/3600 deg/s = 2.908882e-5 rad/s.
  EXPECT_NEAR(MatlabValue(m, "ConstantBias"), 6.0 / 3600.0 * M_PI / 180.0, 1e-18);
  EXPECT_NEAR(MatlabValue(m, "NoiseDensity"), 1.7453292519943e-4, 1e-15);
  EXPECT_NEAR(MatlabValue(m, "BiasInstability"), 0.05 / 3600.0 * M_PI / 180.0, 1e-18);
  EXPECT_NEAR(MatlabValue(m, "RandomWalk"), 4.0401e-8, 1e-12);
  EXPECT_NEAR(MatlabValue(m, "TemperatureBias"), 0.03 / 3600.0 * M_PI / 180.0, 1e-18);
  // +4.5 ppm/degC makes the output smaller: -4.5e-4 %/degC for gyroparams.
  EXPECT_NEAR(MatlabValue(m, "TemperatureScaleFactor"), -4.5e-4, 1e-18);
  // Row 3 of the misalignment: 100 sin(ty), -100 sin(tx) cos(ty).
  const size_t at = m.find("0 100 0; ");
  ASSERT_NE(at, std::string::npos) << m;
  std::istringstream row(m.substr(at + 9));
  double a_x = 0, a_y = 0;
  row >> a_x >> a_y;
  EXPECT_NEAR(a_x, 100 * std::sin(-0.005), 1e-15);
  EXPECT_NEAR(a_y, -100 * std::sin(0.005) * std::cos(-0.005), 1e-15);
  EXPECT_NE(m.find("Not representable in gyroparams: eps_K_ppm = 2000 (IEEE 952: S = S0 (1 + eps_K), input per "
                   "output; the output is"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("'MeasurementRange', Inf);  % no full_scale_deg_s"), std::string::npos) << m;
  Spec ranged = Sample();
  ranged.full_scale_deg_s = 300;
  const std::string r = ExportSpec(ranged, "s.yaml", ExportFormat::kMatlab, {});
  EXPECT_NE(r.find("'MeasurementRange', 5.235987755982989);  % rad/s, from full_scale_deg_s = 300"),
            std::string::npos)
      << r;
}

// Which way eps_K goes, in words: the output per input is 1 / (1 + 1e-6
// eps_K) of nominal. -349.8 ppm: 1/(1 - 349.8e-6) - 1 = +349.922 ppm, the
// output above nominal (10.0035 mV per deg/s against 10); +2000 ppm:
// -1996.008 ppm, below.
TEST(Export, ScaleFactorErrorInWordsByHand) {
  EXPECT_EQ(ScaleFactorErrorWords(-349.8, 0.027),
            "IEEE 952: S = S0 (1 + eps_K), input per output; the output is 349.922 ppm above nominal");
  EXPECT_EQ(ScaleFactorErrorWords(2000, 3.7),
            "IEEE 952: S = S0 (1 + eps_K), input per output; the output is 1996.0 ppm below nominal");
}

TEST(Export, UndeterminedEntriesAreLeftOutAndNamed) {
  Spec s = Sample();
  s.noise[kB_deg_h].undetermined = true;
  const std::string m = ExportSpec(s, "s.yaml", ExportFormat::kMatlab, {});
  EXPECT_EQ(m.find("'BiasInstability'"), std::string::npos);
  EXPECT_NE(m.find("%   B_deg_h (BiasInstability)"), std::string::npos);
  // With an upper bound still left out (gyroparams would take it for a
  // measured B), the bound named, as a triad's export does.
  s.noise[kB_deg_h].upper_bound = 0.036;
  const std::string b = ExportSpec(s, "s.yaml", ExportFormat::kMatlab, {});
  EXPECT_EQ(b.find("'BiasInstability'"), std::string::npos) << b;
  EXPECT_NE(b.find("%   B_deg_h (BiasInstability): undetermined, at most 0.036\n"), std::string::npos) << b;
}

TEST(Export, JsonIsTheSpecTree) {
  const std::string j = ExportSpec(Sample(), "s.yaml", ExportFormat::kJson, {});
  const auto tree = nlohmann::json::parse(j);
  EXPECT_EQ(tree["gyrocal_spec"], 1);
  EXPECT_EQ(tree["parameters"]["bias_deg_h"]["value"], 6.0);
  EXPECT_EQ(tree["noise"]["N_deg_rt_h"]["value"], 0.6);
}

}  // namespace
}  // namespace gyrocal

namespace gyrocal {
namespace {

// Kalibr's scale-misalignment gyro model, written here from its equation
// (w_m = M C_gyro_i w + A f + b, f in m/s^2), applied to the export's
// matrices, gives gyrocal's own model output (calib/model.h) of each gyro.
TEST(ExportTriad, KalibrScaleMisalignmentReproducesTheTriadModel) {
  TriadSpec t;
  const double eps[3] = {300, -250, 1200}, tx[3] = {1.5, -0.5, 2.0}, ty[3] = {-2.0, 3.0, 0.7};
  const double g[3][3] = {{30, 5, -12}, {-20, 0, 50}, {0, 8, 12}};  // g_IRX, g_IRY, g_IRA
  for (int i = 0; i < 3; ++i) {
    t.axes[i].Param("eps_K_ppm").value = eps[i];
    t.axes[i].Param("bias_deg_h").value = 100.0 * (i + 1);
    t.axes[i].Param("theta_x_mrad").value = tx[i];
    t.axes[i].Param("theta_y_mrad").value = ty[i];
    t.axes[i].Param("g_IRX_deg_h_per_g").value = g[i][0];
    t.axes[i].Param("g_IRY_deg_h_per_g").value = g[i][1];
    t.axes[i].Param("g_IRA_deg_h_per_g").value = g[i][2];
  }
  const KalibrGyroModel k = KalibrGyros(t);
  EXPECT_NEAR(k.M(0, 1), 0.0, 1e-15);  // lower-triangular
  EXPECT_NEAR((k.C_gyro_i * k.C_gyro_i.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  EXPECT_GT(k.C_gyro_i.determinant(), 0.0);
  const Eigen::Vector3d w_rad_s(0.7, -1.3, 2.1), f_g(0.3, -0.5, 0.81);
  const Eigen::Vector3d kalibr = k.M * k.C_gyro_i * w_rad_s + k.A * (9.80665 * f_g) + k.b_rad_s;
  for (int i = 0; i < 3; ++i) {
    const auto c = GyroCaseAxes(i);
    const ModelBlocks b = t.axes[i].Blocks();
    ModelConditions cond;
    cond.SetSpecificForce(Eigen::Vector3d(f_g(c[0]), f_g(c[1]), f_g(c[2])));
    const Eigen::Vector3d w_RA_deg_h =
        units::RadSToDegH(1.0) * Eigen::Vector3d(w_rad_s(c[0]), w_rad_s(c[1]), w_rad_s(c[2]));
    const double gyrocal_rad_s = units::DegHToRadS(Output_deg_h(b.sf, b.bias, b.mis, w_RA_deg_h, cond));
    EXPECT_NEAR(kalibr(i), gyrocal_rad_s, 1e-9 * std::abs(gyrocal_rad_s)) << "gyro " << i;
  }
}

// An IMU's accelerometers in Kalibr's convention, a_m = M f + b with a_m
// the output over the nominal scale k0: M f + bias_m_s2 from the file is the
// model's raw output / k0 (calib/imu.h AccelRaw), for data in m/s^2 (k0 = 1)
// and in counts (k0 the mean scale); bias_m_s2 is output-referred, said so.
TEST(ExportTriad, KalibrAccelerometerBiasIsKalibrsOutputReferredB) {
  for (const AccelUnit unit : {AccelUnit::kMS2, AccelUnit::kCounts}) {
    ImuCalibration c;
    c.acc_unit = unit;
    const double k = unit == AccelUnit::kMS2 ? 1.0 : 420.0;
    c.accel = {1.002 * k, 0.998 * k, 1.001 * k, 0.05 * k, -0.03 * k, 0.02 * k, 1e-3, 2e-3, -1e-3};
    ExportOptions o;
    o.update_rate_hz = 100;
    o.accel_noise_density = 2e-3;
    o.accel_random_walk = 3e-4;
    o.imu = c;
    const std::string text = ExportTriadSpec(TriadSpec{}, "imu.yaml", ExportFormat::kKalibr, o);
    EXPECT_NE(text.find("bias_m_s2 is Kalibr's b"), std::string::npos) << text;
    EXPECT_NE(text.find("(output-referred, not the input-referred b_raw / k)"), std::string::npos) << text;
    const YAML::Node acc = YAML::Load(text)["accelerometers"];
    Eigen::Matrix3d M;
    Eigen::Vector3d b;
    for (int r = 0; r < 3; ++r) {
      b(r) = acc["bias_m_s2"][r].as<double>();
      for (int j = 0; j < 3; ++j) M(r, j) = acc["M"][r][j].as<double>();
    }
    const double k0 = unit == AccelUnit::kMS2 ? 1.0 : (c.accel[0] + c.accel[1] + c.accel[2]) / 3.0;
    const Eigen::Vector3d f_m_s2(1.5, -9.2, 3.3);
    const Eigen::Vector3d raw = AccelRaw(c.accel.data(), f_m_s2);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(M.row(r).dot(f_m_s2) + b(r), raw(r) / k0, 1e-12 * std::abs(raw(r) / k0));
  }
}

}  // namespace
}  // namespace gyrocal
