// Tests of pipeline/plan_check_files: the one dispatch on the plan's sensor
// that `gyrocal plan check` and Python's gyrocal.plan_check share. Each
// sensor's outcome is the sensor's own check (so a wrong branch fails), with
// the term settings merged as the fit merges them.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "calib/error.h"
#include "calib/params.h"
#include "io/calibration_io.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/fit_files.h"
#include "pipeline/plan_check_files.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kTriadPlan = kSource + "/testplans/triad_12_position.yaml";
const std::string kGyroNominal = kSource + "/data/specs/mems_gyro_nominal.yaml";
const std::string kImuPlan = kSource + "/testplans/imu_free_rotation.yaml";

PlanCheckRequest Request(const std::string& plan, const std::string& spec) {
  PlanCheckRequest r;
  r.plan_path = plan, r.spec_path = spec;
  return r;
}

void ExpectSameCheck(const PlanCheck& got, const PlanCheck& want) {
  EXPECT_EQ(got.sigma, want.sigma);
  EXPECT_EQ(got.sigma_all_terms, want.sigma_all_terms);
  EXPECT_EQ(got.sigma_combined, want.sigma_combined);
  EXPECT_EQ(got.fixed, want.fixed);
  EXPECT_EQ(got.off, want.off);
  EXPECT_EQ(got.bins, want.bins);
  EXPECT_EQ(got.noise_reach, want.noise_reach);
}

TEST(CheckPlanFiles, OneGyrosPlanIsOneGyrosCheck) {
  PlanCheckRequest r = Request(kPlan, kSpec);
  r.fix = {"bias_deg_h=1"};
  r.observations.bin_s = 30;
  const PlanCheckOutcome out = CheckPlanFiles(r);
  EXPECT_EQ(out.sensor, Sensor::kSingle);
  ASSERT_EQ(out.gyros.size(), 1u);
  const Plan plan = ReadPlan(kPlan);
  const TermSettings terms = MergedTerms(plan, r.fix, {});
  ExpectSameCheck(out.gyros[0], CheckPlan(plan, ReadSpec(kSpec), r.observations, &terms));
  EXPECT_TRUE(out.gyros[0].fixed[ParamIndex("bias_deg_h")]);
}

TEST(CheckPlanFiles, ATriadsPlanIsEachGyrosCheckWithItsPlanAndSettings) {
  testing::TempDir dir;
  // The plan's own per-gyro setting (fit.fix: x.KEY) reaches gyro x alone.
  std::ifstream in(kTriadPlan);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string plan_path = dir.File("triad.yaml");
  std::ofstream(plan_path) << text << "fit: {fix: [x.bias_deg_h=0]}\n";
  PlanCheckRequest r = Request(plan_path, kGyroNominal);
  r.free = {"y.eps_K_ppm"};
  const PlanCheckOutcome out = CheckPlanFiles(r);
  EXPECT_EQ(out.sensor, Sensor::kTriad);
  ASSERT_EQ(out.gyros.size(), 3u);
  const Plan plan = ReadPlan(plan_path);
  const TriadSpec triad = ReadTriadOrGyroSpec(kGyroNominal);
  const std::array<TermSettings, 3> terms = MergedTriadTerms(plan, {}, r.free);
  for (int i = 0; i < kTriadAxes; ++i)
    ExpectSameCheck(out.gyros[i], CheckPlan(GyroPlan(plan, i), triad.axes[i], ObservationOptions{}, &terms[i]));
  const int bias = ParamIndex("bias_deg_h");
  EXPECT_TRUE(out.gyros[0].fixed[bias]);
  EXPECT_FALSE(out.gyros[1].fixed[bias]);
}

TEST(CheckPlanFiles, AnImuSessionsPlanIsTheSessionsCheck) {
  const PlanCheckOutcome out = CheckPlanFiles(Request(kImuPlan, kGyroNominal));
  EXPECT_EQ(out.sensor, Sensor::kImu);
  EXPECT_TRUE(out.gyros.empty());
  const ImuPlanCheck want = CheckImuPlan(ReadImuPlan(kImuPlan), ReadTriadOrGyroSpec(kGyroNominal));
  EXPECT_EQ(out.imu.at_plan.poses, want.at_plan.poses);
  EXPECT_EQ(out.imu.at_plan.acc_scale_ppm, want.at_plan.acc_scale_ppm);
  EXPECT_EQ(out.imu.at_plan.gyro_bias_deg_h, want.at_plan.gyro_bias_deg_h);
  EXPECT_EQ(out.imu.by_poses.size(), want.by_poses.size());
  EXPECT_EQ(out.imu.acc_noise_m_s2, want.acc_noise_m_s2);
}

TEST(CheckPlanFiles, TermSettingsAreNamedInTheCallersWords) {
  for (const std::string prefix : {"--", ""}) {
    for (const std::string& plan : {kPlan, kTriadPlan}) {
      PlanCheckRequest r = Request(plan, plan == kPlan ? kSpec : kGyroNominal);
      r.option_prefix = prefix;
      r.fix = {"bias_deg_h", "bias_deg_h"};
      try {
        CheckPlanFiles(r);
        ADD_FAILURE() << plan << ": a term set twice was taken";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(prefix + "fix: 'bias_deg_h' is given twice"), std::string::npos)
            << e.what();
      }
    }
  }
}

// A nominal with no noise (a fitted spec of a plan without an allan
// station) gave "station 'x-up-north': ... give noise terms in --nominal",
// naming neither the spec nor plan check's own argument.
TEST(CheckPlanFiles, ASpecWithoutNoiseIsNamedBeforeTheCheck) {
  testing::TempDir dir;
  const std::string quiet = dir.Write("quiet.yaml", "gyrocal_spec: 1\nT_ref_C: 25\nparameters: {bias_deg_h: 0}\n");
  for (const std::string& plan : {kPlan, kTriadPlan}) {
    const std::string text = testing::ErrorTextOf([&] { CheckPlanFiles(Request(plan, quiet)); });
    EXPECT_EQ(text.rfind(quiet + ": " + (plan == kTriadPlan ? "gyro x: " : "") + "the spec's noise terms are all zero",
                         0),
              0u)
        << text;
    EXPECT_EQ(text.find("--nominal"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace gyrocal
