// Tests of io/plan_io: the shipped plans, defaults and the timeline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "io/decimal.h"
#include "io/number.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "io/sha256.h"
#include "calib/spec.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "calib/output_kind.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

TEST(Plan, ShippedPlansReadAndRoundTrip) {
  TempDir dir;
  for (const char* name : {"rate_table_scale_factor", "misalignment", "six_position", "thermal_soak",
                           "thermal_ramp", "static_drift", "acceptance_campaign"}) {
    SCOPED_TRACE(name);
    const Plan p = ReadPlan(kSource + "/testplans/" + name + ".yaml");
    ASSERT_FALSE(p.stations.empty());
    WritePlan(p, dir.File("p.yaml"));
    const Plan q = ReadPlan(dir.File("p.yaml"));
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.latitude_deg, q.latitude_deg);
    EXPECT_EQ(p.sample_rate_hz, q.sample_rate_hz);
    ASSERT_EQ(p.stations.size(), q.stations.size());
    for (size_t i = 0; i < p.stations.size(); ++i) {
      const Station &a = p.stations[i], &b = q.stations[i];
      EXPECT_EQ(a.id, b.id);
      EXPECT_TRUE(a.C_L_RA0.isApprox(b.C_L_RA0));
      EXPECT_EQ(a.table_rate_deg_s, b.table_rate_deg_s);
      EXPECT_EQ(a.duration_s, b.duration_s);
      EXPECT_EQ(a.settle_s, b.settle_s);
      EXPECT_EQ(a.temp_C, b.temp_C);
      EXPECT_EQ(a.temp_ramp_C_per_min, b.temp_ramp_C_per_min);
      EXPECT_EQ(a.allan, b.allan);
      EXPECT_EQ(a.num_samples, b.num_samples);
    }
  }
}

TEST(Plan, DefaultsAndTimeline) {
  TempDir dir;
  const std::string path = dir.Write("p.yaml", R"(gyrocal_plan: 1
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 20
stations:
  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 20}
  - {id: b, mount: {IRX: up, IRY: north}, table_rate_deg_s: -5, duration_s: 3.05, settle_s: 1, temp_C: 30}
)");
  const Plan p = ReadPlan(path);
  EXPECT_EQ(p.settle_s, 5.0);                       // plan default
  EXPECT_EQ(p.stations[0].settle_s, 5.0);            // inherited
  EXPECT_EQ(p.stations[1].settle_s, 1.0);            // its own
  EXPECT_EQ(p.stations[0].temp_C, 20.0);            // defaults to T_ref_C
  EXPECT_EQ(p.stations[0].table_rate_deg_s, 0.0);
  EXPECT_EQ(p.stations[0].num_samples, 200);
  EXPECT_EQ(p.stations[1].num_samples, 31);  // round(3.05 * 10) = round(30.5), half away from zero
  EXPECT_EQ(p.stations[1].first_sample, 200);
  EXPECT_DOUBLE_EQ(p.SampleTime_s(200), 20.0);
  EXPECT_EQ(p.stations[1].line, 7);
}

}  // namespace
}  // namespace gyrocal
