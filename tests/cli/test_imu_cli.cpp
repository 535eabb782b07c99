// An IMU without a table end to end: a hand session simulated apart from
// the fit (calib/simulate_imu.h), written as a log in raw counts, fitted by
// `gyrocal fit`, compensated by `gyrocal compensate`; and the sessions that
// must be refused.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "calib/simulate_imu.h"
#include "calib/units.h"
#include "gyrocal_runner.h"
#include "io/imu_io.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::TempDir;

constexpr double kAccCounts = 1000.0;  // counts per m/s^2 (a 16-bit part at +/-3 g)
constexpr double kRateCounts = 16.4;   // counts per deg/s (+/-2000 deg/s)

ImuTruth CountsTruth() {
  ImuTruth t;
  ImuCalibration& c = t.calibration;
  c.acc_unit = AccelUnit::kCounts, c.rate_unit = GyroUnit::kCounts;
  c.accel = {1.003 * kAccCounts, 0.996 * kAccCounts, 1.005 * kAccCounts, 40, -65, 110, 2e-3, -3e-3, 1.5e-3};
  c.gyro = {3000, 2e-3, -1e-3, -5000, -1.5e-3, 3e-3, 2000, 1e-3, 2.5e-3};
  c.gyro_drift[0][kBias_deg_h] = 500, c.gyro_drift[1][kBias_deg_h] = -300, c.gyro_drift[2][kBias_deg_h] = 800;
  c.gyro_drift[0][kG_IRA_deg_h_per_g] = 250;
  c.gyro_per_deg_h = kRateCounts / units::kSecondsPerHour;
  t.acc_noise = 8, t.gyro_N_deg_rt_h = 0.3, t.gyro_B_deg_h = 10;
  return t;
}

std::string WritePlan(const TempDir& dir) {
  const std::string path = dir.File("imu_plan.yaml");
  std::ofstream(path) << "gyrocal_plan: 1\nsensor: imu\nprocedure: free_rotation\n"
                         "site: {latitude_deg: 48.0, gravity_m_s2: 9.80807}\nsample_rate_hz: 100\n"
                         "initial_static_s: 30\nnominal: {acc_counts_per_m_s2: 1000, rate_counts_per_deg_s: 16.4}\n";
  return path;
}

std::string WriteSession(const TempDir& dir, const ImuSessionOptions& o, int negate_gyro = -1) {
  ImuSamples s = SimulateImuSession(CountsTruth(), o);
  if (negate_gyro >= 0)
    for (double& r : s.rate[negate_gyro]) r = -r;
  const std::string path = dir.File("session.csv");
  WriteImuSamples(s, path);
  return path;
}

double Z(const YAML::Node& e, double truth) { return (e["value"].as<double>() - truth) / e["sigma"].as<double>(); }

TEST(ImuCli, FitsAHandSessionInRawCountsAndCompensatesIt) {
  TempDir dir;
  const std::string plan = WritePlan(dir), data = WriteSession(dir, ImuSessionOptions{});
  const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("imu.yaml") + " --plot " +
                             dir.File("poses.svg"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("36 static poses"), std::string::npos) << r.out;
  // Every row with its unit, and each gyro's noise as a triad's fit gives it.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\nx\\.scale_factor_error_ppm +-?[0-9.]+ +[0-9.]+  ppm\n"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\ny\\.bias_m_s2 +-?[0-9.]+ +[0-9.]+  m/s\\^2\n"))) << r.out;
  size_t noise_lines = 0;
  for (size_t at = r.out.find("noise terms from the initial still interval (Allan analysis): N_deg_rt_h = ");
       at != std::string::npos; at = r.out.find("noise terms from the initial still interval", at + 1))
    ++noise_lines;
  EXPECT_EQ(noise_lines, 3u) << r.out;
  EXPECT_NE(testing::ReadText(dir.File("poses.svg")).find("36 poses (shaded), 35 turns"), std::string::npos);
  const YAML::Node spec = YAML::LoadFile(dir.File("imu.yaml"));
  const ImuTruth truth = CountsTruth();
  const YAML::Node acc = spec["accelerometer"]["axes"];
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const YAML::Node p = acc[axes[i]]["parameters"];
    EXPECT_EQ(p["scale_factor"]["unit"].as<std::string>(), "counts per m/s^2");
    EXPECT_LT(std::abs(Z(p["scale_factor"], truth.calibration.accel[i])), 4.0) << axes[i];
    EXPECT_LT(std::abs(Z(p["bias"], truth.calibration.accel[3 + i])), 4.0) << axes[i];
    const YAML::Node g = spec["axes"][axes[i]];
    EXPECT_EQ(g["scale_factor"]["unit"].as<std::string>(), "counts per deg/s");
    const double k_truth = kRateCounts / (1.0 + 1e-6 * truth.calibration.gyro[3 * i]);
    EXPECT_LT(std::abs(Z(g["scale_factor"], k_truth)), 4.0) << axes[i];
    EXPECT_LT(std::abs(Z(g["parameters"]["bias_deg_h"], truth.calibration.gyro_drift[i][kBias_deg_h])), 4.0);
  }
  EXPECT_LT(std::abs(Z(acc["y"]["parameters"]["ia_X_mrad"], 2.0)), 4.0);
  EXPECT_LT(std::abs(Z(spec["axes"]["x"]["parameters"]["g_X_deg_h_per_g"], 250.0)), 4.0);
  // The session compensated: still, |f| is gravity and the rate is the Earth's.
  const auto c = Gyrocal("compensate --spec " + dir.File("imu.yaml") + " --data " + data + " --out " +
                             dir.File("comp.csv"), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const ImuSamples comp = [&] {
    std::string text = testing::ReadText(dir.File("comp.csv"));
    std::ofstream(dir.File("comp_in.csv")) << text;
    return ReadImuSamples(dir.File("comp_in.csv"));
  }();
  double f = 0, w = 0;
  const int n = 2000;  // the initial 20 s
  for (int k = 0; k < n; ++k) {
    f += std::sqrt(std::pow(comp.acc[0][k], 2) + std::pow(comp.acc[1][k], 2) + std::pow(comp.acc[2][k], 2)) / n;
    w += comp.rate[2][k] / n;
  }
  EXPECT_NEAR(f, 9.80807, 0.003);
  EXPECT_NEAR(w, 0.0, 0.01);  // deg/s: the bias taken out (the Earth's 0.003 is below the noise)
  // Kalibr's scale-misalignment model: the accelerometers' M is diag(k/k0) A
  // (lower triangular), their noise density the initial interval's.
  // (the random walk supplied: the session does not measure it).
  const auto e = Gyrocal("export --spec " + dir.File("imu.yaml") + " --to kalibr --update-rate-hz 100 "
                         "--accel-random-walk 3e-4 --out " + dir.File("kalibr.yaml"), dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const YAML::Node kalibr = YAML::LoadFile(dir.File("kalibr.yaml"));
  const YAML::Node M = kalibr["accelerometers"]["M"];
  EXPECT_EQ(M[0][1].as<double>(), 0.0);
  EXPECT_EQ(M[1][2].as<double>(), 0.0);
  EXPECT_NEAR(M[1][0].as<double>() / M[1][1].as<double>(), 2e-3, 2e-4);  // y.ia_X
  EXPECT_NEAR(kalibr["accelerometer_noise_density"].as<double>(), 8.0 / kAccCounts * 0.1, 1e-4);
  // The sheet shows the accelerometer triad, each row as the spec holds it.
  const auto sheet = Gyrocal("report --spec " + dir.File("imu.yaml") + " --out " + dir.File("imu.html"), dir);
  ASSERT_EQ(sheet.code, 0) << sheet.err;
  const std::string html = testing::ReadText(dir.File("imu.html"));
  ASSERT_NE(html.find("<h2>The accelerometer triad</h2>"), std::string::npos);
  const std::string row = html.substr(html.find("<td>accelerometer y.ia_X_mrad</td>"), 200);
  const YAML::Node ia = acc["y"]["parameters"]["ia_X_mrad"];
  EXPECT_NE(row.find("<td>mrad</td>"), std::string::npos) << row;
  EXPECT_NE(row.find(std::to_string(ia["value"].as<double>()).substr(0, 3)), std::string::npos) << row;
  EXPECT_NE(html.find("<code>z.bias_m_s2</code>"), std::string::npos);
}

// A unit that logs unsigned 16-bit counts, as many do (zero near 32768),
// with no nominal for the accelerometers: their zero and scale come from
// the poses (the ellipsoid through them, then the fit).
TEST(ImuCli, UnsignedCountsWithoutAnAccelerometerNominal) {
  TempDir dir;
  ImuTruth t = CountsTruth();
  ImuCalibration& c = t.calibration;
  c.accel = {419.0, 421.5, 418.2, 32768 + 35, 32768 - 50, 32768 + 80, 1e-3, 2e-3, -1e-3};
  c.gyro_per_deg_h = 6258.0 * units::kPi / 180.0 / units::kSecondsPerHour;  // 6258 counts per rad/s
  for (int i = 0; i < 3; ++i) c.gyro_drift[i][kBias_deg_h] = (32768.0 + 20 * i) / c.gyro_per_deg_h;
  t.acc_noise = 4;
  const ImuSamples s = SimulateImuSession(t, ImuSessionOptions{});
  WriteImuSamples(s, dir.File("xsens_like.csv"));
  const std::string plan = dir.File("plan.yaml");
  std::ofstream(plan) << "gyrocal_plan: 1\nsensor: imu\nprocedure: free_rotation\n"
                         "site: {latitude_deg: 48.0, gravity_m_s2: 9.80807}\nsample_rate_hz: 100\n"
                         "nominal: {rate_counts_per_deg_s: 109.2}\n";
  const auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("xsens_like.csv") + " --out " +
                             dir.File("imu.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node spec = YAML::LoadFile(dir.File("imu.yaml"));
  const YAML::Node acc = spec["accelerometer"]["axes"];
  EXPECT_LT(std::abs(Z(acc["x"]["parameters"]["scale_factor"], 419.0)), 4.0);
  EXPECT_LT(std::abs(Z(acc["z"]["parameters"]["bias"], 32768 + 80)), 4.0);
  EXPECT_FALSE(acc["x"]["parameters"]["scale_factor_error_ppm"]);  // no nominal to be against
  const double k_truth = 6258.0 * units::kPi / 180.0 / (1.0 + 1e-6 * c.gyro[0]);
  EXPECT_LT(std::abs(Z(spec["axes"]["x"]["scale_factor"], k_truth)), 4.0);
}

TEST(ImuCli, AGyroThatCountsTheOtherWayIsNamedNotFitted) {
  TempDir dir;
  const std::string plan = WritePlan(dir), data = WriteSession(dir, ImuSessionOptions{}, 1);
  const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("imu.yaml"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("gyro y reads the other way to the accelerometers"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(dir.File("imu.yaml")).good());
}

TEST(ImuCli, ASessionThatNeverFacesADirectionIsRefusedByName) {
  TempDir dir;
  ImuSessionOptions o;
  o.skip_face = 3;  // never -Y up
  const std::string plan = WritePlan(dir), data = WriteSession(dir, o);
  const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("imu.yaml"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no pose with -Y up"), std::string::npos) << r.err;
}

// The Ferraris method from the shipped plan and session (raw counts, a
// station column): the truth of data/README.md within the sigmas, each
// turn's sense from the data (the session turns z the other way).
TEST(ImuCli, TheFerrarisMethodFromTheShippedPlanAndSession) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const auto r = Gyrocal("fit --plan " + source + "/testplans/imu_ferraris.yaml --data " + source +
                             "/data/imu/ferraris_session.csv --out " + dir.File("f.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("z_rot -360 deg"), std::string::npos) << r.err;
  const YAML::Node spec = YAML::LoadFile(dir.File("f.yaml"));
  EXPECT_EQ(spec["imu_session"]["procedure"].as<std::string>(), "known_rotations");
  const double eps[3] = {3000, -5000, 2000}, acc_ppm[3] = {2000, -3000, 4000};
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(Z(spec["axes"][axes[i]]["parameters"]["eps_K_ppm"], eps[i])), 4.0) << axes[i];
    // against the plan's nominal 1670.7 counts per m/s^2 (16384 / 9.80665 = 1670.7(1))
    const double k = 16384.0 / 9.80665 * (1 + 1e-6 * acc_ppm[i]);
    EXPECT_LT(std::abs(Z(spec["accelerometer"]["axes"][axes[i]]["parameters"]["scale_factor"], k)), 4.0) << axes[i];
  }
  EXPECT_LT(std::abs(Z(spec["axes"]["z"]["parameters"]["ia_X_mrad"], 2.5)), 4.0);
}

// The shipped hand session's still start is 40 s (truth: N 0.3
// deg/sqrt(h) and a flicker B of 10 deg/h, data/README.md): each gyro's N,
// and bounds on B and K with no value for either. Gyro z's last octaves lie
// above its white line, which a floor and a rise fit alike; it had K = 580
// +/- 210 deg/h/sqrt(h).
TEST(ImuCli, TheShippedSessionsStillStartGivesNAndBounds) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const auto r = Gyrocal("fit --plan " + source + "/testplans/imu_free_rotation.yaml --data " + source +
                             "/data/imu/hand_session.csv --out " + dir.File("imu.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex line("noise terms from the initial still interval \\(Allan analysis\\): N_deg_rt_h = 0\\.3[0-9]+ "
                        "\\+/- [0-9.]+ deg/sqrt\\(h\\); not shown by the data, at most: [^\\n]*B_deg_h < [0-9.]+ deg/h "
                        "\\(k = 2\\); K_deg_h_rt_h < [0-9.]+ deg/h/sqrt\\(h\\) \\(k = 2\\)");
  const auto lines = std::distance(std::sregex_iterator(r.out.begin(), r.out.end(), line), std::sregex_iterator());
  EXPECT_EQ(lines, 3) << r.out;
  const YAML::Node spec = YAML::LoadFile(dir.File("imu.yaml"));
  for (const char* axis : {"x", "y", "z"}) {
    const YAML::Node noise = spec["axes"][axis]["noise"];
    EXPECT_NEAR(noise["N_deg_rt_h"]["value"].as<double>(), 0.32, 0.015) << axis;
    for (const char* key : {"B_deg_h", "K_deg_h_rt_h"}) {
      EXPECT_TRUE(noise[key]["undetermined"].as<bool>(false)) << axis << " " << key;
      EXPECT_FALSE(noise[key]["value"]) << axis << " " << key;
    }
    EXPECT_GT(noise["B_deg_h"]["upper_bound_k2"].as<double>(), 10.0) << axis;
  }
  EXPECT_NE(spec["axes"]["z"]["noise"]["K_deg_h_rt_h"]["note"].as<std::string>().find("too few octaves"),
            std::string::npos);
}

// Plan check answers "how many poses": the sigmas to expect at the plan's
// 36 poses are those bench/imu_honesty.cpp measures over 100 sessions
// (gyro eps_K 36 ppm, input axes 0.05-0.06 mrad), and fall as poses are added.
TEST(ImuCli, PlanCheckGivesTheSigmasToExpectByNumberOfPoses) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const auto r = Gyrocal("plan check --plan " + source + "/testplans/imu_free_rotation.yaml --spec " + source +
                             "/data/specs/mems_gyro_nominal.yaml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("gyro eps_K, ppm +([0-9.]+) +([0-9.]+) +([0-9.]+)"))) << r.out;
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(std::stod(m[i]), 40.0, 15.0) << r.out;
  std::vector<double> eps;
  for (const char* poses : {"12", "24", "48"}) {
    ASSERT_TRUE(std::regex_search(r.out, m, std::regex(std::string("\\n +") + poses + " +[0-9]+ +([0-9.]+)"))) << r.out;
    eps.push_back(std::stod(m[1]));
  }
  for (size_t k = 1; k < eps.size(); ++k) EXPECT_LT(eps[k], eps[k - 1]) << r.out;
}

// The check in JSON holds what the table prints (--format json was the
// table, silently); the term settings and bin length an IMU session's check
// would not use are refused, not dropped.
TEST(ImuCli, PlanCheckWritesJsonAndRefusesWhatItWouldIgnore) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const std::string check = "plan check --plan " + source + "/testplans/imu_free_rotation.yaml --spec " + source +
                            "/data/specs/mems_gyro_nominal.yaml";
  for (const char* option : {" --fix x.bias_deg_h=0", " --free g_IRA", " --bin-s 30"}) {
    const auto r = Gyrocal(check + option, dir);
    EXPECT_EQ(r.code, 2) << option << r.err;
    EXPECT_NE(r.err.find(std::string(option).substr(1, std::string(option).find(' ', 1) - 1)), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("sensor: imu"), std::string::npos) << r.err;
  }
  const auto r = Gyrocal(check + " --format json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["at_plan"]["poses"], 36);
  for (const char* axis : {"x", "y", "z"}) EXPECT_NEAR(j["at_plan"]["gyro_eps_K_ppm"][axis].get<double>(), 40.0, 15.0);
  ASSERT_GE(j["by_poses"].size(), 3u);
  EXPECT_LT(j["by_poses"].back()["gyro_eps_K_ppm"]["x"].get<double>(),
            j["by_poses"].front()["gyro_eps_K_ppm"]["x"].get<double>());
}


// The shipped session's gyro counts as an unsigned part logs them: each
// with a zero code (2^15 of a 16-bit part, 2^11 of a 12-bit one) added.
// The code is taken off the samples before the fit, so the biases and their
// sigmas are the signed session's own (it was taken off the fitted bias at
// the nominal scale: 2^15 came out 22 010 deg/h and was refused, 2^11 was
// written as a bias of 451 403 deg/h the spec reader refuses), the spec
// carries the code, and compensation takes it off: the same rates as the
// signed session's.
TEST(ImuCli, AnUnsignedGyrosZeroCodeIsNotItsBias) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR, plan = source + "/testplans/imu_free_rotation.yaml";
  const std::string clean = source + "/data/imu/hand_session.csv";
  const auto fit = [&](const std::string& data, const std::string& name) {
    const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File(name + ".yaml"), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    const auto c = Gyrocal("compensate --spec " + dir.File(name + ".yaml") + " --data " + data + " --out " +
                               dir.File(name + ".csv"), dir);
    EXPECT_EQ(c.code, 0) << c.err;
    return YAML::LoadFile(dir.File(name + ".yaml"));
  };
  const YAML::Node signed_spec = fit(clean, "signed");
  EXPECT_FALSE(signed_spec["imu_session"]["rate_zero_counts"]);
  const ImuSamples signed_comp = ReadImuSamples(dir.File("signed.csv"));
  for (const int zero : {32768, 2048}) {
    ImuSamples s = ReadImuSamples(clean);
    for (auto& column : s.rate)
      for (double& c : column) c += zero;
    const std::string name = "u" + std::to_string(zero);
    WriteImuSamples(s, dir.File(name + "_in.csv"));
    const YAML::Node spec = fit(dir.File(name + "_in.csv"), name);
    for (const char* axis : {"x", "y", "z"}) {
      EXPECT_EQ(spec["imu_session"]["rate_zero_counts"][axis[0] - 'x'].as<double>(), zero);
      const YAML::Node b = spec["axes"][axis]["parameters"]["bias_deg_h"];
      const YAML::Node b0 = signed_spec["axes"][axis]["parameters"]["bias_deg_h"];
      EXPECT_NEAR(b["value"].as<double>(), b0["value"].as<double>(), 1e-6 * b0["sigma"].as<double>()) << axis;
      EXPECT_NEAR(b["sigma"].as<double>(), b0["sigma"].as<double>(), 1e-6 * b0["sigma"].as<double>()) << axis;
    }
    const ImuSamples comp = ReadImuSamples(dir.File(name + ".csv"));
    ASSERT_EQ(comp.size(), signed_comp.size());
    for (size_t k = 0; k < comp.size(); k += 997)
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(comp.rate[i][k], signed_comp.rate[i][k], 1e-9) << k;
  }
}


// The shipped session's clock 10% slow (time_s a sample count at a period
// 10% long): every turn integrated over a tenth more time, eps_K -88 000
// ppm, and still a fit. It is written with a warning naming both rates; the
// session as logged (99.96 Hz for the plan's 100) and 3% off are not.
TEST(ImuCli, ALogWhoseRateIsNotThePlansIsWarned) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR, plan = source + "/testplans/imu_free_rotation.yaml";
  for (const double stretch : {1.0, 1.03, 1.1}) {
    ImuSamples s = ReadImuSamples(source + "/data/imu/hand_session.csv");
    for (double& t : s.t_s) t *= stretch;
    WriteImuSamples(s, dir.File("clock.csv"));
    const auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("clock.csv") + " --out " +
                               dir.File("clock.yaml"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const bool warned = r.err.find("the plan's sample_rate_hz is 100 (") != std::string::npos;
    EXPECT_EQ(warned, stretch > 1.05) << stretch << "\n" << r.err;
    if (stretch > 1.05) {
      EXPECT_NE(r.err.find("(90.87 Hz), the plan's sample_rate_hz is 100 (-9.1%)"), std::string::npos) << r.err;
      const YAML::Node spec = YAML::LoadFile(dir.File("clock.yaml"));
      EXPECT_NE(spec["warnings"][0].as<std::string>().find("is in every eps_K"), std::string::npos);
    }
  }
}


// A frozen stream (the logger repeating its last sample in all six
// channels for 2 s, from the end of pose 13 of the shipped session) was
// taken for a 37th pose, the detector's threshold moved and the gyro sigmas
// grew sixfold, with no word. Its rows are left out (a gap in their place)
// and named; the poses and sigmas are the session's.
TEST(ImuCli, AFrozenStreamIsNamedAndLeftOut) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  ImuSamples s = ReadImuSamples(source + "/data/imu/hand_session.csv");
  size_t from = 0;
  while (s.t_s[from] < 107.5) ++from;
  for (size_t k = from; s.t_s[k] <= 109.5; ++k)
    for (int i = 0; i < 3; ++i) s.acc[i][k] = s.acc[i][from - 1], s.rate[i][k] = s.rate[i][from - 1];
  WriteImuSamples(s, dir.File("frozen.csv"));
  const auto r = Gyrocal("fit --plan " + source + "/testplans/imu_free_rotation.yaml --data " + dir.File("frozen.csv") +
                             " --out " + dir.File("frozen.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("36 static poses"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("the log repeats one sample in all six channels for 2.00 s (200 samples) from 107.50 s"),
            std::string::npos) << r.err;
  const YAML::Node spec = YAML::LoadFile(dir.File("frozen.yaml"));
  EXPECT_LT(spec["axes"]["x"]["parameters"]["eps_K_ppm"]["sigma"].as<double>(), 60.0);  // 41 clean, 249 before
}

// A gyro filter (a moving average of 20 samples) was fitted silently: a
// hand's turn, not about one axis, integrates to another rotation through
// it (the rotations' rms 0.31 -> 4.5 mrad, eps_K 560 ppm off). It is named
// with its length and the rotations' misfit, and eps_K's sigma carries the
// misfit; the poses' means keep their rates (the biases within 1 sigma of
// the clean session's, the output not rounded after the filter). The clean
// session is not said smoothed.
TEST(ImuCli, AGyroFilterIsNamedWithTheRotationsMisfit) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR, plan = source + "/testplans/imu_free_rotation.yaml";
  const std::string clean = source + "/data/imu/hand_session.csv";
  const auto filtered = [&](std::array<int, 3> length, const std::string& name) {  // a moving average per gyro
    ImuSamples s = ReadImuSamples(clean);
    for (int i = 0; i < 3; ++i) {
      const std::vector<double> raw = s.rate[i];
      double sum = 0;
      for (size_t k = 0; k < raw.size(); ++k) {
        sum += raw[k] - (k >= static_cast<size_t>(length[i]) ? raw[k - length[i]] : raw[0]);
        s.rate[i][k] = raw[0] + sum / length[i];
      }
    }
    WriteImuSamples(s, dir.File(name));
    return Gyrocal("fit --plan " + plan + " --data " + dir.File(name) + " --out " + dir.File(name + ".yaml"), dir);
  };
  auto one = filtered({2, 1, 10}, "one.csv");  // a 2-sample average is no smoothing to speak of
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_TRUE(std::regex_search(one.err, std::regex("are smoothed \\(z over about (8|9|10|11|12) samples:")))
      << one.err;
  filtered({20, 20, 20}, "filtered.csv");
  auto r = Gyrocal("fit --plan " + plan + " --data " + clean + " --out " + dir.File("clean.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("are smoothed"), std::string::npos) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("filtered.csv") + " --out " + dir.File("filtered.yaml"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex said("warning: the gyros' samples are smoothed \\(x over about (\\d+), y over about \\d+, z over "
                        "about \\d+ samples.*to ([0-9.]+) mrad rms");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, said)) << r.err;
  EXPECT_GE(std::stoi(m[1]), 15);  // about 20 for a moving average of 20 (16 on this session's noise)
  EXPECT_LE(std::stoi(m[1]), 25);
  EXPECT_GT(std::stod(m[2]), 3.0);
  EXPECT_NE(testing::ReadText(dir.File("filtered.yaml")).find("samples are smoothed (x over about"), std::string::npos)
      << "the spec's warnings carry it";
  const YAML::Node a = YAML::LoadFile(dir.File("clean.yaml"))["axes"], b = YAML::LoadFile(dir.File("filtered.yaml"))["axes"];
  for (const char* g : {"x", "y", "z"}) {
    const YAML::Node ca = a[g]["parameters"], fb = b[g]["parameters"];
    EXPECT_LT(std::abs(fb["bias_deg_h"]["value"].as<double>() - ca["bias_deg_h"]["value"].as<double>()),
              ca["bias_deg_h"]["sigma"].as<double>())
        << g;
    const double error = fb["eps_K_ppm"]["value"].as<double>() - ca["eps_K_ppm"]["value"].as<double>();
    EXPECT_LT(std::abs(error), 3 * fb["eps_K_ppm"]["sigma"].as<double>()) << g << ": eps_K's sigma carries the misfit";
  }
}

// The Ferraris method's three turns, each needed: a turn's label cut while
// the unit still turned (10 deg/s: 7 884 ppm into eps_K), a gap inside a
// turn and a frozen stream inside one were fitted silently. Each is refused
// by name; the shipped session is not.
TEST(ImuCli, AFerrarisTurnThatIsNotWholeIsRefused) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR, plan = source + "/testplans/imu_ferraris.yaml";
  const ImuSamples clean = ReadImuSamples(source + "/data/imu/ferraris_session.csv");
  const int x_rot = static_cast<int>(
      std::find(clean.station_names.begin(), clean.station_names.end(), "x_rot") - clean.station_names.begin());
  size_t begin = 0, end = 0;
  for (size_t k = 0; k < clean.size(); ++k)
    if (clean.station[k] == x_rot) (begin == 0 ? begin : end) = k, end = k + 1;
  const size_t mid = (begin + end) / 2;
  const auto refused = [&](ImuSamples s, const std::string& what) {
    WriteImuSamples(s, dir.File("turn.csv"));
    const auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("turn.csv") + " --out " + dir.File("t.yaml"),
                           dir);
    EXPECT_EQ(r.code, 2) << what << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  };
  ImuSamples cut = clean;  // the label ends while the unit turns
  size_t still = end;
  while (std::hypot(cut.rate[0][still - 1], cut.rate[1][still - 1], cut.rate[2][still - 1]) < 164) --still;
  for (size_t k = still; k < end; ++k) cut.station[k] = -1;
  refused(cut, "turn x_rot: its label ends while the gyros turn at ");
  ImuSamples gap = clean;  // 1 s of the turn's rows dropped
  for (size_t k = mid; k < gap.size(); ++k) gap.t_s[k] += 1.0;
  refused(gap, "turn x_rot: a gap of 1.0");
  ImuSamples frozen = clean;  // 1 s of the turn repeats its last sample
  for (size_t k = mid; k < mid + 100; ++k)
    for (int i = 0; i < 3; ++i) frozen.acc[i][k] = frozen.acc[i][mid - 1], frozen.rate[i][k] = frozen.rate[i][mid - 1];
  refused(frozen, "a turn cannot be integrated across it; log the turn again; nothing written (the log repeats one "
                  "sample in all six channels for 1.00 s (100 samples)");
  WriteImuSamples(clean, dir.File("clean.csv"));
  const auto ok = Gyrocal("fit --plan " + plan + " --data " + dir.File("clean.csv") + " --out " + dir.File("c.yaml"),
                          dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}


// The shipped session's plan for gyros in physical units: the
// accelerometers' nominal alone (the gyros' is for counts).
std::string AccelCountsPlan(const TempDir& dir) {
  return dir.Write("plan.yaml", "gyrocal_plan: 1\nsensor: imu\nprocedure: free_rotation\n"
                                "site: {latitude_deg: 48.1, height_m: 520}\nsample_rate_hz: 100\n"
                                "nominal: {acc_counts_per_m_s2: 1670.7}\n");
}

// The shipped session's gyros in deg/s under rad_s headers (57.3 times too
// fast) and in rad/s under deg_s ones: each named by its unit before the
// fit. The first passed the check on the net rotation's angle, which wraps
// at 180 deg, and was then refused as a gyro wired the other way.
TEST(ImuCli, GyroRatesInTheOtherAngleUnitAreNamed) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const std::string plan = AccelCountsPlan(dir);
  const ImuSamples counts = ReadImuSamples(source + "/data/imu/hand_session.csv");
  const double deg_s_per_count = 1 / 16.4;
  for (const bool deg_as_rad : {true, false}) {
    ImuSamples s = counts;
    s.rate_unit = deg_as_rad ? GyroUnit::kRadS : GyroUnit::kDegS;
    for (auto& column : s.rate)
      for (double& r : column) r *= deg_as_rad ? deg_s_per_count : units::DegToRad(deg_s_per_count);
    WriteImuSamples(s, dir.File("unit.csv"));
    const auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("unit.csv") + " --out " + dir.File("u.yaml"),
                           dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(deg_as_rad ? "(deg/s written as rad_s?)" : "(rad/s written as deg_s?)"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("reads the other way"), std::string::npos) << r.err;
  }
}


// The shipped session with a temp_C column: a 20 degC ramp over it was read
// and dropped without a word. A session holds no temperature terms, so its
// span is said: a warning past 2 degC, a note under it.
TEST(ImuCli, ASessionsTemperatureIsSaid) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  std::istringstream in(testing::ReadText(source + "/data/imu/hand_session.csv"));
  for (const double ramp_C : {20.0, 0.5}) {
    std::string out, line;
    std::istringstream rows(in.str());
    std::getline(rows, line);
    out = line + ",temp_C\n";
    while (std::getline(rows, line)) {
      const double t = std::stod(line.substr(0, line.find(',')));
      out += line + "," + std::to_string(24.0 + ramp_C * t / 240.0) + "\n";
    }
    const std::string data = dir.Write("temp.csv", out);
    const auto r = Gyrocal("fit --plan " + source + "/testplans/imu_free_rotation.yaml --data " + data + " --out " +
                               dir.File("t.yaml"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const bool warned = r.err.find("warning: temp_C runs from 24.0 to ") != std::string::npos;
    EXPECT_EQ(warned, ramp_C > 2) << r.err;
    EXPECT_NE(r.err.find("holds no temperature terms, so every figure is the session's average"), std::string::npos);
  }
}

// The shipped session's gyros in deg/h under deg_s headers: a MEMS gyro's
// noise at rest reads 230 deg/s a sample while the accelerometers are still.
// It was refused as an initial_static_s longer than the still start, to be
// shortened to 2 s; the unit is named instead.
TEST(ImuCli, GyroRatesInDegPerHourUnderDegPerSecondAreNamed) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const std::string plan = AccelCountsPlan(dir);
  ImuSamples s = ReadImuSamples(source + "/data/imu/hand_session.csv");
  s.rate_unit = GyroUnit::kDegS;
  for (auto& column : s.rate)
    for (double& r : column) r *= 3600 / 16.4;
  WriteImuSamples(s, dir.File("degh.csv"));
  const auto r =
      Gyrocal("fit --plan " + plan + " --data " + dir.File("degh.csv") + " --out " + dir.File("u.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("samples scatter by 230 deg/s from one to the next"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(deg/h written as deg_s?)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("set initial_static_s"), std::string::npos) << r.err;
}


// The shipped session's accelerometers through a 50-sample moving average
// (rounded to counts, as a sensor's filter gives them): their successive
// differences are mostly 0, and the noise density was written as 0, which
// Kalibr reads as missing. It is taken from one-second means instead, with
// a warning, and lies near the unfiltered session's.
TEST(ImuCli, AFilteredAccelerometersNoiseDensityIsNotItsDifferences) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR, plan = source + "/testplans/imu_free_rotation.yaml";
  const ImuSamples clean = ReadImuSamples(source + "/data/imu/hand_session.csv");
  ImuSamples s = clean;
  for (int i = 0; i < 3; ++i)
    for (size_t k = 0; k < s.size(); ++k) {
      double sum = 0;
      int n = 0;
      for (size_t j = k >= 25 ? k - 25 : 0; j < std::min(s.size(), k + 25); ++j) sum += clean.acc[i][j], ++n;
      s.acc[i][k] = std::round(sum / n);
    }
  WriteImuSamples(s, dir.File("ma50.csv"));
  const auto density = [&](const std::string& data, std::string* err) {
    const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("n.yaml"), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    *err = r.err;
    const YAML::Node acc = YAML::LoadFile(dir.File("n.yaml"))["accelerometer"]["axes"];
    return acc["x"]["parameters"]["noise_density_m_s2_rt_hz"]["value"].as<double>();
  };
  std::string clean_err, filtered_err;
  const double unfiltered = density(source + "/data/imu/hand_session.csv", &clean_err);
  const double filtered = density(dir.File("ma50.csv"), &filtered_err);
  EXPECT_EQ(clean_err.find("agree with their neighbours"), std::string::npos) << clean_err;
  EXPECT_NE(filtered_err.find("accelerometer x's samples agree with their neighbours"), std::string::npos)
      << filtered_err;
  EXPECT_NEAR(filtered, unfiltered, 0.3 * unfiltered);
}

}  // namespace
}  // namespace gyrocal
