// Tests of pipeline/fit_files: the one dispatch on the sensor kind that
// `gyrocal fit` and Python's gyrocal.fit share, and its checks named in the
// caller's words ("--exclude" for the program, "exclude" for Python).
#include <gtest/gtest.h>

#include <string>

#include "calib/error.h"
#include "pipeline/fit_files.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kData = kSource + "/data/campaign/table1_campaign.csv";
const std::string kImuPlan = kSource + "/testplans/imu_free_rotation.yaml";
const std::string kImuLog = kSource + "/data/imu/hand_session.csv";

FitRequest Request(const std::string& plan, const std::vector<std::string>& data, const std::string& prefix) {
  FitRequest r;
  r.plan_path = plan, r.data_paths = data, r.option_prefix = prefix;
  return r;
}

std::string MessageOf(const FitRequest& r) {
  return testing::ErrorTextOf([&] { FitFiles(r); });
}

TEST(FitFiles, TheShippedCampaignIsOneGyrosFit) {
  const FitOutcome fit = FitFiles(Request(kPlan, {kData}, "--"));
  EXPECT_EQ(fit.kind, FitKind::kGyro);
  ASSERT_TRUE(fit.converged) << fit.failed_where << ": " << fit.solver_report;
  ASSERT_TRUE(fit.campaign.spec.fit.has_value());
  EXPECT_EQ(fit.notes, fit.campaign.spec.fit->notes);
}

TEST(FitFiles, AnImuSessionGoesByItsPlan) {
  const FitOutcome fit = FitFiles(Request(kImuPlan, {kImuLog}, ""));
  EXPECT_EQ(fit.kind, FitKind::kImu);
  EXPECT_TRUE(fit.converged);
  EXPECT_EQ(fit.imu_data_path, kImuLog);
  EXPECT_FALSE(fit.imu_samples.t_s.empty());
  EXPECT_EQ(fit.notes, fit.imu.notes);
}

TEST(FitFiles, ChecksNameTheCallersArguments) {
  for (const std::string prefix : {"--", ""}) {
    FitRequest r = Request(kPlan, {kData}, prefix);
    r.exclude = {"nosuch"};
    EXPECT_NE(MessageOf(r).find(prefix + "exclude: the plan "), std::string::npos) << MessageOf(r);
    r = Request(kPlan, {kData}, prefix);
    r.fix = {"bias_deg_h", "bias_deg_h"};
    EXPECT_NE(MessageOf(r).find(prefix + "fix: 'bias_deg_h' is given twice"), std::string::npos) << MessageOf(r);
    r = Request(kImuPlan, {kImuLog, kImuLog}, prefix);
    EXPECT_NE(MessageOf(r).find(prefix + "data: an IMU session is one log; 2 were given"), std::string::npos)
        << MessageOf(r);
    r = Request(kPlan, {}, prefix);
    EXPECT_EQ(MessageOf(r), prefix + "data: no runs given");
  }
  FitRequest r = Request(kImuPlan, {kImuLog}, "");
  r.clip_outliers_k = -1;  // checked before any reading, whatever the sensor
  EXPECT_NE(MessageOf(r).find("K must be positive"), std::string::npos) << MessageOf(r);
}

}  // namespace
}  // namespace gyrocal
