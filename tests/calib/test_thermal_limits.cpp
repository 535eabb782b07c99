// The thermal limits (bias and scale-factor error over a temperature
// range) against hand-computed worst points and sigmas, their verdicts,
// extrapolation, undetermined terms, and the limits file's T_range_C.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/accept.h"
#include "calib/thermal.h"
#include "io/limits_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

// b(T) = 0.1 + 0.005 dT - 0.0002 dT^2 (dT = T - 25), and a covariance over
// (bias, T1, T2) with bias and T1 correlated by +0.5.
constexpr double kB = 0.1, kT1 = 0.005, kT2 = -0.0002;
constexpr double kSb = 0.02, kS1 = 0.001, kS2 = 1e-5, kRho = 0.5;

// One fitted run whose stations lie at -40, 25 and 70 degC.
FitSection StationsAt(std::initializer_list<double> temps) {
  FitSection fit;
  fit.per_run.emplace_back();
  for (double T : temps) {
    StationFitRow st;
    st.id = "at" + std::to_string(static_cast<int>(T));
    st.bins = 1;
    st.temp_C = T;
    fit.per_run.back().stations.push_back(st);
  }
  return fit;
}

Spec BiasSpec(bool covariance = true) {
  Spec s;
  s.T_ref_C = 25;
  const char* keys[] = {"bias_deg_h", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2"};
  const double values[] = {kB, kT1, kT2}, sigmas[] = {kSb, kS1, kS2};
  for (int i = 0; i < 3; ++i) {
    s.Param(keys[i]).value = values[i];
    s.Param(keys[i]).sigma = sigmas[i];
  }
  if (covariance) {
    CovarianceSection c;
    c.parameters = {"bias_deg_h", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2"};
    c.matrix = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) c.matrix(i, i) = sigmas[i] * sigmas[i];
    c.matrix(0, 1) = c.matrix(1, 0) = kRho * kSb * kS1;
    s.covariance = c;
  }
  s.fit = StationsAt({-40, 25, 70});
  return s;
}

// The closed forms: the curve and g' C g with g = (1, dT, dT^2).
double BiasAt(double T) {
  const double d = T - 25;
  return kB + kT1 * d + kT2 * d * d;
}
double BiasSigmaAt(double T) {
  const double d = T - 25;
  return std::sqrt(kSb * kSb + d * d * kS1 * kS1 + std::pow(d, 4) * kS2 * kS2 + 2 * d * kRho * kSb * kS1);
}

Limits OneThermal(const std::string& key, double lo, double hi, double T0, double T1,
                  DecisionRule rule = DecisionRule::kThreeWay) {
  Limits l;
  l.path = "limits.yaml";
  l.rule = rule;
  Limit lim;
  lim.key = key;
  lim.lo = lo;
  lim.hi = hi;
  lim.T_range_C = std::array<double, 2>{T0, T1};
  l.limits.push_back(lim);
  return l;
}

TEST(ThermalLimits, CurveAndSigmaFromTheCovarianceByHand) {
  const ThermalCurve c = ThermalCurveOf(BiasSpec(), ThermalCurveKind::kBias);
  ASSERT_TRUE(c.Determined());
  for (double T : {-40.0, 0.0, 25.0, 37.5, 70.0}) {
    EXPECT_NEAR(c.At(T).value, BiasAt(T), 1e-12) << T;
    EXPECT_NEAR(*c.At(T).sigma, BiasSigmaAt(T), 1e-12) << T;
  }
  // At -40: 0.1 - 0.325 - 0.845 = -1.07 deg/h,
  // sigma^2 = 4e-4 + 4.225e-3 + 1.78506e-3 - 1.3e-3 = 5.11006e-3.
  EXPECT_NEAR(c.At(-40).value, -1.07, 1e-12);
  EXPECT_NEAR(*c.At(-40).sigma, std::sqrt(5.1100625e-3), 1e-12);
}

TEST(ThermalLimits, WorstPointAtTheRangesEndWithItsSigma) {
  // |b| + 2 sigma is largest at -40 degC: -1.07 -/+ 2 * 0.07148.
  const LimitResult r = Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -1.5, 1.5, -40, 70)).results[0];
  ASSERT_TRUE(r.worst_temp_C);
  EXPECT_NEAR(*r.worst_temp_C, -40.0, 1e-6);
  EXPECT_NEAR(r.value, -1.07, 1e-9);
  EXPECT_NEAR(*r.sigma, BiasSigmaAt(-40), 1e-9);
  EXPECT_EQ(r.verdict, Verdict::kPass);  // -1.213 inside -1.5
  EXPECT_NEAR(r.margin, 1.5 - 1.07, 1e-9);
  EXPECT_NE(r.basis.find("at T = -40 degC"), std::string::npos) << r.basis;
  // Against 1.2: -1.07 - 0.143 straddles the bound; against 1.0 the
  // interval -1.213 .. -0.927 still straddles; against 0.9 it lies outside.
  const auto verdict = [](double L) {
    return Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -L, L, -40, 70)).results[0].verdict;
  };
  EXPECT_EQ(verdict(1.2), Verdict::kInconclusive);
  EXPECT_EQ(verdict(1.0), Verdict::kInconclusive);
  EXPECT_EQ(verdict(0.9), Verdict::kFail);
  // Over [0, 40] the worst point is the other end of the curve's fall.
  const LimitResult mid = Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -1, 1, 0, 40)).results[0];
  EXPECT_NEAR(*mid.worst_temp_C, 0.0, 1e-6);
  EXPECT_NEAR(mid.value, BiasAt(0), 1e-9);  // 0.1 - 0.125 - 0.125 = -0.15
}

TEST(ThermalLimits, WorstPointInsideTheRangeAtTheCurvesExtremum) {
  // Only the bias has a sigma (0.02 at every T): the largest b + 2 sigma is
  // at the parabola's top, dT = -T1 / (2 T2) = 12.5, T = 37.5 degC, where
  // b = 0.1 + 0.0625 - 0.03125 = 0.13125.
  Spec s = BiasSpec();
  s.covariance->matrix.setZero();
  s.covariance->matrix(0, 0) = kSb * kSb;
  const auto judge = [&](double hi) {
    return Judge(s, OneThermal("bias_over_temperature_deg_h", -10, hi, -40, 70)).results[0];
  };
  const LimitResult r = judge(0.2);
  EXPECT_NEAR(*r.worst_temp_C, 37.5, 1e-4);
  EXPECT_NEAR(r.value, 0.13125, 1e-9);
  EXPECT_NEAR(*r.sigma, 0.02, 1e-12);
  EXPECT_EQ(r.verdict, Verdict::kPass);                   // 0.17125 <= 0.2
  EXPECT_EQ(judge(0.15).verdict, Verdict::kInconclusive);  // 0.13125 + 0.04 straddles
  EXPECT_EQ(judge(0.1).verdict, Verdict::kInconclusive);   // 0.09125 .. 0.17125 straddles 0.1
  EXPECT_EQ(judge(0.08).verdict, Verdict::kFail);          // 0.09125 > 0.08
  // Guarded acceptance FAILs what iso14253 leaves INCONCLUSIVE; simple
  // judges the value alone.
  EXPECT_EQ(Judge(s, OneThermal("bias_over_temperature_deg_h", -10, 0.15, -40, 70, DecisionRule::kGuardedAcceptance))
                .results[0].verdict,
            Verdict::kFail);
  EXPECT_EQ(Judge(s, OneThermal("bias_over_temperature_deg_h", -10, 0.15, -40, 70, DecisionRule::kSimple))
                .results[0].verdict,
            Verdict::kPass);
}

TEST(ThermalLimits, ScaleFactorErrorOverTemperatureByHand) {
  // eps_K(T) = 100 + 0.5 dT; sigmas 2 and 0.05, covariance -0.05: at 70 degC
  // (dT = 45) 122.5 ppm, sigma^2 = 4 + 2025 * 0.0025 - 2 * 45 * 0.05 = 4.5625.
  Spec s;
  s.T_ref_C = 25;
  s.Param("eps_K_ppm") = Estimate{100.0, 2.0};
  s.Param("eps_K_T1_ppm_per_C") = Estimate{0.5, 0.05};
  CovarianceSection c;
  c.parameters = {"eps_K_ppm", "eps_K_T1_ppm_per_C"};
  c.matrix = Eigen::MatrixXd(2, 2);
  c.matrix << 4.0, -0.05, -0.05, 0.0025;
  s.covariance = c;
  s.fit = StationsAt({-40, 70});
  const LimitResult r =
      Judge(s, OneThermal("scale_factor_error_over_temperature_ppm", -130, 130, -40, 70)).results[0];
  EXPECT_NEAR(*r.worst_temp_C, 70.0, 1e-6);
  EXPECT_NEAR(r.value, 122.5, 1e-9);
  EXPECT_NEAR(*r.sigma, std::sqrt(4.5625), 1e-12);
  EXPECT_EQ(r.verdict, Verdict::kPass);  // 122.5 + 4.27 inside 130
  EXPECT_EQ(Judge(s, OneThermal("scale_factor_error_over_temperature_ppm", -125, 125, -40, 70)).results[0].verdict,
            Verdict::kInconclusive);
}

TEST(ThermalLimits, WithoutCovarianceTheSigmasAddLinearly) {
  // sum |g_k| sigma_k at -40: 0.02 + 65 * 0.001 + 4225 * 1e-5 = 0.12725.
  const LimitResult r =
      Judge(BiasSpec(false), OneThermal("bias_over_temperature_deg_h", -1.5, 1.5, -40, 70)).results[0];
  EXPECT_NEAR(*r.worst_temp_C, -40.0, 1e-6);
  EXPECT_NEAR(*r.sigma, 0.12725, 1e-12);
  EXPECT_NE(r.basis.find("added linearly"), std::string::npos) << r.basis;
}

TEST(ThermalLimits, NotSignificantTermCountsWithTheTestsValueAndSigma) {
  // D_T2 not shown by the data: the model holds it at 0, the fit that
  // included it gave -0.0002 +/- 0.0001; its dT^2 sigma adds linearly to
  // the covariance's part of the two others.
  Spec s = BiasSpec();
  Estimate& t2 = s.Param("bias_T2_deg_h_per_C2");
  t2 = Estimate{};
  t2.not_significant = true;
  t2.tested_value = kT2;
  t2.tested_sigma = 1e-4;
  s.covariance->parameters.pop_back();
  s.covariance->matrix.conservativeResize(2, 2);
  const LimitResult r = Judge(s, OneThermal("bias_over_temperature_deg_h", -3, 3, -40, 70)).results[0];
  const double d = -65;
  const double cov_part = std::sqrt(kSb * kSb + d * d * kS1 * kS1 + 2 * d * kRho * kSb * kS1);
  EXPECT_NEAR(*r.worst_temp_C, -40.0, 1e-6);
  EXPECT_NEAR(r.value, -1.07, 1e-9);
  EXPECT_NEAR(*r.sigma, cov_part + d * d * 1e-4, 1e-12);
  EXPECT_NE(r.basis.find("bias_T2_deg_h_per_C2 not shown by the data"), std::string::npos) << r.basis;
}

TEST(ThermalLimits, UndeterminedTermIsInconclusiveNamingIt) {
  Spec s = BiasSpec();
  s.Param("bias_T2_deg_h_per_C2") = Estimate{};
  s.Param("bias_T2_deg_h_per_C2").undetermined = true;
  const Limits l = OneThermal("bias_over_temperature_deg_h", -100, 100, -40, 70);
  const LimitResult r = Judge(s, l).results[0];
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_FALSE(r.determined);
  EXPECT_NE(r.basis.find("bias_T2_deg_h_per_C2 is undetermined"), std::string::npos) << r.basis;
  EXPECT_EQ(Judge(s, OneThermal("bias_over_temperature_deg_h", -100, 100, -40, 70, DecisionRule::kGuardedAcceptance))
                .results[0].verdict,
            Verdict::kFail);
  // The scale-factor limit names eps_K_T1 when only one temperature was tested.
  Spec one;
  one.Param("eps_K_ppm") = Estimate{10.0, 1.0};
  one.Param("eps_K_T1_ppm_per_C").undetermined = true;
  const LimitResult sf =
      Judge(one, OneThermal("scale_factor_error_over_temperature_ppm", -100, 100, 20, 30)).results[0];
  EXPECT_EQ(sf.verdict, Verdict::kInconclusive);
  EXPECT_NE(sf.basis.find("eps_K_T1_ppm_per_C"), std::string::npos) << sf.basis;
}

TEST(ThermalLimits, TermWithoutSigmaOrTestIsNotTakenAsZero) {
  // D_T2 written without a sigma or a test beside estimated terms: not
  // shown to be tested, so not a zero to lean on.
  Spec s = BiasSpec();
  s.Param("bias_T2_deg_h_per_C2") = Estimate{};
  const LimitResult r = Judge(s, OneThermal("bias_over_temperature_deg_h", -100, 100, -40, 70)).results[0];
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_NE(r.basis.find("bias_T2_deg_h_per_C2 has no sigma and no test"), std::string::npos) << r.basis;
  // A nominal spec (no sigma anywhere) is judged on its values alone, as
  // every row of such a spec: with D_T2 = 0 the largest |b| is at 70 degC,
  // 0.1 + 0.005 * 45 = 0.325 (at -40 degC it is 0.225).
  Spec nominal;
  nominal.Param("bias_deg_h").value = kB;
  nominal.Param("bias_T1_deg_h_per_C").value = kT1;
  const LimitResult n = Judge(nominal, OneThermal("bias_over_temperature_deg_h", -1, 1, -40, 70)).results[0];
  EXPECT_NEAR(*n.worst_temp_C, 70.0, 1e-6);
  EXPECT_NEAR(n.value, 0.325, 1e-12);
  EXPECT_FALSE(n.sigma);
  EXPECT_NE(n.basis.find("no uncertainty, judged on the value"), std::string::npos) << n.basis;
}

TEST(ThermalLimits, ExtrapolationIsNamedAndNeverPasses) {
  const LimitResult r = Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -10, 10, -55, 85)).results[0];
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);  // well inside 10, but beyond the data
  EXPECT_NE(r.basis.find("extrapolated: the range [-55, 85] degC reaches beyond the temperatures the fit saw, "
                         "[-40, 70] degC"),
            std::string::npos)
      << r.basis;
  EXPECT_NEAR(*r.worst_temp_C, -55.0, 1e-6);
  EXPECT_EQ(Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -10, 10, -55, 85,
                                         DecisionRule::kGuardedAcceptance))
                .results[0].verdict,
            Verdict::kFail);
  // A FAIL stays a FAIL: at -55 degC b = 0.1 - 0.4 - 1.28 = -1.58.
  EXPECT_EQ(Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -1, 1, -55, 85)).results[0].verdict,
            Verdict::kFail);
  // Within kExtrapolationTolerance_C of the span is not extrapolation.
  EXPECT_EQ(Judge(BiasSpec(), OneThermal("bias_over_temperature_deg_h", -10, 10, -40.4, 70.4)).results[0].verdict,
            Verdict::kPass);
  // A spec that does not say what temperatures its fit saw cannot pass.
  Spec no_span = BiasSpec();
  no_span.fit.reset();
  const LimitResult n = Judge(no_span, OneThermal("bias_over_temperature_deg_h", -10, 10, -40, 70)).results[0];
  EXPECT_EQ(n.verdict, Verdict::kInconclusive);
  EXPECT_NE(n.basis.find("does not give the temperatures its fit saw"), std::string::npos) << n.basis;
}

TEST(ThermalLimits, TemperatureSpanFromTheStationsBins) {
  Spec s = BiasSpec();
  s.fit->per_run[0].stations[1].temp_span_C = std::array<double, 2>{-45.0, 80.0};  // a ramp station
  StationFitRow excluded;
  excluded.temp_C = -100;
  excluded.faults.excluded = true;
  s.fit->per_run[0].stations.push_back(excluded);
  const auto span = FitTemperatureSpan_C(s);
  ASSERT_TRUE(span);
  EXPECT_EQ((*span)[0], -45.0);
  EXPECT_EQ((*span)[1], 80.0);
}

TEST(ThermalLimits, LimitsFileReadsTheRangeAndRefusesABadOne) {
  TempDir dir;
  const Limits l = ReadLimits(dir.Write("l.yaml",
                                        "gyrocal_limits: 1\nlimits:\n"
                                        "  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [-40, 70]}\n"
                                        "  scale_factor_error_over_temperature_ppm: {range: [-50, 300], T_range_C: [0, 40]}\n"));
  ASSERT_EQ(l.limits.size(), 2u);
  EXPECT_EQ(l.limits[0].lo, -0.5);
  EXPECT_EQ((*l.limits[0].T_range_C)[0], -40.0);
  EXPECT_EQ((*l.limits[0].T_range_C)[1], 70.0);
  EXPECT_EQ(l.limits[0].text, "|x| <= 0.5 over [-40, 70] degC");
  EXPECT_EQ((*l.limits[1].T_range_C)[1], 40.0);
  const auto bad = [&](const std::string& entry, int line, const std::string& what) {
    const std::string path = dir.Write("b.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 10}\n" + entry);
    ExpectError([&] { ReadLimits(path); }, path, line, what);
  };
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [70, -40]}\n", 4, "must have T0 < T1");
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [20, 20]}\n", 4, "must have T0 < T1");
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [.nan, 20]}\n", 4, "T_range_C");
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [-40, .inf]}\n", 4, "T_range_C");
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5, T_range_C: [-40]}\n", 4, "T_range_C must be [T0, T1]");
  bad("  bias_over_temperature_deg_h: {max_abs: 0.5}\n", 4, "give T_range_C");
  bad("  bias_deg_h_extra: {max_abs: 0.5}\n", 4, "unknown key");
  bad("  eps_K_ppm: {max_abs: 5, T_range_C: [0, 10]}\n", 4, "unknown key 'T_range_C'");
}

}  // namespace
}  // namespace gyrocal
