// Acceptance decisions against hand-worked cases, limits-file errors, and
// the exit codes of gyrocal accept.
#include "calib/accept.h"
#include "calib/model.h"
#include "calib/triad.h"

#include <gtest/gtest.h>

#include <cmath>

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
  // |bias| <= 10, k = 2, the default rule (ISO 14253-1, three-way).
  const auto v = [](double value, std::optional<double> sigma) {
    return Judge(WithBias(value, sigma), BiasLimit(-10, 10)).results[0];
  };
  EXPECT_EQ(v(6.0, 1.0).verdict, Verdict::kPass);            // 6 + 2 = 8 inside
  EXPECT_EQ(v(8.5, 1.0).verdict, Verdict::kInconclusive);    // 8.5 + 2 = 10.5 straddles
  EXPECT_EQ(v(10.5, 0.1).verdict, Verdict::kFail);           // 10.3 .. 10.7 wholly outside
  EXPECT_EQ(v(10.5, 1.0).verdict, Verdict::kInconclusive);   // outside, but 8.5 .. 12.5 straddles
  EXPECT_EQ(v(-9.9, 0.01).verdict, Verdict::kPass);          // -9.9 - 0.02 inside
  EXPECT_EQ(v(9.0, std::nullopt).verdict, Verdict::kPass);   // no sigma: on the value
  EXPECT_EQ(v(11.0, std::nullopt).verdict, Verdict::kFail);
  // A value 0.04 sigma outside, with a sigma 23 times the limit: not FAIL.
  EXPECT_EQ(v(10 + 0.04 * 230, 230).verdict, Verdict::kInconclusive);
  const LimitResult r = v(6.0, 1.0);
  EXPECT_DOUBLE_EQ(r.margin, 4.0);          // to the nearest bound
  EXPECT_DOUBLE_EQ(*r.margin_sigmas, 4.0);
  EXPECT_DOUBLE_EQ(v(11.0, 0.5).margin, -1.0);
  // P(outside) for N(8.5, 1) against +/-10: the upper tail beyond 1.5
  // sigma, 0.0668072; the lower one (18.5 sigma) nothing.
  EXPECT_NEAR(*v(8.5, 1.0).probability_outside, 0.0668072, 1e-6);
  EXPECT_NEAR(*v(10.0, 3.0).probability_outside, 0.5 + 0.5 * std::erfc(20 / (3 * std::sqrt(2.0))), 1e-12);
  EXPECT_FALSE(v(9.0, std::nullopt).probability_outside);
  // k = 0 removes the guard band.
  EXPECT_EQ(Judge(WithBias(9.9, 1.0), BiasLimit(-10, 10, 0)).results[0].verdict, Verdict::kPass);
}

// The other rules by hand: guarded acceptance (a supplier) passes only an
// interval inside; simple judges the value alone.
// A g-term the fit's model lacked is absent from its spec: it read as a
// measured 0 and PASSed. Judged as not determined; a nominal spec (no fit
// section) still gives its written value.
TEST(Accept, AGTermTheFitsModelLackedIsNotDetermined) {
  Limits l = BiasLimit(-1, 1);
  l.limits[0].key = "g_IRA_deg_h_per_g";
  Spec fitted = WithBias(0.1, 0.01);
  fitted.fit = FitSection{};
  const Acceptance a = Judge(fitted, l);
  ASSERT_EQ(a.results.size(), 1u);
  EXPECT_EQ(a.results[0].verdict, Verdict::kInconclusive);
  EXPECT_NE(a.results[0].basis.find("not determined by the tests"), std::string::npos) << a.results[0].basis;
  fitted.Param("g_IRA_deg_h_per_g").value = 0.2, fitted.Param("g_IRA_deg_h_per_g").sigma = 0.05;
  EXPECT_EQ(Judge(fitted, l).results[0].verdict, Verdict::kPass);
  EXPECT_EQ(Judge(WithBias(0.1, 0.01), l).results[0].verdict, Verdict::kPass);  // a nominal's 0, as written
}

// The largest g-term lies inside its limit only when every term does:
// against |g| <= 0.05 deg/s/g (180 deg/h/g) at k = 2, x's 30 +/- 1 deg/h/g
// passes and y's 25 +/- 80 reaches 185: INCONCLUSIVE on y's term. Only the
// term of largest value was judged, and the row said PASS.
TEST(Accept, TheLargestGTermIsTheWorstOfEveryTerm) {
  testing::TempDir dir;
  const Limits l = ReadLimits(dir.Write(
      "l.yaml", "gyrocal_limits: 1\nlimits:\n  g_sensitivity_deg_s_per_g: {max_abs: 0.05}\n"
                "decision: {coverage_k: 2, rule: iso14253}\n"));
  TriadSpec t;
  for (Spec& gyro : t.axes)
    for (int k = kFirstGParam; k < kFirstGParam + kNumGTerms; ++k) gyro.parameters[k].sigma = 0.1;
  t.axes[0].parameters[kFirstGParam].value = 30, t.axes[0].parameters[kFirstGParam].sigma = 1;
  t.axes[1].parameters[kFirstGParam + 1].value = 25, t.axes[1].parameters[kFirstGParam + 1].sigma = 80;
  Acceptance a = JudgeTriad(t, l);
  ASSERT_EQ(a.results.size(), 1u);
  EXPECT_EQ(a.results[0].verdict, Verdict::kInconclusive);
  EXPECT_NEAR(a.results[0].value, 25.0 / 3600, 1e-15);
  EXPECT_NE(a.results[0].basis.find("y." + TriadKey(1, kFirstGParam + 1)), std::string::npos) << a.results[0].basis;
  t.axes[1].parameters[kFirstGParam + 1].sigma = 1;  // every term inside: the largest |g| is the row
  a = JudgeTriad(t, l);
  EXPECT_EQ(a.results[0].verdict, Verdict::kPass);
  EXPECT_NEAR(a.results[0].value, 30.0 / 3600, 1e-15);
  t.axes[2].parameters[kFirstGParam + 2] = Estimate{};  // a nominal's missing key: its written 0
  EXPECT_EQ(JudgeTriad(t, l).results[0].verdict, Verdict::kPass);
  t.axes[2].fit = FitSection{};  // a fitted spec's missing key beside the others: not determined
  EXPECT_EQ(JudgeTriad(t, l).results[0].verdict, Verdict::kInconclusive);
}

// thermal_lag_s is a parameter of the spec (docs/formats.md): a limit on it
// was refused as "not a parameter". Judged on its estimate; a spec without
// a lag has it not determined.
TEST(Accept, TheThermalLagIsJudgedAsAParameter) {
  testing::TempDir dir;
  const Limits l = ReadLimits(dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  thermal_lag_s: {max: 600}\n"));
  Spec s = WithBias(0.1, 0.01);
  Estimate lag;
  lag.value = 480, lag.sigma = 20;
  s.thermal_lag = lag;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kPass);
  s.thermal_lag->value = 700;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kFail);
  s.thermal_lag->value = 580;  // 580 + 2 x 20 straddles 600
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kInconclusive);
  s.thermal_lag.reset();
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kInconclusive);
}

TEST(Accept, GuardedAcceptanceAndSimpleRulesByHand) {
  const auto v = [](double value, double sigma, DecisionRule rule) {
    Limits l = BiasLimit(-10, 10);
    l.rule = rule;
    return Judge(WithBias(value, sigma), l).results[0].verdict;
  };
  EXPECT_EQ(v(6.0, 1.0, DecisionRule::kGuardedAcceptance), Verdict::kPass);
  EXPECT_EQ(v(8.5, 1.0, DecisionRule::kGuardedAcceptance), Verdict::kFail);
  EXPECT_EQ(v(10.5, 1.0, DecisionRule::kGuardedAcceptance), Verdict::kFail);
  EXPECT_EQ(v(9.9, 5.0, DecisionRule::kSimple), Verdict::kPass);
  EXPECT_EQ(v(10.1, 5.0, DecisionRule::kSimple), Verdict::kFail);
  EXPECT_STREQ(DecisionRuleName(DecisionRule::kThreeWay), "iso14253");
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
  s.Param("bias_deg_h").value = 13;  // 11 .. 15 wholly outside: any FAIL wins
  a = Judge(s, l);
  EXPECT_EQ(a.overall, Verdict::kFail);
  EXPECT_EQ(ExitCodeOf(a.overall), 1);
  EXPECT_EQ(ExitCodeOf(Verdict::kPass), 0);
}

// A PASS on values without a sigma (a nominal's or a datasheet's) is no
// measurement's: the overall line says how many rows rest on such values
// and what makes them INCONCLUSIVE; a PASS on measured values says nothing.
TEST(Accept, APassOnValuesWithoutASigmaSaysSo) {
  Limits l = BiasLimit(-10, 10);
  Limit e;
  e.key = "eps_K_ppm";
  e.lo = -2500, e.hi = 2500;
  l.limits.push_back(e);
  Spec s = WithBias(6.0, std::nullopt);
  s.Param("eps_K_ppm").value = 2400;
  s.Param("eps_K_ppm").sigma = 10;
  Acceptance a = Judge(s, l);
  EXPECT_EQ(a.overall, Verdict::kPass);
  EXPECT_EQ(a.overall_note,
            "1 of 2 rows passes on a value without a sigma, not on a measurement (--require-sigma makes it "
            "INCONCLUSIVE)");
  EXPECT_NE(AcceptanceReport(s, "s.yaml", l, a).find("**Overall verdict: PASS** (1 of 2 rows passes on a value"),
            std::string::npos);
  s.Param("bias_deg_h").sigma = 1.0;
  EXPECT_EQ(Judge(s, l).overall_note, "");
  l.require_sigma = true;
  s.Param("bias_deg_h").sigma.reset();
  a = Judge(s, l);
  EXPECT_EQ(a.overall, Verdict::kInconclusive);
  EXPECT_EQ(a.overall_note, "");
  // A value outside the limit without a sigma: FAIL on the value, said so;
  // with --require-sigma not decided either way.
  s.Param("bias_deg_h").value = 12;
  a = Judge(s, l);
  EXPECT_EQ(a.results[0].verdict, Verdict::kInconclusive);
  EXPECT_EQ(a.results[0].basis, "no uncertainty, and --require-sigma asks for one");
  l.require_sigma = false;
  a = Judge(s, l);
  EXPECT_EQ(a.results[0].verdict, Verdict::kFail);
  EXPECT_EQ(a.results[0].basis, "no uncertainty, judged on the value");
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
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kInconclusive);  // a row, not a refusal
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  nonlinearity_pmm: {max: 100}\n");
  ExpectError([&] { ReadLimits(path); }, path, 3, "unknown key 'nonlinearity_pmm'");
  const Limits range = ReadLimits(dir.Write("r.yaml", "gyrocal_limits: 1\nlimits:\n  K_deg_h_rt_h: {range: [0.1, 0.5]}\n"
                                                      "decision: {coverage_k: 3}\n"));
  EXPECT_EQ(range.limits[0].lo, 0.1);
  EXPECT_EQ(range.limits[0].hi, 0.5);
  EXPECT_EQ(range.coverage_k, 3.0);
  EXPECT_EQ(range.rule, DecisionRule::kThreeWay);
  const Limits guarded = ReadLimits(dir.Write("g.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 1}\n"
                                                        "decision: {rule: guarded_acceptance}\n"));
  EXPECT_EQ(guarded.rule, DecisionRule::kGuardedAcceptance);
  path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max: 1}\ndecision: {rule: lenient}\n");
  ExpectError([&] { ReadLimits(path); }, path, 4, "not iso14253, guarded_acceptance or simple");
}

TEST(Accept, ReportHasARowPerLimitAndTheVerdict) {
  Spec s = WithBias(8.5, 1.0);
  s.provenance = ProvenanceSection{};
  s.provenance->plan = "p.yaml";
  s.provenance->data.push_back({"d.csv", "ab12", 7, std::nullopt, ""});
  const Limits l = BiasLimit(-10, 10);
  const std::string md = AcceptanceReport(s, "s.yaml", l, Judge(s, l));
  EXPECT_NE(md.find("**Overall verdict: INCONCLUSIVE**"), std::string::npos) << md;
  EXPECT_NE(md.find("| `bias_deg_h` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 8.5 | 1.0 | 1.5 deg/h | 1.50 | 0.0668 | INCONCLUSIVE |"), std::string::npos) << md;
  EXPECT_NE(md.find("Decision rule: iso14253 (ISO 14253-1, three-way)"), std::string::npos) << md;
  EXPECT_NE(md.find("d.csv` (SHA-256 ab12, 7 rows)"), std::string::npos) << md;
}

Limits OneLimit(const std::string& key, double hi, double lo = -INFINITY) {
  Limits l;
  l.path = "limits.yaml";
  Limit b;
  b.key = key;
  b.lo = lo;
  b.hi = hi;
  l.limits.push_back(b);
  return l;
}

// The IEEE 952 figures by their spec keys: a nonlinearity (a maximum) is
// guard-banded by its noise floor, an asymmetry by its sigma.
TEST(Accept, Ieee952FiguresByTheirKeys) {
  Spec s;
  s.ieee952 = Ieee952Section{};
  s.ieee952->nonlinearity_ppm.value = 100;
  s.ieee952->nonlinearity_ppm.noise_floor = 20;
  s.ieee952->asymmetry_ppm = {false, "", -50, 10.0, std::nullopt, "", ""};
  s.ieee952->nonlinearity_separate_ppm = Ieee952Figure::Undetermined("needs two or more stations of each sign");
  const LimitResult ok = Judge(s, OneLimit("nonlinearity_ppm", 150)).results[0];
  EXPECT_EQ(ok.verdict, Verdict::kPass);  // 100 + 2 * 20 = 140 inside
  EXPECT_NE(ok.basis.find("noise floor"), std::string::npos);
  EXPECT_EQ(Judge(s, OneLimit("nonlinearity_ppm", 120)).results[0].verdict, Verdict::kInconclusive);
  EXPECT_EQ(Judge(s, OneLimit("asymmetry_ppm", 100, -100)).results[0].verdict, Verdict::kPass);    // -50 -/+ 20
  EXPECT_EQ(Judge(s, OneLimit("asymmetry_ppm", 100, -65)).results[0].verdict, Verdict::kInconclusive);
  EXPECT_EQ(Judge(s, OneLimit("asymmetry_ppm", 100, -25)).results[0].verdict, Verdict::kFail);  // -70 .. -30 outside
  // A nonlinearity within its noise (100 under three floors of 40) never
  // FAILs, even wholly beyond a limit of 20.
  s.ieee952->nonlinearity_ppm.noise_floor = 40;
  const LimitResult noisy = Judge(s, OneLimit("nonlinearity_ppm", 10)).results[0];
  EXPECT_EQ(noisy.verdict, Verdict::kInconclusive);
  EXPECT_NE(noisy.basis.find("never FAIL"), std::string::npos);
  const LimitResult und = Judge(s, OneLimit("nonlinearity_separate_ppm", 100)).results[0];
  EXPECT_EQ(und.verdict, Verdict::kInconclusive);
  EXPECT_EQ(und.basis, "not determined by the tests");
}

// Turn-on to turn-on repeatability, a standard deviation over n runs: its
// own sigma is sd / sqrt(2 (n - 1)), 0.25 deg/h for 0.5 over 3 runs.
TEST(Accept, RepeatabilityFromSeveralRuns) {
  Spec s;
  s.fit = FitSection{};
  s.fit->runs = 3;
  s.fit->bias_repeatability_deg_h = 0.5;
  const LimitResult r = Judge(s, OneLimit("bias_repeatability_deg_h", 1.0)).results[0];
  EXPECT_DOUBLE_EQ(*r.sigma, 0.25);
  EXPECT_EQ(r.verdict, Verdict::kPass);  // 0.5 + 0.5 = 1.0 inside
  EXPECT_EQ(Judge(s, OneLimit("bias_repeatability_deg_h", 0.9)).results[0].verdict, Verdict::kInconclusive);
  // One run has no repeatability: not determined.
  EXPECT_EQ(Judge(s, OneLimit("eps_K_repeatability_ppm", 10)).results[0].verdict, Verdict::kInconclusive);
}

// An undetermined term passes on an upper bound inside the limit at the
// stated coverage (a spec's noise bound is at 68%, k = 1); without one it is
// INCONCLUSIVE. A value without a sigma is judged on the value, unless a
// sigma is required.
TEST(Accept, UndeterminedTermsAndValuesWithoutSigma) {
  Spec s;
  s.noise[kB_deg_h].undetermined = true;
  s.noise[kB_deg_h].upper_bound = 0.02;
  Limits at_k1 = OneLimit("B_deg_h", 0.05);
  at_k1.coverage_k = 1;
  const LimitResult bound = Judge(s, at_k1).results[0];
  EXPECT_EQ(bound.verdict, Verdict::kPass);
  EXPECT_NE(bound.basis.find("judged on its upper bound (68% confidence)"), std::string::npos);
  at_k1.limits[0].hi = 0.01;
  EXPECT_EQ(Judge(s, at_k1).results[0].verdict, Verdict::kInconclusive);
  EXPECT_NE(AcceptanceRow(bound).find("not determined (at most 0.020)"), std::string::npos) << AcceptanceRow(bound);
  s.noise[kB_deg_h].upper_bound.reset();
  EXPECT_EQ(Judge(s, OneLimit("B_deg_h", 0.05)).results[0].basis, "not determined by the tests");
  s.noise[kB_deg_h].upper_bound = 0.02;
  Limits l = BiasLimit(-10, 10);
  const LimitResult no_sigma = Judge(WithBias(3, std::nullopt), l).results[0];
  EXPECT_EQ(no_sigma.verdict, Verdict::kPass);
  EXPECT_EQ(no_sigma.basis, "no uncertainty, judged on the value");
  // A value the user fixed is said to be no measurement.
  Spec fixed = WithBias(3, std::nullopt);
  fixed.Param("bias_deg_h").fixed = true;
  EXPECT_NE(Judge(fixed, l).results[0].basis.find("(--fix), not measured"), std::string::npos);
  // A term the data did not show is judged on its test's value and sigma.
  Spec held = WithBias(0, std::nullopt);
  Estimate& b = held.Param("bias_deg_h");
  b.not_significant = true;
  b.tested_value = 9.0;
  b.tested_sigma = 2.0;
  const LimitResult ns = Judge(held, l).results[0];
  EXPECT_EQ(ns.value, 9.0);
  EXPECT_EQ(ns.verdict, Verdict::kInconclusive);  // 9 + 2 sigma crosses 10
  l.require_sigma = true;
  EXPECT_EQ(Judge(WithBias(3, std::nullopt), l).results[0].verdict, Verdict::kInconclusive);
}

// A 68% bound does not show a limit met at k = 2 (95%): the spec holds no
// bound at that coverage, so the row is INCONCLUSIVE (FAIL when the
// supplier must prove conformance), and says why; `simple` states no
// coverage and judges the bound as it is.
TEST(Accept, UndeterminedTermsAreJudgedAtTheStatedCoverage) {
  Spec s;
  s.noise[kB_deg_h].undetermined = true;
  s.noise[kB_deg_h].upper_bound = 0.02;
  Limits l = OneLimit("B_deg_h", 0.05);  // coverage_k 2, iso14253
  const LimitResult r = Judge(s, l).results[0];
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  EXPECT_EQ(r.basis.find("judged on its upper bound"), std::string::npos) << r.basis;
  EXPECT_NE(r.basis.find("coverage k = 2 and the spec carries no bound at that coverage"), std::string::npos)
      << r.basis;
  l.rule = DecisionRule::kGuardedAcceptance;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kFail);
  l.rule = DecisionRule::kSimple;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kPass);
  l.rule = DecisionRule::kThreeWay;
  l.coverage_k = 1;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kPass);
}

// A fit's spec carries the bound at k = 2 too: an acceptance at coverage_k
// up to 2 judges on it, beyond 2 it is still short of the coverage.
TEST(Accept, AnUndeterminedTermIsJudgedOnItsBoundAtKEquals2) {
  Spec s;
  s.noise[kB_deg_h].undetermined = true;
  s.noise[kB_deg_h].upper_bound = 0.015;
  s.noise[kB_deg_h].upper_bound_k2 = 0.019;
  Limits l = OneLimit("B_deg_h", 0.02);  // coverage_k 2, iso14253
  LimitResult r = Judge(s, l).results[0];
  EXPECT_EQ(r.verdict, Verdict::kPass) << r.basis;
  EXPECT_NE(r.basis.find("judged on its upper bound (k = 2, 95% confidence)"), std::string::npos) << r.basis;
  EXPECT_DOUBLE_EQ(*r.upper_bound, 0.019);
  l = OneLimit("B_deg_h", 0.018);  // inside the 68% bound's reach, not the k = 2 one's
  r = Judge(s, l).results[0];
  EXPECT_EQ(r.verdict, Verdict::kInconclusive) << r.basis;
  EXPECT_NE(r.basis.find("does not lie inside the limit"), std::string::npos) << r.basis;
  l = OneLimit("B_deg_h", 0.02);
  l.coverage_k = 3;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kInconclusive);
  l.coverage_k = 1;  // k = 1 takes the 68% bound
  l = OneLimit("B_deg_h", 0.018);
  l.coverage_k = 1;
  EXPECT_EQ(Judge(s, l).results[0].verdict, Verdict::kPass);
}

}  // namespace
}  // namespace gyrocal
