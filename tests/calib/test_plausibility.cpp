// Tests of calib/plausibility.h on hand-made bins.
#include <gtest/gtest.h>

#include "calib/error.h"
#include "calib/plausibility.h"

namespace gyrocal {
namespace {

Plan TwoStations() {
  Plan p;
  p.sample_rate_hz = 10;
  for (const char* id : {"r+100", "still"}) {
    Station st;
    st.id = id;
    st.duration_s = 10;
    p.Append(st);
  }
  return p;
}

// A bin of `station` whose case rate about IRA is reference_deg_h and whose
// mean output is output_deg_h.
Bin MakeBin(int station, double reference_deg_h, double output_deg_h) {
  Bin b;
  b.station = station;
  b.samples = 100;
  b.omega_RA_deg_h = Eigen::Vector3d(1.0, -2.0, reference_deg_h);
  b.mean_output_deg_h = output_deg_h;
  return b;
}

std::string Refusal(const std::vector<Bin>& bins) {
  try {
    CheckOutputScale(TwoStations(), bins, "d.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Plausibility, SoundGyroPasses) {
  // 100 deg/s, eps_K 2000 ppm, bias 6 deg/h: ratio 0.998.
  const double ref = 360000.0, out = (ref + 6.0) / 1.002;
  EXPECT_EQ(Refusal({MakeBin(0, ref, out), MakeBin(1, 15.0, 21.0)}), "");
  const auto r = OutputToReferenceRatios({MakeBin(0, ref, out), MakeBin(1, 15.0, 21.0)});
  ASSERT_EQ(r.size(), 1u);  // the static station's 15 deg/h is too small to judge
  EXPECT_NEAR(r[0].ratio, out / ref, 1e-15);
}

TEST(Plausibility, UnitFactorsAndSignAreNamed) {
  const double ref = 360000.0;
  const std::string big = Refusal({MakeBin(0, ref, ref * 3600.0 * 0.998)});
  EXPECT_NE(big.find("d.csv: station r+100: "), std::string::npos) << big;
  EXPECT_NE(big.find("3600x larger"), std::string::npos) << big;
  EXPECT_NE(big.find("(unit)"), std::string::npos) << big;
  EXPECT_NE(Refusal({MakeBin(0, ref, ref / 3600.0)}).find("3600x smaller"), std::string::npos);
  EXPECT_NE(Refusal({MakeBin(0, ref, ref * 57.2958)}).find("57.2958x larger"), std::string::npos);
  EXPECT_NE(Refusal({MakeBin(0, ref, ref / 60.0)}).find("60x smaller"), std::string::npos);
  const std::string sign = Refusal({MakeBin(0, ref, -ref)});
  EXPECT_NE(sign.find("opposite sign"), std::string::npos) << sign;
  EXPECT_NE(sign.find("(sign)"), std::string::npos) << sign;
  // A gyro 20% off is wrong, but not by a unit: left to the fit. 57.3 and 60
  // lie 5% apart: the nearest factor is named.
  EXPECT_NE(Refusal({MakeBin(0, ref, ref * 60.0)}).find("60x larger"), std::string::npos);
  EXPECT_EQ(Refusal({MakeBin(0, ref, 1.2 * ref)}), "");
}

// An output 100 times its input at every rate station is no gyro's scale
// error: an analog or count output read as a rate. Named with the factor
// and the unit hint, before a fit that would not converge.
TEST(Plausibility, ACommonFactorOfTwoOrMoreIsAUnit) {
  const double ref = 360000.0;
  const auto two_rates = [&](double factor) {
    return std::vector<Bin>{MakeBin(0, ref, factor * ref + 6), MakeBin(1, -ref, -factor * ref + 6)};
  };
  std::string why;
  try {
    CheckOutputScale(TwoStations(), two_rates(100.0), "d.csv");
  } catch (const Error& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("d.csv: at every rate station the output is 100 times the reference rate"), std::string::npos)
      << why;
  EXPECT_NE(why.find("--scale rate=K:UNIT) (unit)"), std::string::npos) << why;
  EXPECT_NE(Refusal(two_rates(1.0 / 250)).find("the output is 0.00401"), std::string::npos);
  EXPECT_EQ(Refusal(two_rates(1.9)), "");  // under 2: left to the fit's plausible ranges
}

TEST(Plausibility, ParameterOutsideItsRange) {
  std::array<double, kParams.size()> v{};
  std::array<bool, kParams.size()> det{};
  det[0] = true;
  v[0] = -999721.7;  // eps_K_ppm of deg/h data labelled deg/s
  ASSERT_TRUE(ImplausibleParameter(v, det).has_value());
  EXPECT_EQ(*ImplausibleParameter(v, det), 0);
  v[0] = 2000;
  EXPECT_FALSE(ImplausibleParameter(v, det).has_value());
  v[1] = 1e6;  // not determined: not judged
  EXPECT_FALSE(ImplausibleParameter(v, det).has_value());
}

// A noisy value past the edge is not a mistake: eps_K from static
// positions alone (the Earth rate carries it) of 1.2e4 +/- 5e3 ppm is within
// 3 sigma of the tactical 1e4 ppm, while the unit slip's -999721.7 +/- 5e3
// is 198 sigma beyond it.
TEST(Plausibility, ANoisyValuePastTheEdgeIsNotRefused) {
  std::array<double, kParams.size()> v{}, sigma{};
  std::array<bool, kParams.size()> det{};
  det[0] = true;
  sigma[0] = 5e3;
  v[0] = 1.2e4;
  EXPECT_TRUE(ImplausibleParameter(v, det).has_value());  // without its sigma
  EXPECT_FALSE(ImplausibleParameter(v, det, Grade::kTactical, &sigma).has_value());
  v[0] = 1e4 + 3 * 5e3 + 1;  // just past 3 sigma
  EXPECT_EQ(ImplausibleParameter(v, det, Grade::kTactical, &sigma), std::optional<int>(0));
  v[0] = -999721.7;
  EXPECT_EQ(ImplausibleParameter(v, det, Grade::kTactical, &sigma), std::optional<int>(0));
}

}  // namespace
}  // namespace gyrocal
