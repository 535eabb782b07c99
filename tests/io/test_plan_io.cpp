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
#include "io/own_logs.h"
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

namespace gyrocal {
namespace {

// A single gyro's plan with a static station and an allan station whose own
// log the plan names (line 7), written to the test's folder.
std::string OwnLogPlanText(const std::string& data_line) {
  return "gyrocal_plan: 1\n"
         "site: {latitude_deg: 45}\n"
         "sample_rate_hz: 10\n"
         "stations:\n"
         "  - {id: up, mount: {IRA: up, IRX: north}, duration_s: 60}\n"
         "  - id: night\n"
         "    mount: {IRA: up, IRX: north}\n"
         "    duration_s: 3600\n"
         "    allan: true\n" +
         data_line +
         "  - {id: down, mount: {IRA: down, IRX: north}, duration_s: 60}\n";
}

// `data:` is resolved against the plan's folder (an absolute path kept),
// its line kept for messages; the main log's timeline skips the station,
// the station's own log holds it alone from t = 0; written back as given.
TEST(PlanOwnLog, TheDataKeyIsTheStationsLogBesideThePlan) {
  TempDir dir;
  const Plan p = ReadPlan(dir.Write("p.yaml", OwnLogPlanText("    data: logs/night.csv\n")));
  const Station& night = p.stations[1];
  EXPECT_EQ(night.data_text, "logs/night.csv");
  EXPECT_EQ(night.data_path, (dir.path() / "logs/night.csv").string());
  EXPECT_EQ(night.data_line, 10);
  EXPECT_TRUE(HasOwnLogs(p));
  const Plan main = MainLogPlan(p);
  ASSERT_EQ(main.stations.size(), 2u);
  EXPECT_EQ(main.stations[1].id, "down");
  EXPECT_EQ(main.stations[1].first_sample, 600);  // right after "up": 60 s at 10 Hz
  const Plan own = LogPlan(p, "night");
  ASSERT_EQ(own.stations.size(), 1u);
  EXPECT_EQ(own.stations[0].first_sample, 0);
  EXPECT_EQ(own.stations[0].num_samples, 36000);
  ExpectError([&] { LogPlan(p, "nope"); }, p.path, 0, "the plan has no station 'nope'");
  EXPECT_NE(PlanToYaml(p).find("data: logs/night.csv"), std::string::npos) << PlanToYaml(p);
  const Plan abs = ReadPlan(dir.Write("a.yaml", OwnLogPlanText("    data: /srv/lab/night.csv\n")));
  EXPECT_EQ(abs.stations[1].data_path, "/srv/lab/night.csv");
  EXPECT_FALSE(HasOwnLogs(ReadPlan(dir.Write("n.yaml", OwnLogPlanText("")))));
}

TEST(PlanOwnLog, OnlyAnAllanStationReadsItsOwnLog) {
  TempDir dir;
  std::string text = OwnLogPlanText("");
  text.replace(text.find("duration_s: 60}\n"), 16, "duration_s: 60, data: up.csv}\n");
  const std::string path = dir.Write("p.yaml", text);
  ExpectError([&] { ReadPlan(path); }, path, 5, "station 'up' 'data': only an allan station");
  const std::string top = dir.Write("t.yaml", "allan_data: night.csv\n" + OwnLogPlanText(""));
  ExpectError([&] { ReadPlan(top); }, top, 1, "name the Allan station's own log in that station, 'data: FILE'");
}

// A --data whose file name is the station's own log's is that log (from
// wherever it is); the others are runs; one log given twice, or no run, is
// refused.
TEST(PlanOwnLog, ADataPathOfTheLogsFileNameFeedsThatStation) {
  TempDir dir;
  const Plan p = ReadPlan(dir.Write("p.yaml", OwnLogPlanText("    data: night.csv\n")));
  const PlanLogs logs = LocateOwnLogs(p, {"/data/run1.csv", "/elsewhere/night.csv", "/data/run2.csv"});
  EXPECT_EQ(logs.runs, (std::vector<std::string>{"/data/run1.csv", "/data/run2.csv"}));
  EXPECT_EQ(logs.plan.stations[1].data_path, "/elsewhere/night.csv");
  EXPECT_EQ(LocateOwnLogs(p, {"/data/run1.csv"}).plan.stations[1].data_path, dir.File("night.csv"));
  ExpectError([&] { LocateOwnLogs(p, {"r.csv", "a/night.csv", "b/night.csv"}); }, "", 0,
              "--data a/night.csv and --data b/night.csv both name the own log of station 'night'");
  ExpectError([&] { LocateOwnLogs(p, {"a/night.csv"}); }, "", 0, "the fit needs the main log");
  const std::vector<NamedPath> inputs = OwnLogInputs(logs.plan);
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0].path, "/elsewhere/night.csv");
}

}  // namespace
}  // namespace gyrocal
