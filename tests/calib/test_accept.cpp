// Acceptance decisions against hand-worked cases, limits-file errors, and
// the exit codes of gyrocal accept.
#include "calib/accept.h"

#include <gtest/gtest.h>

#include "test_helpers.h"
#include "io/limits_io.h"
#include "report/acceptance_report.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

Spec WithBias(double value, std::optional<double> sigma) {
  Spec s;
  s.Param("bias_deg_h").value = value;
  s.Param("bias_deg_h").sigma = sigma;
  return s;
}

Limits BiasLimit(double lo, double hi, double k = 2) {
  Limits l;
  l.path = "limits.yaml";
  l.coverage_k = k;
  Limit b;
  b.key = "bias_deg_h";
  b.lo = lo;
  b.hi = hi;
  l.limits.push_back(b);
  return l;
}

TEST(Accept, GuardBandedDecisionsByHand) {
  // |bias| <= 10, k = 2.
  const auto v = [](double value, std::optional<double> sigma) {
    return Judge(WithBias(value, sigma), BiasLimit(-10, 10)).results[0];
  };
  EXPECT_EQ(v(6.0, 1.0).verdict, Verdict::kPass);            // 6 + 2 = 8 inside
  EXPECT_EQ(v(8.5, 1.0).verdict, Verdict::kInconclusive);    // 8.5 + 2 = 10.5 straddles
  EXPECT_EQ(v(10.5, 0.1).verdict, Verdict::kFail);           // the value is outside
  EXPECT_EQ(v(-9.9, 0.01).verdict, Verdict::kPass);          // -9.9 - 0.02 inside
  EXPECT_EQ(v(9.0, std::nullopt).verdict, Verdict::kPass);   // no sigma: on the value
  EXPECT_EQ(v(11.0, std::nullopt).verdict, Verdict::kFail);
  const LimitResult r = v(6.0, 1.0);
  EXPECT_DOUBLE_EQ(r.margin, 4.0);          // to the nearest bound
  EXPECT_DOUBLE_EQ(*r.margin_sigmas, 4.0);
  EXPECT_DOUBLE_EQ(v(11.0, 0.5).margin, -1.0);
  // k = 0 removes the guard band.
  EXPECT_EQ(Judge(WithBias(9.9, 1.0), BiasLimit(-10, 10, 0)).results[0].verdict, Verdict::kPass);
}

TEST(Accept, OverallVerdictAndExitCodes) {
  Spec s = WithBias(6.0, 1.0);
  s.Param("eps_K_ppm").value = 2400;
  s.Param("eps_K_ppm").sigma = 80;  // 2400 + 160 > 2500: inconclusive
  Limits l = BiasLimit(-10, 10);
  Limit e;
  e.key = "eps_K_ppm";
  e.hi = 2500;
  e.lo = -2500;
  l.limits.push_back(e);
  Acceptance a = Judge(s, l);
  EXPECT_EQ(a.overall, Verdict::kInconclusive);
  EXPECT_EQ(ExitCodeOf(a.overall), 3);
  s.Param("bias_deg_h").value = 12;  // any FAIL wins
  a = Judge(s, l);
  EXPECT_EQ(a.overall, Verdict::kFail);
  EXPECT_EQ(ExitCodeOf(a.overall), 1);
  EXPECT_EQ(ExitCodeOf(Verdict::kPass), 0);
}

TEST(Accept, LimitsFileErrors) {
  TempDir dir;
  auto path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 10}\n  bias_deg_s: {max: 1}\n");
  ExpectError([&] { ReadLimits(path); }, path, 4, "unknown key 'bias_deg_s'");
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 10, min: 1}\n");
  ExpectError([&] { ReadLimits(path); }, path, 3, "give max_abs, or range, or min and/or max");
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {range: [5, 1]}\n");
  ExpectError([&] { ReadLimits(path); }, path, 3, "the interval is empty");
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max: ten}\n");
  ExpectError([&] { ReadLimits(path); }, path, 3, "'ten' is not a number");
  path = dir.Write("l.yaml", "gyrocal_limits: 2\nlimits:\n  bias_deg_h: {max: 1}\n");
  ExpectError([&] { ReadLimits(path); }, path, 1, "newer than this gyrocal reads");
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  theta_x_mrad: {max_abs: 6}\n  N_deg_rt_h: {max: 0.6}\n");
  const Limits l = ReadLimits(path);
  Spec s;
  s.Param("theta_x_mrad").undetermined = true;
  ExpectError([&] { Judge(s, l); }, path, 3, "limit on 'theta_x_mrad', which the spec does not hold (undetermined)");
  const Limits range = ReadLimits(dir.Write("r.yaml", "gyrocal_limits: 1\nlimits:\n  K_deg_h_rt_h: {range: [0.1, 0.5]}\n"
                                                      "decision: {coverage_k: 3}\n"));
  EXPECT_EQ(range.limits[0].lo, 0.1);
  EXPECT_EQ(range.limits[0].hi, 0.5);
  EXPECT_EQ(range.coverage_k, 3.0);
}

TEST(Accept, ReportHasARowPerLimitAndTheVerdict) {
  Spec s = WithBias(8.5, 1.0);
  s.provenance = ProvenanceSection{};
  s.provenance->plan = "p.yaml";
  s.provenance->data.push_back({"d.csv", "ab12", 7});
  const Limits l = BiasLimit(-10, 10);
  const std::string md = AcceptanceReport(s, "s.yaml", l, Judge(s, l));
  EXPECT_NE(md.find("**Overall verdict: INCONCLUSIVE**"), std::string::npos) << md;
  EXPECT_NE(md.find("| `bias_deg_h` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1.5 |"), std::string::npos) << md;  // margin in sigmas
  EXPECT_NE(md.find("d.csv` (SHA-256 ab12, 7 rows)"), std::string::npos) << md;
}

}  // namespace
}  // namespace gyrocal
