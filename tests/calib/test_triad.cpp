// The triad's geometry and the specific force, against hand computations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "calib/kinematics.h"
#include "calib/model.h"
#include "calib/saturation.h"
#include "calib/time_checks.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

// Each gyro's case frame is right-handed and its IRA is its own unit axis.
TEST(Triad, GyroCaseFramesAreRightHandedAlongTheirOwnAxis) {
  for (int i = 0; i < kTriadAxes; ++i) {
    const auto c = GyroCaseAxes(i);
    EXPECT_EQ(c[2], i);
    const Eigen::Vector3d x = Eigen::Vector3d::Unit(c[0]), y = Eigen::Vector3d::Unit(c[1]);
    EXPECT_EQ(x.cross(y), Eigen::Vector3d::Unit(c[2]));
  }
}

// ia_<IRX> = 1e3 sin ty, ia_<IRY> = -1e3 sin tx cos ty (the input axis'
// components), the inverse undoes it, and the Jacobian is the derivative.
TEST(Triad, IaAnglesAreTheInputAxisComponents) {
  const Eigen::Vector2d theta(2.5, -1.25);  // mrad
  Eigen::Matrix2d jac;
  const Eigen::Vector2d ia = ThetaToIa_mrad(theta, &jac);
  const double mis[2] = {2.5e-3, -1.25e-3};
  const Eigen::Vector3d a_z = InputAxis_U(2, mis);  // gyro z: IRX = X, IRY = Y
  EXPECT_NEAR(ia(0), 1e3 * a_z(0), 1e-12);
  EXPECT_NEAR(ia(1), 1e3 * a_z(1), 1e-12);
  EXPECT_NEAR(ia(0), 1e3 * std::sin(-1.25e-3), 1e-12);
  EXPECT_NEAR(ia(1), -1e3 * std::sin(2.5e-3) * std::cos(-1.25e-3), 1e-12);
  const Eigen::Vector2d back = IaToTheta_mrad(ia);
  EXPECT_NEAR(back(0), theta(0), 1e-12);
  EXPECT_NEAR(back(1), theta(1), 1e-12);
  for (int t = 0; t < 2; ++t) {
    Eigen::Vector2d hi = theta, lo = theta;
    hi(t) += 1e-4;
    lo(t) -= 1e-4;
    const Eigen::Vector2d d = (ThetaToIa_mrad(hi) - ThetaToIa_mrad(lo)) / 2e-4;
    EXPECT_NEAR(jac(0, t), d(0), 1e-9);
    EXPECT_NEAR(jac(1, t), d(1), 1e-9);
  }
  // Gyro x: IRX = Y, IRY = Z, so its ia keys are ia_Y (theta_y) and ia_Z (theta_x).
  EXPECT_EQ(TriadKey(0, ParamIndex("theta_y_mrad")), "ia_Y_mrad");
  EXPECT_EQ(TriadKey(0, ParamIndex("theta_x_mrad")), "ia_Z_mrad");
  EXPECT_EQ(TriadKey(0, ParamIndex("g_IRA_deg_h_per_g")), "g_X_deg_h_per_g");
  EXPECT_EQ(TriadKey(1, ParamIndex("gg_IRX_IRA_deg_h_per_g2")), "gg_YZ_deg_h_per_g2");  // y: IRX = Z, IRA = Y
  EXPECT_EQ(SingleParamOfTriadKey(1, "gg_YZ_deg_h_per_g2"), ParamIndex("gg_IRX_IRA_deg_h_per_g2"));
}

// Gyro x's axis turned 1 mrad (theta_y) towards +Y is 90 deg - 1 mrad from
// gyro y's; the matrix holds the axes, a_x . e_Y = sin(1 mrad), over
// (1 + eps_K).
TEST(Triad, InterAxisAngleAndMatrixByHand) {
  TriadSpec t;
  t.axes[0].Param("theta_y_mrad").value = 1.0;  // gyro x leans to +Y (its IRX)
  t.axes[1].Param("eps_K_ppm").value = 1000.0;
  DeriveTriadTerms(&t);
  EXPECT_NEAR(t.inter_axis_angles_deg[0].value, 90.0 - units::RadToDeg(1e-3), 1e-9);
  EXPECT_NEAR(t.inter_axis_angles_deg[1].value, 90.0, 1e-9);
  EXPECT_NEAR(t.scale_misalignment(0, 1), std::sin(1e-3), 1e-15);
  EXPECT_NEAR(t.scale_misalignment(1, 1), 1.0 / 1.001, 1e-12);
}

// An ia angle whose theta has a sigma keeps it when the other theta has
// none (a plan that turns the table about one cross axis only): a zero in
// the missing one's place gave the known one a sigma of 0. And a triad's
// angles take the two thetas' sigmas uncorrelated where no covariance is
// given (a plan check's prediction): xy rests on one angle of each gyro,
// sqrt(0.1^2 + 0.1^2) mrad.
TEST(Triad, AnIaSigmaStandsWithoutTheOtherAndAnglesTakeSigmasAlone) {
  Spec gyro;
  gyro.Param("theta_x_mrad").sigma = 0.3;
  const std::array<Estimate, 2> ia = IaEstimates(gyro);
  EXPECT_FALSE(ia[0].sigma) << "ia_<IRX> rests on theta_y, which has no sigma";
  ASSERT_TRUE(ia[1].sigma);
  EXPECT_NEAR(*ia[1].sigma, 0.3, 1e-12);
  TriadSpec t;
  for (Spec& s : t.axes) s.Param("theta_x_mrad").sigma = s.Param("theta_y_mrad").sigma = 0.1;
  DeriveTriadTerms(&t);
  for (const Estimate& e : t.inter_axis_angles_deg) {
    ASSERT_TRUE(e.sigma);
    EXPECT_NEAR(*e.sigma, units::RadToDeg(std::sqrt(2.0) * 0.1e-3), 1e-9);
  }
}

Plan OneStationPlan(double rate_deg_s, const Eigen::Vector3d& table_axis_L, const Eigen::Vector3d& offset_m) {
  Plan p;
  p.sample_rate_hz = 100;
  Station st;
  st.id = "s";
  st.C_L_RA0 = Eigen::Matrix3d::Identity();  // IRX east, IRY north, IRA up
  st.table_axis_L = table_axis_L;
  st.table_rate_deg_s = rate_deg_s;
  st.duration_s = 1;
  st.offset_from_table_axis_RA_m = offset_m;
  p.Append(st);
  return p;
}

// A table turning about north a whole number of turns: gravity spins in the
// IRX-IRA plane, its mean is zero there and f_X^2, f_A^2 average to 1/2.
TEST(SpecificForce, WholeTurnsAboutAHorizontalAxisAverageByHand) {
  const Plan p = OneStationPlan(90.0, Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero());
  const StationKinematics kin(p, p.stations[0]);
  Eigen::Vector3d f;
  std::array<double, 6> ff;
  kin.MeanSpecificForce(0.0, 0.01, 400, &f, &ff);  // 4 s at 90 deg/s: one turn
  EXPECT_NEAR(f.norm(), 0.0, 1e-12);
  EXPECT_NEAR(ff[0], 0.5, 1e-12);  // XX
  EXPECT_NEAR(ff[1], 0.0, 1e-12);  // YY
  EXPECT_NEAR(ff[2], 0.5, 1e-12);  // AA
  EXPECT_NEAR(ff[4], 0.0, 1e-12);  // XA
  // At rest: 1 g along up (IRA), its products 1 and 0.
  const Plan rest = OneStationPlan(0.0, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
  StationKinematics(rest, rest.stations[0]).MeanSpecificForce(0.0, 0.01, 100, &f, &ff);
  EXPECT_NEAR((f - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(ff[2], 1.0, 1e-15);
}

// 0.1 m off a vertical table axis along IRX at 360 deg/s: the centripetal
// acceleration w^2 r = (2 pi)^2 0.1 m/s^2 points at the axis, -IRX.
TEST(SpecificForce, CentripetalForceOffTheTableAxis) {
  const Plan p = OneStationPlan(360.0, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.1, 0, 0.05));
  const StationKinematics kin(p, p.stations[0]);
  const Eigen::Vector3d f = kin.SpecificForce_RA_g(1.0, 0.0);
  EXPECT_NEAR(f(0), -std::pow(2 * units::kPi, 2) * 0.1 / 9.80665, 1e-12);
  EXPECT_NEAR(f(1), 0.0, 1e-15);
  EXPECT_NEAR(f(2), 1.0, 1e-15);  // the offset along the axis adds nothing
}

// The g-terms enter the drift as sum g_j f_j + sum gg_jk f_j f_k.
TEST(SpecificForce, GTermsInTheDriftByHand) {
  double bias[kBiasSize] = {};
  bias[kBias_deg_h] = 5;
  bias[kG_IRA_deg_h_per_g] = 30;
  bias[kG_IRX_deg_h_per_g] = -4;
  bias[kGG_XA_deg_h_per_g2] = 2;
  ModelConditions c;
  c.SetSpecificForce(Eigen::Vector3d(0.6, 0, 0.8));
  EXPECT_NEAR(Drift_deg_h(bias, c), 5 + 30 * 0.8 - 4 * 0.6 + 2 * 0.48, 1e-12);
}

// ---- The saturation check (calib/saturation.h), on hand-made series. ----

// A station at +300 deg/s clipped at 299.5 (every sample the one value), a
// rest station and a -300 one clipped at -299.5, 100 Hz.
struct Series {
  std::vector<double> t, v;
  std::vector<std::string> label;
  void Add(const std::string& id, int n, const std::function<double(int)>& value) {
    for (int k = 0; k < n; ++k) {
      t.push_back(0.01 * static_cast<double>(t.size()));
      v.push_back(value(k));
      label.push_back(id);
    }
  }
};

// A little noise of a known pattern (deterministic), +-0.02 deg/s.
double Wiggle(int k) { return 0.02 * std::sin(0.7 * k + 0.3 * k * k); }

TEST(Saturation, AClippedStationIsNamedWithItsTimesAndCount) {
  Series s;
  s.Add("rest", 500, [](int k) { return Wiggle(k); });
  s.Add("x-sf+300", 600, [](int k) { return std::min(299.5, 300.0 + Wiggle(k)); });
  s.Add("x-sf-300", 400, [](int k) { return std::max(-299.5, -300.0 + Wiggle(k)); });
  const auto runs = FindSaturation({"rate_x_deg_s"}, s.t, s.v, s.label);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].label, "x-sf+300");
  EXPECT_EQ(runs[0].kind, SaturationKind::kAtExtreme);
  EXPECT_EQ(runs[0].value, 299.5);
  EXPECT_EQ(runs[0].samples, 600);
  EXPECT_DOUBLE_EQ(runs[0].t0_s, 5.0);   // the 501st sample at 100 Hz
  EXPECT_DOUBLE_EQ(runs[0].t1_s, 10.99);
  EXPECT_EQ(runs[1].label, "x-sf-300");
  EXPECT_EQ(runs[1].value, -299.5);
  EXPECT_EQ(runs[1].samples, 400);
  EXPECT_EQ(SaturationNote(runs[0]),
            "rate_x_deg_s saturated at 299.5 deg/s in station x-sf+300 from 5.0 s to 11.0 s (600 samples)");
}

// Half the samples clipped (the rate at the limit, noise either side): no
// long run, but a pile-up at the extreme, so it is named with its count.
TEST(Saturation, APartlyClippedStationPilesUpAtTheExtreme) {
  Series s;
  s.Add("rest", 300, [](int k) { return Wiggle(k); });
  s.Add("hi", 400, [](int k) { return std::min(299.5, 299.5 + (k % 2 ? 0.01 : -0.01) * (1 + k % 3)); });
  const auto runs = FindSaturation({"rate_x_deg_s"}, s.t, s.v, s.label);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].label, "hi");
  EXPECT_EQ(runs[0].samples, 200 + 0);  // the odd k (the even ones are below the clip)
}

// A quantized MEMS output (LSB 0.0625 deg/s, white noise of half an LSB):
// long runs of one code everywhere, and tens of samples at the top code,
// but its extremes are a thinning tail, so nothing is named; nor a code
// held for a whole station in the middle of the range.
TEST(Saturation, AQuantizedOutputDoesNotFire) {
  const double lsb = 0.0625;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5 * lsb);
  auto quantized = [&](double rate, int) { return lsb * std::round((rate + noise(rng)) / lsb); };
  Series s;
  s.Add("rest", 2000, [&](int k) { return quantized(0.0, k); });
  s.Add("top", 20000, [&](int k) { return quantized(100.0, k); });
  s.Add("bottom", 20000, [&](int k) { return quantized(-100.0, k); });
  EXPECT_TRUE(FindSaturation({"rate_x_deg_s"}, s.t, s.v, s.label).empty());
  // The test has teeth: the top code holds tens of samples, and the same
  // series clipped at its station's middle code (the rate at the limit) is
  // named.
  const double top = *std::max_element(s.v.begin(), s.v.end());
  EXPECT_GE(std::count(s.v.begin(), s.v.end(), top), kSaturationMinSamples);
  for (double& v : s.v) v = std::min(v, 100.0);
  const auto clipped = FindSaturation({"rate_x_deg_s"}, s.t, s.v, s.label);
  ASSERT_EQ(clipped.size(), 1u);
  EXPECT_EQ(clipped[0].label, "top");
  EXPECT_EQ(clipped[0].value, 100.0);
  // A coarse code held for a whole rest station in the middle: no extreme.
  Series flat;
  flat.Add("lo", 300, [&](int k) { return -50.0 + Wiggle(k); });
  flat.Add("rest", 3000, [](int) { return 0.0625; });
  flat.Add("hi", 300, [&](int k) { return 50.0 + Wiggle(k); });
  EXPECT_TRUE(FindSaturation({"rate_x_deg_s"}, flat.t, flat.v, flat.label).empty());
  // Nine samples at the extreme: under kSaturationMinSamples, chance.
  Series few;
  few.Add("a", 100, [](int k) { return k < 9 ? 5.0 : Wiggle(k); });
  EXPECT_TRUE(FindSaturation({"rate_x_deg_s"}, few.t, few.v, few.label).empty());
  few.Add("b", 1, [](int) { return 5.0; });  // the tenth
  EXPECT_EQ(FindSaturation({"rate_x_deg_s"}, few.t, few.v, few.label).size(), 2u);
  // Noise-free data: every station one value, the top one too; nothing
  // tells a clip from the rate.
  Series noise_free;
  noise_free.Add("a", 100, [](int) { return 15.0411; });
  noise_free.Add("b", 100, [](int) { return 1e-15; });
  noise_free.Add("c", 100, [](int) { return -3.0; });
  EXPECT_TRUE(FindSaturation({"rate_deg_h"}, noise_free.t, noise_free.v, noise_free.label).empty());
  noise_free.Add("ramp", 100, [](int k) { return 0.01 * k; });  // one station moving, smoothly
  EXPECT_TRUE(FindSaturation({"rate_deg_h"}, noise_free.t, noise_free.v, noise_free.label).empty());
  // Noisy stations beside the constant ones: those at the ends are clips.
  noise_free.Add("d", 100, [](int k) { return 1 + Wiggle(k); });
  noise_free.Add("e", 100, [](int k) { return 2 + Wiggle(k); });
  const auto ends = FindSaturation({"rate_deg_h"}, noise_free.t, noise_free.v, noise_free.label);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(ends[0].label, "a");
  EXPECT_EQ(ends[1].label, "c");
  // One value only is constant data, not a clip.
  Series constant;
  constant.Add("a", 100, [](int) { return 1.0; });
  EXPECT_TRUE(FindSaturation({"rate_x_deg_s"}, constant.t, constant.v, constant.label).empty());
}

// With a full scale, samples at or beyond 99% of it are named (here in a
// deg/h column: 297 deg/s is 1069200 deg/h).
TEST(Saturation, NearTheFullScaleInTheColumnsUnit) {
  Series s;
  s.Add("rest", 100, [](int k) { return 3600 * Wiggle(k); });
  s.Add("hi", 100, [](int k) { return 3600 * (296.99 + (k == 40 ? 0.5 : 0.0) + (k == 60 ? 0.02 : 0.0)); });
  const SaturationColumn deg_h{"rate_deg_h", "deg/h", 1.0 / 3600};
  EXPECT_TRUE(FindSaturation(deg_h, s.t, s.v, s.label).empty());  // no full scale given
  EXPECT_TRUE(FindSaturation(deg_h, s.t, s.v, s.label, 400.0).empty());
  const auto runs = FindSaturation(deg_h, s.t, s.v, s.label, 300.0);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].kind, SaturationKind::kNearFullScale);
  EXPECT_EQ(runs[0].samples, 2);
  EXPECT_DOUBLE_EQ(runs[0].t0_s, 1.40);
  EXPECT_DOUBLE_EQ(runs[0].t1_s, 1.60);
  EXPECT_EQ(SaturationNote(runs[0]),
            "rate_deg_h reaches 1.07096e+06 deg/h, at or beyond 99% of its full scale 1.08e+06 deg/h, in station hi "
            "from 1.4 s to 1.6 s (2 samples)");
}

// Streaming gives what the series gives, whatever max it met first; a new
// max forgets the runs at the old one.
TEST(Saturation, StreamedAsASeries) {
  SaturationScan scan({"rate_y_deg_s"});
  for (int k = 0; k < 20; ++k) scan.Add(0.01 * k, 10.0, "a");  // a max, later passed
  for (int k = 0; k < 30; ++k) scan.Add(1 + 0.01 * k, -1.0 + Wiggle(k), "b");
  for (int k = 0; k < 25; ++k) scan.Add(2 + 0.01 * k, 11.0, "c");  // 25 at 11 outnumber 20 at 10
  const auto runs = scan.Finish();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].label, "c");
  EXPECT_EQ(runs[0].samples, 25);
  EXPECT_EQ(runs[0].value, 11.0);
}

// ---- The time column's unit (calib/time_checks.h). ----

TEST(TimeUnit, MillisecondsUnderASecondsHeaderAreNamed) {
  EXPECT_EQ(LikelyTimeUnit(10.0, 100.0), "ms");
  EXPECT_EQ(LikelyTimeUnit(1000.0, 1000.0 / 1000.0 * 1.0), "ms");  // 1 Hz at 1000 ms
  EXPECT_EQ(LikelyTimeUnit(1.0, 1000.0), "ms");                    // 1 kHz: 1 ms a row
  EXPECT_EQ(LikelyTimeUnit(1e4, 100.0), "us");
  EXPECT_EQ(LikelyTimeUnit(0.01, 100.0), "");
  EXPECT_EQ(LikelyTimeUnit(0.02, 100.0), "");   // a rate of half the plan's: another check names it
  EXPECT_EQ(LikelyTimeUnit(1e-5, 100.0, 1e3), "s");  // seconds under time_ms: steps of 0.01 "ms"
  // The check: the median of the first steps, a gap among them ignored.
  testing::ExpectError([] {
    TimeUnitCheck c("d.csv", "time_s", 100.0);
    for (int k = 0; k < 40; ++k) c.Add(10.0 * k + (k > 3 ? 5000.0 : 0.0), 2 + k);
  }, "d.csv", 2 + kTimeUnitSteps,
     "time_s rises by 10 per sample where the plan's 100 Hz gives 0.01 s: the column holds milliseconds (ms), not "
     "seconds");
  TimeUnitCheck ok("d.csv", "time_s", 100.0);
  for (int k = 0; k < 40; ++k) ok.Add(0.01 * k + (k == 5 ? 20.0 : 0.0), 2 + k);
  ok.Finish();
  // Short data is checked at Finish.
  TimeUnitCheck shorter("d.csv", "time_s", 1000.0);
  for (int k = 0; k < 4; ++k) shorter.Add(1.0 * k, 2 + k);
  testing::ExpectError([&] { shorter.Finish(); }, "d.csv", 5, "time_s rises by 1 per sample where the plan's 1000 Hz gives 0.001 s");
  // The whole message, and the reader's way to read the column so at its end.
  TimeUnitCheck with_fix("d.csv", "t", 100.0, 1.0, [](const std::string& u) { return "map it as time_" + u; });
  try {
    for (int k = 0; k < 40; ++k) with_fix.Add(1e4 * k, 2 + k);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.problem(), "t rises by 10000 per sample where the plan's 100 Hz gives 0.01 s: the column holds "
                           "microseconds (us), not seconds: map it as time_us");
  }
}

}  // namespace
}  // namespace gyrocal
