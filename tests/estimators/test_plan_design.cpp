// Tests of plan design's pieces: the equipment reader, the judgement of
// limits at a plan check's sigmas, the plan's time.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/frames.h"
#include "calib/units.h"
#include "estimators/plan_design.h"
#include "io/equipment_io.h"
#include "io/limits_io.h"
#include "io/spec_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

// A design's inputs: the nominal and limits, the shipped rate table where
// asked, and the budget and search ceiling in hours.
DesignInputs Inputs(const Spec& nominal, const Limits& limits, bool rate_table, double budget_h, double max_h) {
  DesignInputs in;
  in.nominal = &nominal;
  in.limits = &limits;
  if (rate_table) in.equipment = ReadLabEquipment(std::string(GYROCAL_SOURCE_DIR) + "/data/equipment/rate_table.yaml");
  in.budget_s = budget_h * 3600;
  in.max_s = max_h * 3600;
  return in;
}

TEST(PlanDesign, EquipmentFileReads) {
  TempDir dir;
  const LabEquipment e = ReadLabEquipment(dir.Write(
      "e.yaml", "table: {max_rate_deg_s: 200, axes: 2, positions: [up, down], move_s: 12, settle_s: 3}\n"
                "chamber: {min_C: -40, max_C: 70, ramp_C_per_min: 2, soak_min: 30}\nsite: {latitude_deg: 48.1}\n"));
  EXPECT_EQ(e.max_rate_deg_s, 200);
  EXPECT_EQ(e.axes, 2);
  EXPECT_TRUE(e.AllowsPosition("down"));
  EXPECT_FALSE(e.AllowsPosition("north"));
  EXPECT_EQ(e.move_s, 12);
  EXPECT_EQ(e.settle_s, 3);
  ASSERT_TRUE(e.chamber);
  EXPECT_EQ(e.chamber->max_C, 70);
  EXPECT_EQ(*e.latitude_deg, 48.1);
}

TEST(PlanDesign, EquipmentFileRefusesWhatItDoesNotKnow) {
  TempDir dir;
  const auto refused = [&](const std::string& text, int line, const std::string& part) {
    const std::string path = dir.Write("e.yaml", text);
    ExpectError([&] { ReadLabEquipment(path); }, path, line, part);
  };
  refused("table: {max_rate_deg_s: 200}\nsite: {latitude_deg: 1, height_m: 3}\n", 2, "height_m");
  refused("table: {max_rate_deg_s: 200, speed: 3}\n", 1, "speed");
  refused("table: {max_rate_deg_s: 200, axes: 4}\n", 1, "axes");
  refused("table: {max_rate_deg_s: 200, axes: 1.5}\n", 1, "axes");
  refused("table: {max_rate_deg_s: -1}\n", 1, "max_rate_deg_s");
  refused("table: {max_rate_deg_s: 200,\n  positions: [up, sideways]}\n", 2, "sideways");
  refused("table: {max_rate_deg_s: 200, positions: [up, up]}\n", 1, "twice");
  refused("table: {max_rate_deg_s: 200}\nchamber: {min_C: 50, max_C: 10, ramp_C_per_min: 1, soak_min: 5}\n", 2,
          "max_C must be above min_C");
  refused("site: {latitude_deg: 10}\n", 1, "'table' is missing");
}

// The judgement at sigmas given by hand: ratio = k sigma / |L - v|.
TEST(PlanDesign, LimitsJudgedAtPredictedSigmas) {
  Spec nominal;
  nominal.Param("eps_K_ppm").value = 50;
  nominal.noise[kB_deg_h].value = 0.01;
  nominal.noise[kN_deg_rt_h].value = 0.005;
  Limits limits;
  limits.coverage_k = 2;
  for (const auto& [key, hi] : std::vector<std::pair<std::string, double>>{
           {"eps_K_ppm", 500}, {"B_deg_h", 0.02}, {"N_deg_rt_h", 0.005}}) {
    Limit l;
    l.key = key;
    l.hi = hi;
    l.lo = key == "eps_K_ppm" ? -hi : 0;
    limits.limits.push_back(l);
  }
  PlanCheck check;
  check.sigma[ParamIndex("eps_K_ppm")] = 10.0;
  check.noise.emplace();
  (*check.noise)[kB_deg_h].undetermined = true;
  (*check.noise)[kN_deg_rt_h].sigma = 1e-4;
  const LimitsAtPlan at = JudgeAtPlan(check, nominal, limits);
  ASSERT_EQ(at.limits.size(), 3u);
  EXPECT_DOUBLE_EQ(at.limits[0].ratio, 2 * 10.0 / 450);
  EXPECT_TRUE(at.limits[0].decided);
  EXPECT_EQ(at.limits[0].verdict, Verdict::kPass);
  EXPECT_FALSE(at.limits[1].sigma);
  EXPECT_FALSE(at.limits[1].decided);
  EXPECT_TRUE(at.limits[1].designable);
  EXPECT_FALSE(at.limits[2].designable) << "N's nominal lies on its limit";
  EXPECT_EQ(at.undetermined, 1);
  EXPECT_DOUBLE_EQ(at.worst, 2 * 10.0 / 450);
  check.sigma[ParamIndex("eps_K_ppm")] = 300.0;  // 2 * 300 > 450: not decided
  EXPECT_FALSE(JudgeAtPlan(check, nominal, limits).limits[0].decided);
}

// A triad's limits, a row per gyro and per pair as accept gives them, each
// at its gyro's predicted sigma: bias ratio 2 sigma / (10 - 2); the angle's
// sigma sqrt(2) 0.1 mrad (one theta of each gyro); the largest g-term at the
// largest g-term sigma, 36 deg/h/g = 0.01 deg/s/g, against 0.01: ratio 2.
TEST(PlanDesign, ATriadsLimitsAreJudgedAtEachGyrosPredictedSigmas) {
  TempDir dir;
  Spec gyro;
  gyro.Param("bias_deg_h").value = 2;
  const TriadSpec nominal = SameGyroTriad(gyro);
  const Limits limits = ReadLimits(dir.Write(
      "l.yaml", "gyrocal_limits: 1\nlimits:\n  all.bias_deg_h: {max_abs: 10}\n"
                "  inter_axis_angle_deg: {range: [89.9, 90.1]}\n  g_sensitivity_deg_s_per_g: {max_abs: 0.01}\n"
                "decision: {coverage_k: 2, rule: iso14253}\n"));
  std::array<PlanCheck, kTriadAxes> checks;
  for (int i = 0; i < kTriadAxes; ++i) {
    checks[i].sigma[ParamIndex("bias_deg_h")] = 1.0 + i;
    checks[i].sigma[ParamIndex("theta_x_mrad")] = checks[i].sigma[ParamIndex("theta_y_mrad")] = 0.1;
    for (int k = kFirstGParam; k < kFirstGParam + kNumGTerms; ++k) checks[i].sigma_all_terms[k] = 3.6;
  }
  checks[1].sigma_all_terms[kFirstGParam + 1] = 36.0;
  const LimitsAtPlan at = JudgeAtTriadPlan(checks, nominal, limits);
  ASSERT_EQ(at.limits.size(), 7u);  // three biases, three angles, the g-term
  for (int i = 0; i < kTriadAxes; ++i) {
    EXPECT_EQ(at.limits[i].limit.key, std::string(kTriadAxisNames[i]) + ".bias_deg_h");
    EXPECT_DOUBLE_EQ(at.limits[i].ratio, 2 * (1.0 + i) / 8);
    EXPECT_TRUE(at.limits[i].decided);
  }
  const double angle_sigma_deg = units::RadToDeg(std::sqrt(2.0) * 0.1e-3);
  for (int p = 3; p < 6; ++p) {
    ASSERT_TRUE(at.limits[p].sigma) << at.limits[p].limit.key;
    EXPECT_NEAR(*at.limits[p].sigma, angle_sigma_deg, 1e-9) << at.limits[p].limit.key;
    EXPECT_NEAR(at.limits[p].ratio, 2 * angle_sigma_deg / 0.1, 1e-6);
  }
  EXPECT_EQ(at.limits[6].limit.key, "g_sensitivity_deg_s_per_g");
  EXPECT_NEAR(at.limits[6].ratio, 2.0, 1e-12);
  EXPECT_FALSE(at.limits[6].decided);
  EXPECT_NEAR(at.worst, 2.0, 1e-12);
}

// A nominal on its bound: no sigma decides it, and the row says so; it
// was "not decided by any plan the design reaches within 100 h", as though
// a longer test would.
TEST(PlanDesign, ANominalOnItsBoundSaysSoNotAnyLength) {
  TempDir dir;
  const Spec nominal = ReadSpec(std::string(GYROCAL_SOURCE_DIR) + "/data/specs/fog_acceptance_nominal.yaml");
  const Limits limits = ReadLimits(dir.Write(
      "l.yaml", "gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 500}\n  bias_deg_h: {max_abs: " +
                    MessageNumber(nominal.Param("bias_deg_h").value) + "}\n"));
  const PlanDesign d = DesignPlan(Inputs(nominal, limits, false, 1, 2));
  ASSERT_EQ(d.needs_why.size(), 2u);
  EXPECT_TRUE(d.needs_s[0]);
  EXPECT_FALSE(d.needs_s[1]);
  EXPECT_EQ(d.needs_why[1], "the nominal lies on the limit: no sigma decides it");
}

TEST(PlanDesign, PlanTimeCountsMoves) {
  Plan plan;
  plan.sample_rate_hz = 1;
  for (double d : {65.0, 65.0, 600.0}) {
    Station st;
    st.id = "s" + std::to_string(plan.stations.size());
    st.duration_s = d;
    st.C_L_RA0.setIdentity();
    plan.Append(st);
  }
  LabEquipment eq;
  eq.move_s = 10;
  EXPECT_DOUBLE_EQ(PlanTime_s(plan, eq), 65 + 65 + 600 + 2 * 10);
}

// A scale-factor limit tighter than the cos loss of a misalignment nobody
// measured: IRA up alone leaves theta held, whose share (u = 10/sqrt(3)
// mrad, 1e6 (1/cos u - 1) = 16.7 ppm per angle) keeps eps_K's sigma near
// 23.6 ppm, undecided against 80 +/- 30 ppm at k = 2. The design adds the
// IRX-up and IRY-up pairs that determine both angles, and decides it.
TEST(PlanDesign, ATightScaleFactorLimitGetsTheMisalignmentPairs) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const Spec nominal = ReadSpec(source + "/data/specs/fog_acceptance_nominal.yaml");
  const Limits limits = ReadLimits(dir.Write(
      "l.yaml", "gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 80}\n  bias_deg_h: {max_abs: 1.5}\n"
                "decision: {coverage_k: 2, rule: iso14253}\n"));
  const PlanDesign d = DesignPlan(Inputs(nominal, limits, true, 1, 4));
  ASSERT_EQ(d.at_budget.limits.size(), 2u);
  const LimitPrediction& eps = d.at_budget.limits[0];
  ASSERT_TRUE(eps.sigma);
  EXPECT_TRUE(eps.decided) << *eps.sigma;
  EXPECT_LT(*eps.sigma, 1.0);  // the data's own, no held angle left
  int across_ira = 0;
  for (const Station& st : d.plan.stations)
    if (std::abs(st.C_L_RA0.col(2).dot(Eigen::Vector3d::UnitZ())) < 0.5) ++across_ira;
  EXPECT_EQ(across_ira, 4);
}

// The search judges its plans on bins predicted at a lower rate (about 120
// samples a bin): a bin's information is set by its length, so the limits'
// sigmas and decisions are those plan check gives the written plan at its
// own 100 Hz, and a design of 100 h takes seconds, not minutes.
TEST(PlanDesign, TheSearchJudgesAPlanAsPlanCheckDoesAtItsOwnRate) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const Spec nominal = ReadSpec(source + "/data/specs/fog_acceptance_nominal.yaml");
  const Limits limits = ReadLimits(dir.Write(
      "l.yaml", "gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 80}\n  bias_deg_h: {max_abs: 0.05}\n"
                "decision: {coverage_k: 2, rule: iso14253}\n"));
  // With the lab's table, and without it at a short budget for the shipped
  // limits, whose plan holds theta at 0: the held angles' shares on the bias
  // rest on the turning table's mean (300 deg/s, 150 deg a coarse sample),
  // which took 1.3e-3 of the bias sigma before the means were taken at the
  // plan's own samples.
  const Limits shipped = ReadLimits(source + "/testplans/limits_fog_acceptance.yaml");
  for (const bool equipment : {true, false}) {
    const DesignInputs in = Inputs(nominal, equipment ? limits : shipped, equipment, equipment ? 3 : 0.3, 4);
    const PlanDesign d = DesignPlan(in);
    ASSERT_EQ(d.plan.sample_rate_hz, 100.0);
    const LimitsAtPlan full = JudgeAtPlan(CheckPlan(d.plan, nominal, in.observations), nominal, *in.limits);
    ASSERT_EQ(full.limits.size(), d.at_budget.limits.size());
    int compared = 0;
    for (size_t i = 0; i < full.limits.size(); ++i) {
      const std::string& key = in.limits->limits[i].key;
      ASSERT_EQ(full.limits[i].sigma.has_value(), d.at_budget.limits[i].sigma.has_value()) << key;
      EXPECT_EQ(d.at_budget.limits[i].decided, full.limits[i].decided) << key;
      if (!full.limits[i].sigma) continue;
      EXPECT_NEAR(*d.at_budget.limits[i].sigma / *full.limits[i].sigma, 1.0, 1e-6)
          << key << (equipment ? " with" : " without") << " the equipment";
      ++compared;
    }
    EXPECT_GE(compared, 2);
  }
}

// A design of more samples than the other commands take by default (2e9:
// 6 h at 1e5 Hz) is written, and its notes say which --max-samples reads it.
TEST(PlanDesign, APlanBeyondTheDefaultSamplesSaysWhatReadsIt) {
  const std::string source = GYROCAL_SOURCE_DIR;
  const Spec nominal = ReadSpec(source + "/data/specs/fog_acceptance_nominal.yaml");
  const Limits limits = ReadLimits(source + "/testplans/limits_fog_acceptance.yaml");
  DesignInputs in = Inputs(nominal, limits, false, 6, 6);
  in.sample_rate_hz = 1e5;
  const PlanDesign d = DesignPlan(in);
  ASSERT_GT(static_cast<double>(d.plan.TotalSamples()), kDefaultMaxSamples);
  bool said = false;
  for (const std::string& n : d.notes)
    said = said || n.find("samples, more than the 2e+09 that plan check, simulate and fit take unless given "
                          "--max-samples 2.2e+09") != std::string::npos;
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace gyrocal
