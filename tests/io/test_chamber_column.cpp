// The optional temp_chamber_C column beside temp_C: the plan keys that make
// a simulation write it, the reader's bins carrying the chamber's line
// (against the plan's setpoints, a closed form), and the input errors: a
// plan that calls temp_C the chamber's, a triad's gyro, the chamber's column
// without the sensor's, and plan keys the lag cannot serve.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calib/error.h"
#include "calib/simulate.h"
#include "io/imu_io.h"
#include "io/observations_io.h"
#include "io/plan_io.h"
#include "pipeline/simulate_files.h"
#include "io/spec_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

// A ramp from 20 degC at 1 degC/min between two soaks, 10 Hz.
std::string PlanText(const std::string& temperature, const std::string& sensor = "") {
  return "gyrocal_plan: 1\n" + sensor + "site: {latitude_deg: 48.1}\nsample_rate_hz: 10\n" + temperature +
         "stations:\n"
         "  - {id: soak-a, mount: {IRA: up, IRX: east}, temp_C: 20, duration_s: 600}\n"
         "  - {id: ramp, mount: {IRA: up, IRX: east}, temp_C: 20, temp_ramp_C_per_min: 1, duration_s: 900}\n"
         "  - {id: soak-b, mount: {IRA: up, IRX: east}, temp_C: 35, duration_s: 900}\n";
}

TEST(ChamberColumn, SimulatedBothColumnsAreBinnedWithTheChambersLine) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", PlanText("temperature: {source: sensor, log_chamber: true}\n")));
  EXPECT_TRUE(plan.log_chamber);
  const Spec truth = ReadSpec(kSource + "/data/specs/nav_fog_lag.yaml");
  SimulateOptions sim;
  sim.noise = false;
  const std::string csv = dir.File("d.csv");
  SimulateToCsv(truth, plan, sim, csv, "");
  const std::string text = testing::ReadText(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time_s,station,rate_deg_h,temp_C,temp_chamber_C");
  const Observations obs = ReadObservations(plan, csv, ObservationOptions{});
  EXPECT_TRUE(obs.had_chamber_temperature);
  EXPECT_EQ(obs.header_line, 1);
  // soak-a is one bin (the gyro starts settled, nothing moves); the ramp
  // (the chamber moves) and soak-b (the gyro still follows) are cut into
  // bins of 60 s after the 5 s settle: 895 s is 14 bins and one of 55 s.
  ASSERT_EQ(obs.bins.size(), 1u + 15u + 15u);
  for (const Bin& b : obs.bins) {
    ASSERT_TRUE(b.HasChamber());
    const Station& st = plan.stations[b.station];
    // The setpoint is linear: its mean over the bin's samples is its value
    // at their mean time.
    const double t_mid = b.t_start_s + 0.5 * (b.samples - 1) / plan.sample_rate_hz;
    const double expected = st.temp_C + st.temp_ramp_C_per_min / 60 * (t_mid - plan.SampleTime_s(st.first_sample));
    EXPECT_NEAR(b.chamber_mean_C, expected, 1e-9) << st.id;
    EXPECT_NEAR(b.chamber_dTdt_C_per_min, st.temp_ramp_C_per_min, 1e-9) << st.id;
  }
  // The gyro's own temperature lags: on the ramp it sits r tau = 8 degC
  // below the chamber once the transient has gone (exp(-900/480) = 15% of
  // it at the ramp's end).
  const Bin& last_ramp = obs.bins[1 + 14];
  EXPECT_LT(last_ramp.temp_mean_C - last_ramp.chamber_mean_C, -6.0);
}

// Plans without the keys simulate as before: one temperature column.
TEST(ChamberColumn, WithoutTheKeyOneColumnIsWritten) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", PlanText("")));
  EXPECT_FALSE(plan.log_chamber);
  SimulateOptions sim;
  const std::string csv = dir.File("d.csv");
  SimulateToCsv(ReadSpec(kSource + "/data/specs/nav_fog_lag.yaml"), plan, sim, csv, "");
  const std::string text = testing::ReadText(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time_s,station,rate_deg_h,temp_C");
}

// temperature.noise_C: the written temperatures scatter by it, the gyro's
// output does not change (its noise has its own stream).
TEST(ChamberColumn, TemperatureNoiseIsInTheColumnsOnly) {
  TempDir dir;
  const Spec truth = ReadSpec(kSource + "/data/specs/nav_fog_lag.yaml");
  SimulateOptions sim;
  sim.seed = 3;
  const Plan quiet = ReadPlan(dir.Write("q.yaml", PlanText("temperature: {log_chamber: true}\n")));
  const Plan noisy = ReadPlan(dir.Write("n.yaml", PlanText("temperature: {log_chamber: true, noise_C: 0.01}\n")));
  EXPECT_DOUBLE_EQ(noisy.temperature_noise_C, 0.01);
  std::vector<double> rate_q, rate_n, dT, dC;
  SimulateRun(truth, quiet, sim, [&](int64_t, size_t, double, double v, double T, double C) {
    rate_q.push_back(v);
    dT.push_back(-T);
    dC.push_back(-C);
  });
  size_t i = 0;
  SimulateRun(truth, noisy, sim, [&](int64_t, size_t, double, double v, double T, double C) {
    rate_n.push_back(v);
    dT[i] += T;
    dC[i] += C;
    ++i;
  });
  EXPECT_EQ(rate_q, rate_n);
  double s_T = 0, s_C = 0, s_TC = 0;
  for (size_t k = 0; k < dT.size(); ++k) s_T += dT[k] * dT[k], s_C += dC[k] * dC[k], s_TC += dT[k] * dC[k];
  const double n = static_cast<double>(dT.size());
  EXPECT_NEAR(std::sqrt(s_T / n), 0.01, 0.0005);
  EXPECT_NEAR(std::sqrt(s_C / n), 0.01, 0.0005);
  EXPECT_LT(std::abs(s_TC / std::sqrt(s_T * s_C)), 0.03);  // two sensors, independent draws
}

std::string DataText(const std::string& header) {
  return header + "\n0,soak-a,11.2,20,20\n0.1,soak-a,11.2,20,20\n";
}

TEST(ChamberColumn, SourceChamberWithBothColumnsIsRefused) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", PlanText("temperature: {source: chamber}\n")));
  const std::string csv = dir.Write("d.csv", "# a comment\n" + DataText("time_s,station,rate_deg_h,temp_C,temp_chamber_C"));
  ExpectError([&] { ReadObservations(plan, csv, ObservationOptions{}); }, csv, 2,
              "says temp_C is the chamber's (temperature: {source: chamber}): with both columns temp_C is the "
              "gyro's own sensor");
}

TEST(ChamberColumn, ChamberColumnWithoutTheSensorsIsRefused) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", PlanText("")));
  const std::string csv = dir.Write("d.csv", DataText("time_s,station,rate_deg_h,other,temp_chamber_C"));
  ExpectError([&] { ReadObservations(plan, csv, ObservationOptions{}); }, csv, 1, "temp_chamber_C without temp_C");
}

TEST(ChamberColumn, ATriadsGyroRefusesTheChambersColumn) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", PlanText("")));
  const std::string csv = dir.Write("d.csv", DataText("time_s,station,rate_x_deg_h,temp_C,temp_chamber_C"));
  ObservationOptions x;
  x.axis = "x";
  ExpectError([&] { ReadObservations(plan, csv, x); }, csv, 1, "single gyro only for now");
}

TEST(ChamberColumn, PlanKeysTheLagCannotServeAreRefused) {
  TempDir dir;
  const std::string triad = dir.Write("t.yaml", PlanText("temperature: {source: chamber}\n", "sensor: triad\n"));
  ExpectError([&] { ReadPlan(triad); }, triad, 5, "a single gyro's for now, not a triad's");
  const std::string both = dir.Write("b.yaml", PlanText("temperature: {source: chamber, log_chamber: true}\n"));
  ExpectError([&] { ReadPlan(both); }, both, 4, "'temperature.log_chamber' with source: chamber");
  const std::string noise = dir.Write("n.yaml", PlanText("temperature: {noise_C: -1}\n"));
  EXPECT_THROW(ReadPlan(noise), Error);
  const std::string imu = dir.Write("imu.yaml",
                                    "gyrocal_plan: 1\nsensor: imu\nprocedure: free_rotation\n"
                                    "site: {latitude_deg: 48.1}\nsample_rate_hz: 100\ntemperature: {source: chamber}\n");
  ExpectError([&] { ReadImuPlan(imu); }, imu, 6, "a single gyro's for now, not an IMU's");
}

}  // namespace
}  // namespace gyrocal
