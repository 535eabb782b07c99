// The chamber's temperature logged beside the gyro's sensor (temp_chamber_C
// and temp_C), end to end: simulated with the plan's temperature.log_chamber,
// fitted (the lag measured from the two columns, the temperature terms on
// the sensor's), refused with the columns swapped (exit 2, file and line,
// nothing written) and with a plan that calls temp_C the chamber's; the lag
// on the spec sheet, in the MATLAB export's dropped terms and in the fleet
// registry with its unit; the measured lag compensating the chamber's
// own log. On a short run: identical and noise-equal columns leave the lag
// undetermined (bounded where the noise gives a bound), a 30 s lag is
// measured, the chamber's thermometer in both columns names a fix that
// fits, and `import --columns` maps (and --scale scales) temp_chamber_C.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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
// The misalignment the plan (IA up only) cannot see, fixed at its truth as
// a lab that knows its fixture would (tests/estimators/test_thermal_lag.cpp).
const std::string kFixTheta = " --fix theta_x_mrad=0 --fix theta_y_mrad=0";

// The chamber plan with its temperature key replaced.
std::string PlanWith(const TempDir& dir, const std::string& name, const std::string& temperature) {
  std::string text = testing::ReadText(kChamberPlan);
  const std::string key = "temperature: {source: chamber}";
  text.replace(text.find(key), key.size(), temperature);
  return dir.Write(name, text);
}
std::string TwoColumnPlan(const TempDir& dir) {
  return PlanWith(dir, "both.yaml", "temperature: {source: sensor, log_chamber: true, noise_C: 0.01}");
}

std::string Simulate(const TempDir& dir, const std::string& plan, const std::string& name) {
  const std::string csv = dir.File(name);
  const Result sim = Gyrocal("simulate --spec " + kTruth + " --plan " + plan + " --out " + csv + " --seed 4801", dir);
  EXPECT_EQ(sim.code, 0) << sim.err;
  return csv;
}

double Z(const Spec& fitted, const Spec& truth, const std::string& key) {
  const Estimate& e = fitted.Param(key);
  return (e.value - truth.Param(key).value) / e.sigma.value_or(NAN);
}

// The 480 s lag from the two columns, and the temperature terms fitted on
// the sensor's temperature, each within 2 sigma of the truth.
TEST(ChamberColumnCli, BothColumnsMeasureTheLag) {
  TempDir dir;
  const std::string plan = TwoColumnPlan(dir), csv = Simulate(dir, plan, "both.csv"), out = dir.File("s.yaml");
  const std::string text = testing::ReadText(csv);
  const size_t header = text.find('\n') + 1;  // after the provenance comment
  EXPECT_EQ(text.substr(header, text.find('\n', header) - header), "time_s,station,rate_deg_h,temp_C,temp_chamber_C");
  const Result r = Gyrocal("fit --plan " + plan + " --data " + csv + " --out " + out + kFixTheta, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("thermal_lag_s"), std::string::npos) << r.out;
  const Spec spec = ReadSpec(out);
  ASSERT_TRUE(spec.thermal_lag && spec.thermal_lag->sigma);
  const double lag = spec.thermal_lag->value, sigma = *spec.thermal_lag->sigma;
  std::printf("thermal_lag_s %.3f +/- %.3f s\n", lag, sigma);
  EXPECT_LT(std::abs(lag - 480.0), 2 * sigma);
  // Bin means of 600 samples at 0.01 degC: 4e-4 degC a bin, 0.024 s of lag
  // a bin on a ramp of 1 degC/min, over some 150 bins that move: about
  // 0.002 s (measured 0.005, the largest of the three sigmas).
  EXPECT_LT(sigma, 0.05);
  EXPECT_GT(sigma, 0.001);
  const Spec truth = ReadSpec(kTruth);
  for (const char* key : {"bias_T1_deg_h_per_C", "bias_Tdot_deg_h_per_C_min"}) {
    std::printf("%s z %.2f\n", key, Z(spec, truth, key));
    EXPECT_LT(std::abs(Z(spec, truth, key)), 2.0) << key;
  }
  ASSERT_TRUE(spec.covariance);
  EXPECT_EQ(spec.covariance->parameters.back(), "thermal_lag_s");
  bool noted = false;
  for (const std::string& n : spec.fit->notes) noted = noted || n.find("measured from temp_C") != std::string::npos;
  EXPECT_TRUE(noted);
  for (const std::string& w : spec.warnings) ADD_FAILURE() << "warning on clean data: " << w;
}

// temp_C and temp_chamber_C swapped in the header: the chamber's column
// lags the sensor's by the 480 s; refused naming the header's line (line 2,
// after the provenance comment), nothing written.
TEST(ChamberColumnCli, SwappedColumnsAreRefused) {
  TempDir dir;
  const std::string plan = TwoColumnPlan(dir), csv = Simulate(dir, plan, "both.csv"), out = dir.File("s.yaml");
  std::string text = testing::ReadText(csv);
  const std::string header = "temp_C,temp_chamber_C\n";
  text.replace(text.find(header), header.size(), "temp_chamber_C,temp_C\n");
  const std::string swapped = dir.Write("swapped.csv", text);
  const Result r = Gyrocal("fit --plan " + plan + " --data " + swapped + " --out " + out + kFixTheta, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(swapped + ":2: temp_chamber_C does not lead temp_C"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ChamberColumnCli, ChamberSourceWithBothColumnsIsRefused) {
  TempDir dir;
  const std::string csv = Simulate(dir, TwoColumnPlan(dir), "both.csv"), out = dir.File("s.yaml");
  const Result r = Gyrocal("fit --plan " + kChamberPlan + " --data " + csv + " --out " + out, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(csv + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("temperature: {source: chamber}"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A triad's and an IMU's plan asking for the lag: refused by name, exit 2,
// before any data is read (the lag is a single gyro's for now).
TEST(ChamberColumnCli, ATriadsOrAnImusLagIsRefused) {
  TempDir dir;
  for (const char* name : {"triad_rate_table", "imu_ferraris"}) {
    std::string text = testing::ReadText(kSource + "/testplans/" + name + ".yaml");
    const size_t at = text.find("sample_rate_hz:");
    text.insert(at, "temperature: {source: chamber}\n");
    const std::string plan = dir.Write(std::string(name) + ".yaml", text), out = dir.File("s.yaml");
    const Result r = Gyrocal("fit --plan " + plan + " --data " + dir.File("none.csv") + " --out " + out, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("single gyro's for now"), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// Mean of one station's rows of a CSV column.
double StationMean(const std::string& csv, const std::string& station, const std::string& column) {
  std::ifstream in(csv);
  std::string line;
  int col = -1, station_col = -1;
  double sum = 0;
  long n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (col < 0) {
      for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] == column) col = static_cast<int>(i);
        if (f[i] == "station") station_col = static_cast<int>(i);
      }
      continue;
    }
    if (f[station_col] != station) continue;
    sum += std::stod(f[col]);
    ++n;
  }
  return n ? sum / n : NAN;
}

// The spec measured from the two columns goes everywhere a spec goes: the
// sheet's line, the MATLAB export's dropped term, a fleet parameter row in
// s; and compensating the chamber's own log of the same run (its temp_C the
// chamber's) with it brings a ramp back to the Earth rate about up
// (15.041067 sin 48.1 deg = 11.2019 deg/h) within its noise (N 0.001
// deg/sqrt(h) over 1495 s: 0.0016 deg/h), where the same spec without the
// lag leaves D_T1 (T_chamber - T_gyro), up to D_T1 r tau = 0.004 / 60 * 480
// = 0.032 deg/h once the ramp's transient has gone (measured 0.028 over
// the station).
TEST(ChamberColumnCli, TheMeasuredLagGoesWhereTheSpecGoes) {
  TempDir dir;
  const std::string plan = TwoColumnPlan(dir), csv = Simulate(dir, plan, "both.csv"), spec = dir.File("s.yaml");
  ASSERT_EQ(Gyrocal("fit --plan " + plan + " --data " + csv + " --out " + spec + kFixTheta + " --serial LAG-1", dir).code, 0);

  const Result sheet = Gyrocal("report --spec " + spec + " --out " + dir.File("sheet.html"), dir);
  ASSERT_EQ(sheet.code, 0) << sheet.err;
  const std::string html = testing::ReadText(dir.File("sheet.html"));
  EXPECT_NE(html.find("thermal lag behind the chamber (first order)"), std::string::npos);
  EXPECT_NE(html.find("<code>thermal_lag_s</code>"), std::string::npos);

  const Result m = Gyrocal("export --spec " + spec + " --to matlab --out " + dir.File("g.m"), dir);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(testing::ReadText(dir.File("g.m")).find("Not representable in gyroparams: thermal_lag_s = 4"),
            std::string::npos);

  const std::string db = dir.File("fleet.db");
  const Result add = Gyrocal("fleet add --db " + db + " " + spec, dir);
  ASSERT_EQ(add.code, 0) << add.err;
  const Spec fitted = ReadSpec(spec);
  const Result h = Gyrocal("fleet history --db " + db + " --serial " + fitted.gyro_serial, dir);
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.out.find("thermal_lag_s (s)"), std::string::npos) << h.out;

  const std::string chamber_csv = Simulate(dir, kChamberPlan, "chamber.csv");
  const double earth_up = 15.041067 * std::sin(48.1 * M_PI / 180);
  ASSERT_EQ(Gyrocal("compensate --spec " + spec + " --plan " + kChamberPlan + " --data " + chamber_csv + " --out " +
                        dir.File("c.csv"),
                    dir)
                .code,
            0);
  ASSERT_EQ(Gyrocal("compensate --spec " + spec + " --data " + chamber_csv + " --out " + dir.File("n.csv"), dir).code, 0);
  const double with = StationMean(dir.File("c.csv"), "ramp-p20", "rate_deg_h") - earth_up;
  const double without = StationMean(dir.File("n.csv"), "ramp-p20", "rate_deg_h") - earth_up;
  std::printf("ramp-p20 residual: %.5f deg/h with the lag, %.5f without\n", with, without);
  EXPECT_LT(std::abs(with), 0.004);
  EXPECT_GT(std::abs(without), 0.015);
}

// A short chamber run for the lag's loose ends (under a second a test):
// soaks at 0, 15 and 30 degC (three, so bias_T1 is determined beside
// bias_T2), 1 degC/min ramps of 15 min between them, each soak with rates
// of +/-100 deg/s (IRA up). `temperature` is the plan's key.
std::string ShortPlan(const TempDir& dir, const std::string& name, const std::string& temperature) {
  const std::string mount = "mount: {IRA: up, IRX: east}";
  return dir.Write(name, "gyrocal_plan: 1\nname: short chamber run\nsite: {latitude_deg: 48.1}\nsample_rate_hz: 10\n"
                         "T_ref_C: 25\nsettle_s: 5\ngrade: navigation\n" + temperature + "\nstations:\n"
                         "  - {id: p00-dwell, " + mount + ", temp_C: 0, duration_s: 300}\n"
                         "  - {id: p00+100, " + mount + ", temp_C: 0, table_rate_deg_s: 100, duration_s: 60}\n"
                         "  - {id: p00-100, " + mount + ", temp_C: 0, table_rate_deg_s: -100, duration_s: 60}\n"
                         "  - {id: ramp-p00, " + mount + ", temp_C: 0, temp_ramp_C_per_min: 1, duration_s: 900}\n"
                         "  - {id: p15-dwell, " + mount + ", temp_C: 15, duration_s: 300}\n"
                         "  - {id: p15+100, " + mount + ", temp_C: 15, table_rate_deg_s: 100, duration_s: 60}\n"
                         "  - {id: p15-100, " + mount + ", temp_C: 15, table_rate_deg_s: -100, duration_s: 60}\n"
                         "  - {id: ramp-p15, " + mount + ", temp_C: 15, temp_ramp_C_per_min: 1, duration_s: 900}\n"
                         "  - {id: p30-dwell, " + mount + ", temp_C: 30, duration_s: 300}\n"
                         "  - {id: p30+100, " + mount + ", temp_C: 30, table_rate_deg_s: 100, duration_s: 60}\n"
                         "  - {id: p30-100, " + mount + ", temp_C: 30, table_rate_deg_s: -100, duration_s: 60}\n");
}

// The lag's truth spec with its lag replaced (none: "").
std::string TruthWithLag(const TempDir& dir, const std::string& lag) {
  std::string text = testing::ReadText(kTruth);
  const std::string key = "thermal_lag_s:             {value: 480}";
  text.replace(text.find(key), key.size(), lag.empty() ? "" : "thermal_lag_s: {value: " + lag + "}");
  return dir.Write("truth" + lag + ".yaml", text);
}

Result FitShort(const TempDir& dir, const std::string& plan, const std::string& truth, const std::string& out) {
  const std::string csv = dir.File("short.csv");
  const Result sim = Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + csv + " --seed 4802", dir);
  EXPECT_EQ(sim.code, 0) << sim.err;
  return Gyrocal("fit --plan " + plan + " --data " + csv + " --out " + out + kFixTheta, dir);
}

// temp_chamber_C equal to temp_C sample for sample (no thermometer noise,
// no lag): no lag is told, and none printed: thermal_lag_s undetermined by
// name, without a bound (the columns' difference has no noise to scale
// one by), on the console and in the spec.
TEST(ChamberColumnCli, IdenticalColumnsLeaveTheLagUndetermined) {
  TempDir dir;
  const std::string plan = ShortPlan(dir, "p.yaml", "temperature: {source: sensor, log_chamber: true}");
  const std::string out = dir.File("s.yaml");
  const Result r = FitShort(dir, plan, TruthWithLag(dir, ""), out);
  ASSERT_EQ(r.code, 0) << r.err;
  const size_t undetermined = r.out.find("undetermined (no value): ");
  ASSERT_NE(undetermined, std::string::npos) << r.out;
  const std::string line = r.out.substr(undetermined, r.out.find('\n', undetermined) - undetermined);
  EXPECT_NE(line.find("thermal_lag_s"), std::string::npos) << line;
  EXPECT_EQ(line.find("thermal_lag_s (lag <"), std::string::npos) << line;
  const Spec spec = ReadSpec(out);
  ASSERT_TRUE(spec.thermal_lag);
  EXPECT_TRUE(spec.thermal_lag->undetermined);
  EXPECT_FALSE(spec.thermal_lag->sigma);
  EXPECT_FALSE(spec.thermal_lag->upper_bound);
  EXPECT_EQ(spec.thermal_lag->value, 0.0);
  EXPECT_NE(spec.thermal_lag->note.find("same readings"), std::string::npos) << spec.thermal_lag->note;
  EXPECT_EQ(testing::ReadText(out).find("sigma: 1e-1"), std::string::npos);
}

// The short plan with both columns logged, each thermometer with its own
// 0.01 degC noise, fitted with the gyro lagging the chamber by lag_s ("" for
// none); *spec is the spec written on success.
Result FitTwoNoisyColumns(const TempDir& dir, const std::string& lag_s, Spec* spec) {
  const std::string plan =
      ShortPlan(dir, "p.yaml", "temperature: {source: sensor, log_chamber: true, noise_C: 0.01}");
  const std::string out = dir.File("s.yaml");
  const Result r = FitShort(dir, plan, TruthWithLag(dir, lag_s), out);
  if (r.code == 0) *spec = ReadSpec(out);
  return r;
}

// The two columns each with their own 0.01 degC noise and no lag: the lag
// does not show, bounded. Bin means of 600 samples: 4.1e-4 degC each, 5.8e-4
// their difference (the fit's residual rms: 5.9e-4), 0.035 s of lag a bin
// on the 1 degC/min ramps, over their 30 bins 0.0064 s, more with the
// offset fitted beside the lag (measured 0.011 s: 0.0022 +/- 0.011 s, the
// bound at k = 2 0.025 s); asserted between 0.009 and 0.045 s.
TEST(ChamberColumnCli, NoLagWithinTheThermometersNoiseIsBounded) {
  TempDir dir;
  Spec spec;
  const Result r = FitTwoNoisyColumns(dir, "", &spec);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(spec.thermal_lag);
  EXPECT_TRUE(spec.thermal_lag->undetermined);
  EXPECT_FALSE(spec.thermal_lag->sigma);
  ASSERT_TRUE(spec.thermal_lag->upper_bound && spec.thermal_lag->upper_bound_k2);
  const double k1 = *spec.thermal_lag->upper_bound, k2 = *spec.thermal_lag->upper_bound_k2;
  std::printf("thermal_lag_s < %.4f s (k = 1), < %.4f s (k = 2)\n", k1, k2);
  EXPECT_GT(k2, 0.009);
  EXPECT_LT(k2, 0.045);
  EXPECT_GT(k2, k1);
  EXPECT_NE(r.out.find("thermal_lag_s (lag < "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" s, 95%)"), std::string::npos) << r.out;
}

// A real small lag, 30 s behind a 1 degC/min ramp (0.5 degC between the
// columns): measured, within 2 sigma, the sigma that of the bound above
// (measured 30.002 +/- 0.012 s).
TEST(ChamberColumnCli, ASmallLagIsStillMeasured) {
  TempDir dir;
  Spec spec;
  const Result r = FitTwoNoisyColumns(dir, "30", &spec);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(spec.thermal_lag && spec.thermal_lag->sigma);
  EXPECT_FALSE(spec.thermal_lag->undetermined);
  const double lag = spec.thermal_lag->value, sigma = *spec.thermal_lag->sigma;
  std::printf("thermal_lag_s %.4f +/- %.4f s\n", lag, sigma);
  EXPECT_LT(std::abs(lag - 30.0), 2 * sigma);
  EXPECT_GT(sigma, 0.004);
  EXPECT_LT(sigma, 0.05);
}

// The chamber's thermometer logged in both columns of a gyro that lags it
// by 480 s: the ramps' misfit is diagnosed, and the fix named is not the
// plan's source: chamber (refused with both columns) but the log's; the
// fix applied (one chamber column, source: chamber) fits.
TEST(ChamberColumnCli, TheChambersThermometerInBothColumnsNamesAFixThatFits) {
  TempDir dir;
  const std::string chamber_plan = ShortPlan(dir, "c.yaml", "temperature: {source: chamber}");
  const std::string truth = TruthWithLag(dir, "480"), csv = dir.File("chamber.csv"), out = dir.File("s.yaml");
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + chamber_plan + " --out " + csv + " --seed 4803", dir).code,
            0);
  // temp_chamber_C a copy of temp_C, the last column.
  std::istringstream in(testing::ReadText(csv));
  std::string both;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') both += line + "\n";
    else if (line.rfind("time_s", 0) == 0) both += line + ",temp_chamber_C\n";
    else both += line + "," + line.substr(line.rfind(',') + 1) + "\n";
  }
  const std::string both_csv = dir.Write("both.csv", both);
  const std::string sensor_plan = ShortPlan(dir, "s.yaml.plan", "temperature: {source: sensor}");
  const Result r = Gyrocal("fit --plan " + sensor_plan + " --data " + both_csv + " --out " + out + kFixTheta, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("temp_C looks like the chamber's temperature too"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("log the gyro's own temperature sensor in temp_C"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("; set temperature: {source: chamber} in the plan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drop the temp_chamber_C column and set temperature: {source: chamber}"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // The source: chamber key alone is refused with both columns ...
  const Result refused = Gyrocal("fit --plan " + chamber_plan + " --data " + both_csv + " --out " + out, dir);
  EXPECT_EQ(refused.code, 2) << refused.err;
  // ... and with the column dropped it fits the lag.
  const Result fixed = Gyrocal("fit --plan " + chamber_plan + " --data " + csv + " --out " + out + kFixTheta, dir);
  ASSERT_EQ(fixed.code, 0) << fixed.err;
  const Spec spec = ReadSpec(out);
  ASSERT_TRUE(spec.thermal_lag && spec.thermal_lag->sigma);
  EXPECT_LT(std::abs(spec.thermal_lag->value - 480.0), 3 * *spec.thermal_lag->sigma);
}

// The data rows of a simulated CSV, split at commas.
std::vector<std::vector<std::string>> Rows(const std::string& csv) {
  std::istringstream in(testing::ReadText(csv));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("time_s", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

// time_s,station,rate_deg_h,temp_C,temp_chamber_C rewritten as a lab's
// Zeit,Pos,Omega,chamber_T,gyro_T; chamber_T in mV at mv_per_C (1: the
// field as written, in degC).
std::string LabLog(const std::string& sim, double mv_per_C) {
  std::string raw = "Zeit,Pos,Omega,chamber_T,gyro_T\n";
  char mv[32];
  for (const auto& f : Rows(sim)) {
    std::snprintf(mv, sizeof mv, "%.6f", std::stod(f[4]) * mv_per_C);
    raw += f[0] + "," + f[1] + "," + f[2] + "," + (mv_per_C == 1.0 ? f[4] : std::string(mv)) + "," + f[3] + "\n";
  }
  return raw;
}

// A lab's raw log with its own names for the two thermometers (gyro_T the
// gyro's sensor, chamber_T the chamber's, before it): `import --columns`
// maps them to temp_C and temp_chamber_C (the fields copied as written),
// and the fit of the canonical log measures the 30 s lag.
TEST(ChamberColumnCli, ImportMapsTheChambersColumn) {
  TempDir dir;
  const std::string plan =
      ShortPlan(dir, "p.yaml", "temperature: {source: sensor, log_chamber: true, noise_C: 0.01}");
  const std::string truth = TruthWithLag(dir, "30"), sim = dir.File("sim.csv");
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + sim + " --seed 4804", dir).code, 0);
  const std::string log = dir.Write("lab.csv", LabLog(sim, 1.0)), canonical = dir.File("canonical.csv");
  const Result imported = Gyrocal("import --plan " + plan + " --in " + log + " --out " + canonical +
                                      " --columns 'time_s=Zeit,station=Pos,rate_deg_h=Omega,temp_C=gyro_T,"
                                      "temp_chamber_C=chamber_T'",
                                  dir);
  ASSERT_EQ(imported.code, 0) << imported.err;
  const std::string text = testing::ReadText(canonical);
  EXPECT_NE(text.find("\ntime_s,station,rate_deg_h,temp_C,temp_chamber_C\n"), std::string::npos);
  // Both thermometers' fields as the simulation wrote them, in their places.
  const auto a = Rows(sim), b = Rows(canonical);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i][3] == b[i][3] && a[i][4] == b[i][4]) << "row " << i;
  const std::string out = dir.File("s.yaml");
  ASSERT_EQ(Gyrocal("fit --plan " + plan + " --data " + canonical + " --out " + out + kFixTheta, dir).code, 0);
  const Spec imported_spec = ReadSpec(out);
  ASSERT_TRUE(imported_spec.thermal_lag && imported_spec.thermal_lag->sigma);
  EXPECT_LT(std::abs(imported_spec.thermal_lag->value - 30.0), 2 * *imported_spec.thermal_lag->sigma);
}

// The chamber's thermometer as a voltage, 10 mV/degC: --scale
// temp_chamber_C=10:mV/degC gives the chamber's temperature back, row by
// row, to the millivolt's sixth decimal (1e-7 degC), the gyro's temp_C as
// written.
TEST(ChamberColumnCli, ImportScalesTheChambersColumn) {
  TempDir dir;
  const std::string plan =
      ShortPlan(dir, "p.yaml", "temperature: {source: sensor, log_chamber: true, noise_C: 0.01}");
  const std::string sim = dir.File("sim.csv"), canonical = dir.File("canonical.csv");
  ASSERT_EQ(Gyrocal("simulate --spec " + TruthWithLag(dir, "30") + " --plan " + plan + " --out " + sim + " --seed 4804",
                    dir).code, 0);
  const std::string log = dir.Write("lab.csv", LabLog(sim, 10.0));
  const Result imported = Gyrocal("import --plan " + plan + " --in " + log + " --out " + canonical +
                                      " --columns 'time_s=Zeit,station=Pos,rate_deg_h=Omega,temp_C=gyro_T,"
                                      "temp_chamber_C=chamber_T' --scale 'temp_chamber_C=10:mV/degC'",
                                  dir);
  ASSERT_EQ(imported.code, 0) << imported.err;
  const auto a = Rows(sim), b = Rows(canonical);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(std::stod(b[i][4]) - std::stod(a[i][4])));
    ASSERT_EQ(std::stod(b[i][3]), std::stod(a[i][3])) << i;
  }
  EXPECT_LT(worst, 1e-7);
}

// A triad's import never drops a mapped temp_chamber_C unsaid: refused by
// name, naming the log's header line, exit 2, nothing written.
TEST(ChamberColumnCli, ATriadsImportRefusesTheChambersColumn) {
  TempDir dir;
  const std::string log = dir.Write("tri.csv", "t,gx,gy,gz,ch\n0,1,2,3,4\n0.01,1,2,3,4\n"), out = dir.File("o.csv");
  const Result r = Gyrocal("import --plan " + kSource + "/testplans/triad_rate_table.yaml --in " + log + " --out " + out +
                               " --columns 'time_s=t,rate_x_deg_s=gx,rate_y_deg_s=gy,rate_z_deg_s=gz,temp_chamber_C=ch'",
                           dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(log + ":1: --columns maps temp_chamber_C, which a triad's log cannot carry"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace gyrocal
