// Tests of pipeline/import_files: the one dispatch on the plan's sensor of
// `gyrocal import`. Each sensor's outcome is its own importer's (so a wrong
// branch fails), and the refusals are the dispatch's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "calib/error.h"
#include "io/calibration_io.h"
#include "io/plan_io.h"
#include "pipeline/import_files.h"
#include "pipeline/simulate_files.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kTriadPlan = kSource + "/testplans/triad_12_position.yaml";
const std::string kGyroNominal = kSource + "/data/specs/mems_gyro_nominal.yaml";
const std::string kImuPlan = kSource + "/testplans/imu_free_rotation.yaml";

// A log with a station column, as `gyrocal simulate` writes it.
std::string SimulatedLog(const testing::TempDir& dir, const std::string& spec, const std::string& plan) {
  SimulateRequest r;
  r.spec_path = spec, r.plan_path = plan;
  const Simulation sim = ReadSimulation(r);
  const std::string path = dir.File(sim.gyros == 1 ? "one.csv" : "triad.csv");
  WriteSimulationCsv(sim, path, "");
  return path;
}

ImportRequest Request(const std::string& plan, const std::vector<std::string>& in) {
  ImportRequest r;
  r.plan_path = plan, r.in_paths = in;
  return r;
}

std::string MessageOf(const ImportRequest& r) {
  return testing::ErrorTextOf([&] { ImportFiles(r); });
}

TEST(ImportFiles, OneGyrosPlanIsOneGyrosImport) {
  testing::TempDir dir;
  const std::string log = SimulatedLog(dir, kSpec, kPlan);
  const ImportOutcome out = ImportFiles(Request(kPlan, {log}));
  EXPECT_EQ(out.sensor, Sensor::kSingle);
  const ImportResult want = ImportLogs(ReadPlan(kPlan), {log}, {}, LogSyntax{});
  ASSERT_EQ(out.gyro.stations.size(), want.stations.size());
  ASSERT_FALSE(want.stations.empty());
  for (size_t i = 0; i < want.stations.size(); ++i) {
    EXPECT_EQ(out.gyro.stations[i].station, want.stations[i].station);
    EXPECT_EQ(out.gyro.stations[i].begin, want.stations[i].begin);
    EXPECT_EQ(out.gyro.stations[i].end, want.stations[i].end);
    EXPECT_EQ(out.gyro.stations[i].samples, want.stations[i].samples);
  }
  EXPECT_EQ(out.gyro.sha256, want.sha256);
  EXPECT_TRUE(out.triad.stations.empty());
}

TEST(ImportFiles, ATriadsPlanIsTheTriadsImport) {
  testing::TempDir dir;
  const std::string log = SimulatedLog(dir, kGyroNominal, kTriadPlan);
  const ImportOutcome out = ImportFiles(Request(kTriadPlan, {log}));
  EXPECT_EQ(out.sensor, Sensor::kTriad);
  const TriadImportResult want = ImportTriadLog(ReadPlan(kTriadPlan), log, {}, LogSyntax{});
  EXPECT_EQ(out.triad.rows, want.rows);
  ASSERT_EQ(out.triad.stations.size(), want.stations.size());
  for (size_t i = 0; i < want.stations.size(); ++i) {
    EXPECT_EQ(out.triad.stations[i].begin, want.stations[i].begin);
    EXPECT_EQ(out.triad.stations[i].end, want.stations[i].end);
  }
  EXPECT_EQ(out.triad.rows_rate_deg_s, want.rows_rate_deg_s);
  EXPECT_TRUE(out.gyro.stations.empty());
}

TEST(ImportFiles, RefusesWhatNoImportTakes) {
  EXPECT_NE(MessageOf(Request(kImuPlan, {kPlan})).find("an IMU session (sensor: imu) is not cut into stations"),
            std::string::npos);
  testing::TempDir dir;
  const std::string log = SimulatedLog(dir, kGyroNominal, kTriadPlan);
  EXPECT_EQ(MessageOf(Request(kTriadPlan, {log, log})), "--in: a triad's import takes one log");
  ImportRequest r = Request(kTriadPlan, {log, log});
  r.option_prefix = "";
  EXPECT_EQ(MessageOf(r), "in: a triad's import takes one log");
}

}  // namespace
}  // namespace gyrocal
