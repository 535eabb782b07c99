// The progress hook (calib/progress_hook.h) through the library: reading a
// data file and the campaign fit report to it from the calling thread, and
// a hook that throws stops the work with its exception, leaving the library
// usable.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "calib/progress_hook.h"
#include "estimators/campaign.h"
#include "io/observations_io.h"
#include "io/plan_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
struct Stopped {};

CampaignFit FitShipped(const Plan& plan) {
  CampaignInputs in;
  in.plan = &plan;
  in.options.terms = plan.fit_terms;
  std::vector<Observations> runs;
  runs.push_back(ReadObservations(plan, kSource + "/data/campaign/table1_campaign.csv", ObservationOptions{}));
  return FitCampaign(in, std::move(runs));
}

TEST(ProgressHook, ScopesNestAndRestore) {
  EXPECT_FALSE(HasProgressHook());
  ReportProgress("nothing", 0.5);  // no hook: nothing happens
  int outer = 0, inner = 0;
  {
    const ProgressHookScope a([&](const std::string&, double) { ++outer; });
    {
      const ProgressHookScope b([&](const std::string&, double) { ++inner; });
      ReportProgress("x", 0.1);
    }
    ReportProgress("x", 0.2);
  }
  EXPECT_FALSE(HasProgressHook());
  EXPECT_EQ(outer, 1);
  EXPECT_EQ(inner, 1);
}

TEST(ProgressHook, ReadingAndTheFitReportInOrder) {
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  std::vector<std::pair<std::string, double>> heard;
  const ProgressHookScope scope([&](const std::string& stage, double f) { heard.emplace_back(stage, f); });
  const CampaignFit fit = FitShipped(plan);
  ASSERT_TRUE(fit.converged);
  std::vector<double> reading, fitting;
  for (const auto& [stage, f] : heard) {
    if (stage.rfind("reading ", 0) == 0) reading.push_back(f);
    if (stage == "fit") fitting.push_back(f);
  }
  ASSERT_GE(reading.size(), 10u);  // a report per thousandth of the file
  EXPECT_TRUE(std::is_sorted(reading.begin(), reading.end()));
  EXPECT_GT(reading.back(), 0.99);
  ASSERT_GE(fitting.size(), 4u);
  EXPECT_TRUE(std::is_sorted(fitting.begin(), fitting.end()));
  EXPECT_EQ(fitting.back(), 1.0);
}

TEST(ProgressHook, AHookThatThrowsStopsTheWork) {
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  for (const char* stop_at : {"reading", "fit"}) {
    bool past = false;
    {
      const ProgressHookScope scope([&](const std::string& stage, double f) {
        if (stage.rfind(stop_at, 0) == 0 && f > 0.3) throw Stopped{};
        past = past || (std::string(stop_at) == "reading" && stage == "fit");
      });
      EXPECT_THROW(FitShipped(plan), Stopped) << stop_at;
    }
    EXPECT_FALSE(past) << stop_at;  // stopped while reading: the fit never began
  }
  EXPECT_TRUE(FitShipped(plan).converged);  // and the library works on
}

}  // namespace
}  // namespace gyrocal
