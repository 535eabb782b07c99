// An IMU without a table (estimators/imu_fit.h) on sessions from the
// simulator written apart from it (calib/simulate_imu.h), and the model's
// pieces against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/error.h"
#include "calib/pose_detection.h"
#include "calib/simulate_imu.h"
#include "calib/units.h"
#include "estimators/imu_fit.h"

namespace gyrocal {
namespace {

// WGS 84's published equatorial and polar normal gravity (NIMA TR8350.2
// Table 3.4), and the closed form evaluated apart (Python) at 45 deg, 1 km.
TEST(ImuModel, NormalGravityIsWgs84) {
  EXPECT_NEAR(NormalGravity_m_s2(0, 0), 9.7803253359, 1e-10);
  EXPECT_NEAR(NormalGravity_m_s2(90, 0), 9.8321849378, 1e-9);
  EXPECT_NEAR(NormalGravity_m_s2(-90, 0), 9.8321849378, 1e-9);
  EXPECT_NEAR(NormalGravity_m_s2(45, 1000), 9.803112943552659, 1e-10);
}

TEST(ImuModel, AccelerometerInverseUndoesTheForwardModel) {
  const std::array<double, kAccelParams> p = {1002.0, 997.0, 1004.0, 40, -65, 110, 2e-3, -3e-3, 1.5e-3};
  const Eigen::Vector3d f(3.1, -7.2, 5.5);
  EXPECT_LT((AccelForce_m_s2(p.data(), AccelRaw(p.data(), f)) - f).norm(), 1e-12);
  // The frame's convention: x along X, y in the XY plane, unit rows.
  const Eigen::Matrix3d a = AccelAxes(p.data());
  EXPECT_DOUBLE_EQ(a(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(a(1, 2), 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.row(i).norm(), 1.0, 1e-15);
}

TEST(ImuModel, QuaternionStepsAddUpToTheTurn) {
  // 90 deg/s about Z for 1 s in 100 steps: a quarter turn, exactly.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d w(0, 0, units::DegToRad(90.0));
  for (int k = 0; k < 100; ++k) q = RotateByRate(q, w, 0.01);
  EXPECT_NEAR(Eigen::AngleAxisd(q).angle(), units::kPi / 2, 1e-12);
  EXPECT_NEAR((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

ImuTruth MemsTruth() {
  ImuTruth t;
  ImuCalibration& c = t.calibration;
  c.acc_unit = AccelUnit::kMS2, c.rate_unit = GyroUnit::kDegS;
  c.accel = {1.002, 0.997, 1.004, 0.05, -0.08, 0.12, 2e-3, -3e-3, 1.5e-3};
  c.gyro = {3000, 2e-3, -1e-3, -5000, -1.5e-3, 3e-3, 2000, 1e-3, 2.5e-3};
  c.gyro_drift[0][kBias_deg_h] = 500, c.gyro_drift[1][kBias_deg_h] = -300, c.gyro_drift[2][kBias_deg_h] = 800;
  c.gyro_drift[0][kG_IRA_deg_h_per_g] = 200;
  c.gyro_per_deg_h = 1.0 / units::kSecondsPerHour;
  t.acc_noise = 0.01, t.gyro_N_deg_rt_h = 0.3, t.gyro_B_deg_h = 10;
  return t;
}

ImuPlan PlanFor(const ImuSessionOptions& o) {
  ImuPlan p;
  p.path = "(test plan)";
  p.latitude_deg = o.latitude_deg;
  p.gravity_m_s2 = o.gravity_m_s2, p.gravity_source = "given";
  p.sample_rate_hz = o.sample_rate_hz;
  return p;
}

TEST(ImuPoses, TheDetectorFindsEveryPoseOfAHandSession) {
  ImuSessionOptions o;
  const ImuSamples s = SimulateImuSession(MemsTruth(), o);
  const StillnessScores scores = ComputeStillness(s, 1.0, 30.0);
  const std::vector<StaticPose> poses = FindStaticPoses(s, scores, 4.0, 2.0);
  EXPECT_EQ(poses.size(), 36u);
  EXPECT_EQ(poses.front().begin, 0);
  EXPECT_GT(poses.front().duration_s(), 38.0);  // the 40 s start, less half a window
}

TEST(ImuFit, RecoversAMemsUnitFromAHandSessionWithinItsSigmas) {
  const ImuTruth truth = MemsTruth();
  ImuSessionOptions o;
  o.seed = 3;
  std::array<double, 3> session_drift{};
  const ImuSamples s = SimulateImuSession(truth, o, &session_drift);
  const ImuFit fit = FitImuSession(PlanFor(o), s);
  EXPECT_EQ(fit.poses.size(), 36u);
  EXPECT_EQ(fit.rotations.size(), 35u);
  for (int j = 0; j < kAccelParams; ++j)
    EXPECT_LT(std::abs(fit.calibration.accel[j] - truth.calibration.accel[j]), 4.0 * std::sqrt(fit.accel.covariance(j, j)))
        << "accelerometer parameter " << j;
  for (int j = 0; j < kGyroParams; ++j)
    EXPECT_LT(std::abs(fit.calibration.gyro[j] - truth.calibration.gyro[j]), 4.0 * std::sqrt(fit.gyro_covariance(j, j)))
        << "gyro parameter " << j;
  for (int i = 0; i < 3; ++i) {
    const Estimate& b = fit.gyros.axes[i].Param("bias_deg_h");
    EXPECT_LT(std::abs(b.value - truth.calibration.gyro_drift[i][kBias_deg_h] - session_drift[i]), 4.0 * *b.sigma);
  }
  // Gyro x's g-term along its input axis is found; the others are not kept.
  const Estimate& g = fit.gyros.axes[0].Param("g_IRA_deg_h_per_g");
  ASSERT_TRUE(g.sigma);
  EXPECT_LT(std::abs(g.value - 200.0), 4.0 * *g.sigma);
  EXPECT_TRUE(fit.gyros.axes[1].Param("g_IRA_deg_h_per_g").not_significant);
  // Sigmas of the size the benchmark measures (bench/imu_honesty.cpp).
  EXPECT_NEAR(std::sqrt(fit.gyro_covariance(0, 0)), 39.0, 12.0);     // eps_K, ppm
  EXPECT_NEAR(std::sqrt(fit.accel.covariance(6, 6)), 6e-5, 2e-5);  // y.ia_X, rad
}

TEST(ImuFit, TheRotationsSenseComesFromTheData) {
  // Every turn the other way round (the same session mirrored in time is
  // not a session; a gyro negated is): gyro z counting the other way is
  // named, never fitted as a scale near -1.
  ImuSessionOptions o;
  ImuSamples s = SimulateImuSession(MemsTruth(), o);
  for (double& r : s.rate[2]) r = -r;
  try {
    FitImuSession(PlanFor(o), s);
    FAIL() << "a negated gyro was fitted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gyro z reads the other way"), std::string::npos) << e.what();
  }
}

std::string FitError(const ImuPlan& plan, const ImuSamples& s) {
  try {
    FitImuSession(plan, s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The unit mix-ups that would still fit are refused by name: time in ms,
// rad/s written as deg_s, g written as m_s2.
TEST(ImuFit, AUnitWrittenAsAnotherIsNamed) {
  ImuSessionOptions o;
  const ImuSamples good = SimulateImuSession(MemsTruth(), o);
  ImuSamples ms = good;
  for (double& t : ms.t_s) t *= 1000.0;
  EXPECT_NE(FitError(PlanFor(o), ms).find("is time_s in another unit"), std::string::npos);
  ImuSamples rad = good;
  for (auto& r : rad.rate)
    for (double& x : r) x = units::DegToRad(x);
  EXPECT_NE(FitError(PlanFor(o), rad).find("rad/s written as deg_s?"), std::string::npos) << FitError(PlanFor(o), rad);
  ImuSamples g = good;
  for (auto& a : g.acc)
    for (double& x : a) x /= 9.80665;
  EXPECT_NE(FitError(PlanFor(o), g).find("g written as m_s2?"), std::string::npos) << FitError(PlanFor(o), g);
}

// Faults in a real log: a burst of spikes inside a pose is left out of its
// means and named; a spike and a gap inside turns: the turn the spike spoils
// is left out and named, the gap named; the fit stays within its sigmas.
TEST(ImuFit, SpikesAndGapsAreNamedAndTheFitDoesNotRestOnThem) {
  const ImuTruth truth = MemsTruth();
  ImuSessionOptions o;
  o.seed = 3;
  std::array<double, 3> drift{};
  ImuSamples s = SimulateImuSession(truth, o, &drift);
  const ImuFit clean = FitImuSession(PlanFor(o), s);
  const StaticPose& p7 = clean.poses[6];
  for (int k = 0; k < 5; ++k) s.rate[1][p7.begin + 100 + 3 * k] += 300.0, s.acc[2][p7.begin + 101 + 3 * k] += 40;
  const int64_t in_turn = clean.poses[11].end + 30;
  s.rate[0][in_turn] += 1500.0;  // deg/s: 15 deg in one sample
  const int64_t in_turn2 = clean.poses[20].end + 20;
  s.t_s.erase(s.t_s.begin() + in_turn2, s.t_s.begin() + in_turn2 + 8);  // 8 samples dropped
  for (auto* c : {&s.acc, &s.rate})
    for (auto& v : *c) v.erase(v.begin() + in_turn2, v.begin() + in_turn2 + 8);
  const ImuFit fit = FitImuSession(PlanFor(o), s);
  std::string warnings;
  for (const std::string& w : fit.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("pose 7"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("rotation 12 ("), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("left out of the fit"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("rotation 21: a gap of"), std::string::npos) << warnings;
  EXPECT_TRUE(fit.rotations[11].left_out);
  for (int j = 0; j < kGyroParams; ++j)
    EXPECT_LT(std::abs(fit.calibration.gyro[j] - truth.calibration.gyro[j]), 4.0 * std::sqrt(fit.gyro_covariance(j, j)))
        << "gyro parameter " << j;
  const Estimate& b = fit.gyros.axes[1].Param("bias_deg_h");
  EXPECT_LT(std::abs(b.value - truth.calibration.gyro_drift[1][kBias_deg_h] - drift[1]), 4.0 * *b.sigma);
}

// The Ferraris method (known_rotations): six holds and a full turn about
// each axis, each turn the way a coin said (the sense comes from the data).
ImuPlan FerrarisPlan(const ImuSessionOptions& o) {
  ImuPlan p = PlanFor(o);
  p.procedure = ImuProcedure::kKnownRotations;
  const char* holds[6] = {"z_up", "z_down", "x_up", "x_down", "y_up", "y_down"};
  const Eigen::Vector3d ups[6] = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  for (int h = 0; h < 6; ++h) {
    ImuStation st;
    st.id = holds[h], st.up_case = ups[h];
    p.stations.push_back(st);
  }
  const char* turns[3] = {"x_rot", "y_rot", "z_rot"};
  for (int a = 0; a < 3; ++a) {
    ImuStation st;
    st.id = turns[a], st.rotation = true, st.axis_case = Eigen::Vector3d::Unit(a), st.angle_deg = 360;
    p.stations.push_back(st);
  }
  return p;
}

TEST(ImuFit, TheFerrarisMethodRecoversTheUnitWithinItsSigmas) {
  const ImuTruth truth = MemsTruth();
  int within = 0, total = 0;
  for (uint64_t seed : {1, 2, 3}) {
    ImuSessionOptions o;
    o.seed = seed, o.known_rotations = true, o.pose_s = 10.0, o.peak_rate_deg_s = 120;
    const ImuSamples s = SimulateImuSession(truth, o);
    const ImuFit fit = FitImuSession(FerrarisPlan(o), s);
    EXPECT_EQ(fit.poses.size(), 6u);
    EXPECT_EQ(fit.rotations.size(), 3u);
    for (const ImuRotation& r : fit.rotations) EXPECT_NEAR(std::abs(r.angle_deg), 360.0, 1e-9);
    for (int j = 0; j < kGyroParams; ++j, ++total)
      within += std::abs(fit.calibration.gyro[j] - truth.calibration.gyro[j]) < 3.0 * std::sqrt(fit.gyro_covariance(j, j));
    for (int j = 0; j < 3; ++j)
      EXPECT_LT(std::abs(fit.calibration.accel[j] - truth.calibration.accel[j]), 4.0 * std::sqrt(fit.accel.covariance(j, j)));
    for (int j = 0; j < kGyroParams; ++j)
      EXPECT_LT(std::abs(fit.calibration.gyro[j] - truth.calibration.gyro[j]), 4.0 * std::sqrt(fit.gyro_covariance(j, j)))
          << "seed " << seed << " gyro parameter " << j << " = " << fit.calibration.gyro[j];
  }
  EXPECT_GE(within, total - 2);
}

// The hand settles for 0.3 s before the session's still start: within one
// detector window (1 s), at 100 Hz and at 400 Hz alike; 3 s of it is not a
// still start, and is named.
TEST(ImuFit, ASettlingStartIsJudgedInSecondsNotSamples) {
  for (double rate_hz : {100.0, 400.0}) {
    ImuSessionOptions o;
    o.sample_rate_hz = rate_hz;
    for (double settle_s : {0.3, 3.0}) {
      ImuSamples s = SimulateImuSession(MemsTruth(), o);
      for (size_t i = 0; s.t_s[i] - s.t_s[0] < settle_s; ++i)
        s.rate[0][i] += 2000.0 * std::sin(20.0 * s.t_s[i]);  // a wobble about x
      ImuPlan plan = PlanFor(o);
      plan.initial_static_s = 30;
      if (settle_s < 1) {
        try {
          FitImuSession(plan, s);
        } catch (const Error& e) {
          ADD_FAILURE() << rate_hz << " Hz: " << e.what();
        }
      } else {
        try {
          FitImuSession(plan, s);
          ADD_FAILURE() << rate_hz << " Hz: a 3 s settling start fitted";
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("does not start still"), std::string::npos) << e.what();
        }
      }
    }
  }
}

// The still start ends where the first turn begins (the simulator's
// initial_s), to within the few samples a 3 deg/s window mean takes to show.
TEST(ImuPoses, TheStillStartEndsAtTheFirstTurn) {
  for (double initial_s : {25.0, 40.0}) {
    ImuSessionOptions o;
    o.initial_s = initial_s, o.poses = 4;
    const ImuSamples s = SimulateImuSession(MemsTruth(), o);
    const ImuPlan plan = PlanFor(o);
    const double rate_limit = 3.0 * NominalGyroScalePerDegH(s.rate_unit, plan) * units::kSecondsPerHour;
    const StillStart st = FindStillStart(s, 1.0, 0.05 * plan.gravity_m_s2 * NominalAccelScale(s.acc_unit, plan),
                                         rate_limit);
    EXPECT_TRUE(st.departs);
    EXPECT_GT(st.still_s, initial_s);
    EXPECT_LT(st.still_s, initial_s + 0.3);
  }
}

// initial_static_s running 5 s into the first turn is refused by name; the
// simulated unit is still for its first 40 s.
TEST(ImuFit, AnInitialIntervalIntoTheFirstTurnIsNamed) {
  ImuSessionOptions o;
  const ImuSamples s = SimulateImuSession(MemsTruth(), o);
  ImuPlan plan = PlanFor(o);
  plan.initial_static_s = 45;
  try {
    FitImuSession(plan, s);
    FAIL() << "fitted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("initial_static_s (45 s) is longer than the log's still start: the log is "
                                         "still for the first 40."),
              std::string::npos)
        << e.what();
  }
}

TEST(ImuFit, TooFewPosesIsAClearError) {
  ImuSessionOptions o;
  o.poses = 8;
  const ImuSamples s = SimulateImuSession(MemsTruth(), o);
  try {
    FitImuSession(PlanFor(o), s);
    FAIL() << "8 poses were fitted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("static poses"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gyrocal
