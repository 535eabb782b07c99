// The chamber's temperature in the log, end to end: simulated from a spec
// with a thermal lag, fitted with the plan's temperature.source (the lag
// recovered), refused when the plan calls it the sensor's (exit 2, the
// mistake and the key named, nothing written), written with
// --accept-misfit; compensated with the lag, the ramps come back to the
// Earth rate; plan check predicts the lag's sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "budget_helpers.h"
#include "calib/spec.h"
#include "cli/gyrocal_runner.h"
#include "io/spec_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::Result;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kChamberPlan = kSource + "/testplans/thermal_chamber.yaml";
const std::string kTruth = kSource + "/data/specs/nav_fog_lag.yaml";

// The chamber plan with temperature.source: sensor (the lab's mistake).
std::string SensorPlan(const TempDir& dir) {
  std::string text = testing::ReadText(kChamberPlan);
  const std::string key = "temperature: {source: chamber}";
  text.replace(text.find(key), key.size(), "temperature: {source: sensor}");
  return dir.Write("sensor.yaml", text);
}

std::string SimulateChamberLog(const TempDir& dir, const std::string& extra = "") {
  const std::string csv = dir.File("chamber.csv");
  const Result sim = Gyrocal("simulate --spec " + kTruth + " --plan " + kChamberPlan + " --out " + csv +
                             " --seed 4801" + extra, dir);
  EXPECT_EQ(sim.code, 0) << sim.err;
  return csv;
}

TEST(ThermalLagCli, ChamberLogCalledTheSensorsIsRefused) {
  TempDir dir;
  const std::string csv = SimulateChamberLog(dir), out = dir.File("spec.yaml");
  const Result r = Gyrocal("fit --plan " + SensorPlan(dir) + " --data " + csv + " --out " + out, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("temp_C looks like the chamber's temperature"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("set temperature: {source: chamber} in the plan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(csv), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  const Result accepted =
      Gyrocal("fit --plan " + SensorPlan(dir) + " --data " + csv + " --out " + out + " --accept-misfit", dir);
  ASSERT_EQ(accepted.code, 0) << accepted.err;
  const Spec spec = ReadSpec(out);
  bool warned = false;
  for (const std::string& w : spec.warnings)
    warned = warned || w.find("temp_C looks like the chamber's temperature") != std::string::npos;
  EXPECT_TRUE(warned);
}

// A chamber's log of a gyro whose sensor has no lag (white noise alone):
// past hours the profile is a valley (bias_Tdot over the lag stands in for
// bias_T1), and seed 700353 walked to a lag of 42 h, bias_Tdot 27 +/- 3
// deg/h/(degC/min), refused as implausible. The lag stays within the
// profile's grid (2 h): that run fits, its bias_T1 near the truth's 0.
TEST(ThermalLagCli, NoLagIsNotWalkedToHoursAlongTheValley) {
  TempDir dir;
  const std::string truth = testing::ReplacedOnce(testing::ReadText(kSource + "/data/specs/table1_fog.yaml"),
                                                  "N_deg_rt_h:         {value: 0.6}",
                                                  "N_deg_rt_h:         {value: 0.05}");
  const std::string spec = dir.Write("white.yaml", truth), csv = dir.File("c.csv"), out = dir.File("s.yaml");
  ASSERT_EQ(Gyrocal("simulate --spec " + spec + " --plan " + kChamberPlan + " --out " + csv + " --seed 700353", dir).code,
            0);
  const Result r = Gyrocal("fit --plan " + kChamberPlan + " --data " + csv + " --out " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Spec fitted = ReadSpec(out);
  const Estimate& t1 = fitted.Param("bias_T1_deg_h_per_C");
  // Shown or not against zero, its value within three sigmas of the truth's 0.
  const double t1_value = t1.not_significant ? t1.tested_value : t1.value;
  const double t1_sigma = t1.not_significant ? t1.tested_sigma : t1.sigma.value_or(0.0);
  EXPECT_GT(t1_sigma, 0.0);
  EXPECT_LT(std::abs(t1_value), 3 * t1_sigma);
  if (fitted.thermal_lag && !fitted.thermal_lag->undetermined) {
    EXPECT_LE(fitted.thermal_lag->value, 7680.0);
  }
}

TEST(ThermalLagCli, ChamberLogFitsTheLag) {
  TempDir dir;
  const std::string csv = SimulateChamberLog(dir), out = dir.File("spec.yaml");
  const Result r = Gyrocal("fit --plan " + kChamberPlan + " --data " + csv + " --out " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("thermal_lag_s"), std::string::npos) << r.out;
  const Spec spec = ReadSpec(out);
  ASSERT_TRUE(spec.thermal_lag && spec.thermal_lag->sigma);
  EXPECT_LT(std::abs(spec.thermal_lag->value - 480.0), 2 * *spec.thermal_lag->sigma);
  const Estimate& tdot = spec.Param("bias_Tdot_deg_h_per_C_min");
  ASSERT_TRUE(tdot.sigma);
  EXPECT_LT(std::abs(tdot.value - 0.02), 2 * *tdot.sigma);
  // The lag has its row in the budget beside the held theta's shares: its
  // type A alone, which is its sigma.
  const nlohmann::json budget = testing::UncertaintyBudget(spec);
  ASSERT_TRUE(!budget.is_null() && budget.contains("thermal_lag_s")) << budget;
  EXPECT_TRUE(budget["bias_deg_h"].contains("held: theta_x_mrad")) << budget;
  EXPECT_DOUBLE_EQ(budget["thermal_lag_s"]["type_a"].get<double>(), *spec.thermal_lag->sigma);
  EXPECT_DOUBLE_EQ(budget["thermal_lag_s"]["combined"].get<double>(), *spec.thermal_lag->sigma);
  // The sheet's budget table keeps its columns: the lag's missing shares
  // are dashes under them, not the combined sigma under a held term.
  const std::string html = dir.File("sheet.html");
  ASSERT_EQ(Gyrocal("report --spec " + out + " --out " + html, dir).code, 0);
  const std::string sheet = testing::ReadText(html);
  const size_t row = sheet.find("<tr><td><code>thermal_lag_s</code></td>");
  ASSERT_NE(row, std::string::npos) << sheet;
  const std::string cells = sheet.substr(row, sheet.find("</tr>", row) - row);
  EXPECT_NE(cells.find("&ndash;"), std::string::npos) << cells;
}

// Mean compensated rate of one station's rows (the rate_deg_h column).
double StationMean(const std::string& csv, const std::string& station) {
  std::ifstream in(csv);
  std::string line;
  int rate_col = -1, station_col = -1;
  double sum = 0;
  long n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (rate_col < 0) {
      for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] == "rate_deg_h") rate_col = static_cast<int>(i);
        if (f[i] == "station") station_col = static_cast<int>(i);
      }
      continue;
    }
    if (f[station_col] != station) continue;
    sum += std::stod(f[rate_col]);
    ++n;
  }
  return n ? sum / n : NAN;
}

// The truth's spec compensating its own noise-free chamber log: with the
// chamber-source plan the lag is applied and a ramp comes back to the Earth
// rate about up (15.041067 sin 48.1 deg = 11.2019 deg/h); without the plan,
// temp_C taken for the gyro's leaves D_T1 r tau - about 0.03 deg/h.
TEST(ThermalLagCli, CompensationAppliesTheLag) {
  TempDir dir;
  const std::string csv = SimulateChamberLog(dir, " --no-noise");
  const double earth_up = 15.041067 * std::sin(48.1 * M_PI / 180);
  const Result with = Gyrocal("compensate --spec " + kTruth + " --plan " + kChamberPlan + " --data " + csv +
                                  " --out " + dir.File("c.csv"),
                              dir);
  ASSERT_EQ(with.code, 0) << with.err;
  const Result without =
      Gyrocal("compensate --spec " + kTruth + " --data " + csv + " --out " + dir.File("n.csv"), dir);
  ASSERT_EQ(without.code, 0) << without.err;
  // The lag's transient at the ramp's start is in the mean: the filter
  // matches it, so what is left is the dT/dt window's and rounding.
  EXPECT_NEAR(StationMean(dir.File("c.csv"), "ramp-p20"), earth_up, 2e-3);
  EXPECT_GT(std::abs(StationMean(dir.File("n.csv"), "ramp-p20") - earth_up), 0.015);
}

TEST(ThermalLagCli, PlanCheckPredictsTheLag) {
  TempDir dir;
  const Result r = Gyrocal("plan check --plan " + kChamberPlan + " --spec " + kTruth, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("thermal_lag_s"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace gyrocal
