// An analog FOG's log as a DAQ writes it, end to end through `gyrocal
// import`, `fit` and `report`: a preamble before the header, ';' between
// fields, a decimal comma, time in ms and the output in mV at a nominal
// 10 mV/(deg/s). The gyro's output is 350 ppm above nominal. What must come
// out: eps_K of the IEEE 952 sign, K in mV/(deg/s), and the raw log's
// SHA-256, column map and scale in the spec's provenance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "calib/spec.h"
#include "calib/triad.h"
#include "cli/gyrocal_runner.h"
#include "io/sha256.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"
#include "budget_helpers.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::Result;
using testing::TempDir;

constexpr char kPlan[] =
    "gyrocal_plan: 1\nname: analog fog\nsite: {latitude_deg: 48.1}\nsample_rate_hz: 100\nT_ref_C: 25\n"
    "settle_s: 2\nstations:\n"
    "  - {id: sf+10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 10,   duration_s: 20}\n"
    "  - {id: sf-10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -10,  duration_s: 20}\n"
    "  - {id: sf+50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 50,   duration_s: 20}\n"
    "  - {id: sf-50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -50,  duration_s: 20}\n"
    "  - {id: sf+300, mount: {IRA: up, IRX: east}, table_rate_deg_s: 300,  duration_s: 20}\n"
    "  - {id: sf-300, mount: {IRA: up, IRX: east}, table_rate_deg_s: -300, duration_s: 20}\n"
    "  - {id: drift,  mount: {IRA: up, IRX: east}, duration_s: 120, allan: true}\n";
// The output is 350 ppm above nominal: S = S0 (1 + eps_K) with 1 + eps_K = 1/1.00035.
const double kEpsK_ppm = 1e6 * (1.0 / 1.00035 - 1.0);
constexpr double kMvPerDegS = 10.0;

std::string TruthSpec() {
  char b[256];
  std::snprintf(b, sizeof b,
                "gyrocal_spec: 1\ngyro: {model: FOG, serial: f1}\nT_ref_C: 25\nparameters:\n"
                "  eps_K_ppm: {value: %.9g}\n  bias_deg_h: {value: 0.8}\nnoise:\n  N_deg_rt_h: {value: 0.003}\n",
                kEpsK_ppm);
  return b;
}

// The simulated rate_deg_s CSV rewritten as the DAQ writes it.
std::string DaqLog(const std::string& simulated_csv) {
  std::istringstream in(simulated_csv);
  std::string out = "Messprotokoll Drehratensensor\nGeraet;FOG-1;Seriennr;f1\nAbtastrate;100 Hz\n\n"
                    "Zeit [ms];Kreisel [mV];Temp [degC]\n";
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;  // time_s,station,rate_deg_s,temp_C
      continue;
    }
    double t, rate, temp;
    char station[32];
    if (std::sscanf(line.c_str(), "%lf,%31[^,],%lf,%lf", &t, station, &rate, &temp) != 4) continue;
    char row[96];
    std::snprintf(row, sizeof row, "%ld;%.6f;%.2f\n", std::lround(t * 1e3), rate * kMvPerDegS, temp);
    for (char* c = row; *c; ++c)
      if (*c == '.') *c = ',';
    out += row;
  }
  return out;
}

struct AnalogFog {
  TempDir dir;
  std::string plan, log, canonical, spec;
  Result imported, fitted;
  AnalogFog() {
    plan = dir.Write("plan.yaml", kPlan);
    const std::string truth = dir.Write("truth.yaml", TruthSpec()), sim = dir.File("sim.csv");
    EXPECT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + sim + " --output rate_deg_s --seed 6",
                      dir).code, 0);
    log = dir.Write("daq.csv", DaqLog(testing::ReadText(sim)));
    canonical = dir.File("canonical.csv");
    imported = Gyrocal("import --plan " + plan + " --in " + log + " --out " + canonical +
                           " --columns 'time_ms=Zeit [ms],rate_deg_s=Kreisel [mV],temp_C=Temp [degC]'"
                           " --scale 'rate=10:mV/(deg/s)' --decimal ,",
                       dir);
    spec = dir.File("fit.yaml");
    fitted = Gyrocal("fit --plan " + plan + " --data " + canonical + " --out " + spec, dir);
  }
};

TEST(AnalogImport, AMillivoltLogWithADecimalCommaGivesKInMillivolts) {
  AnalogFog fog;
  ASSERT_EQ(fog.imported.code, 0) << fog.imported.err;
  ASSERT_EQ(fog.fitted.code, 0) << fog.fitted.err;
  const Spec s = ReadSpec(fog.spec);
  // eps_K keeps IEEE 952's sign: the output above nominal is a negative eps_K.
  const Estimate& eps = s.Param("eps_K_ppm");
  ASSERT_TRUE(eps.sigma);
  EXPECT_NEAR(eps.value, kEpsK_ppm, 3 * *eps.sigma);
  // K in the instrument's unit: 10 mV/(deg/s) times 1.00035, about IRA (the
  // plan has IA along IRA: no cos loss).
  ASSERT_TRUE(s.ieee952 && s.ieee952->scale_factor_instrument);
  const Ieee952Figure& k = *s.ieee952->scale_factor_instrument;
  EXPECT_EQ(k.unit, "mV/(deg/s)");
  ASSERT_TRUE(k.sigma);
  EXPECT_NEAR(k.value, kMvPerDegS * 1.00035, 3 * *k.sigma);
  // Its sigma is the nominal times eps_K's type A one (K = 1/(1 + eps_K)):
  // K about IRA is what the table measures, while eps_K (about IA) also
  // carries the share of the misalignment the plan cannot see.
  const double eps_type_a = testing::TypeASigma(s, "eps_K_ppm");
  EXPECT_NEAR(*k.sigma, kMvPerDegS * 1e-6 * eps_type_a, 0.05 * *k.sigma);
  EXPECT_GT(*eps.sigma, 10 * eps_type_a);
  // The raw log, its column map and the scale are in the provenance.
  ASSERT_TRUE(s.provenance);
  ASSERT_EQ(s.provenance->data.size(), 1u);
  const auto& imported = s.provenance->data[0].imported;
  ASSERT_TRUE(imported);
  ASSERT_EQ(imported->raw.size(), 1u);
  EXPECT_EQ(imported->raw[0].sha256, Sha256OfFile(fog.log));
  EXPECT_EQ(imported->columns, "time_ms=Zeit [ms],rate_deg_s=Kreisel [mV],temp_C=Temp [degC]");
  ASSERT_TRUE(imported->output_scale);
  EXPECT_EQ(*imported->output_scale, 10.0);
  EXPECT_EQ(imported->output_scale_unit, "mV/(deg/s)");
  EXPECT_EQ(imported->syntax, "delimiter ';', decimal ',', header on line 5");
  // And the spec with them meets its schema.
  if (std::system("/usr/bin/python3 -c 'import jsonschema' 2>/dev/null") != 0) return;
  const std::string json = fog.dir.File("fit.json");
  ASSERT_EQ(Gyrocal("fit --plan " + fog.plan + " --data " + fog.canonical + " --format json --out " + json, fog.dir).code,
            0);
  const std::string source = GYROCAL_SOURCE_DIR;
  EXPECT_EQ(std::system(("/usr/bin/python3 " + source + "/tests/validate_schema.py " + source +
                         "/schemas/gyrocal_spec_v1.schema.json " + json + " > " + fog.dir.File("v.txt") + " 2>&1")
                            .c_str()),
            0)
      << testing::ReadText(fog.dir.File("v.txt"));
}

TEST(AnalogImport, TheSheetSaysWhichWayEpsKGoesAndGivesKInMillivolts) {
  AnalogFog fog;
  ASSERT_EQ(fog.fitted.code, 0) << fog.fitted.err;
  const std::string sheet = fog.dir.File("sheet.html");
  ASSERT_EQ(Gyrocal("report --spec " + fog.spec + " --out " + sheet, fog.dir).code, 0);
  const std::string html = testing::ReadText(sheet);
  EXPECT_NE(html.find("above nominal); K = 10.0035"), std::string::npos);
  EXPECT_NE(html.find(" mV/(deg/s) about IRA</small>"), std::string::npos);
  EXPECT_NE(html.find("scale factor K, mV/(deg/s)"), std::string::npos);
  EXPECT_NE(html.find("output scaled by the nominal 10 mV/(deg/s)"), std::string::npos);
  EXPECT_NE(html.find(Sha256OfFile(fog.log)), std::string::npos);
}

// The scale, a decimal comma and a preamble, each wrong: a clear error,
// exit 2, nothing written.
// A log in rad/s mapped as deg/s matched no station, and the message gave
// the plateaus without a word of the unit (each exactly pi/180 of a plan's
// rate): it now names the slip.
TEST(AnalogImport, RadiansPerSecondMappedAsDegreesPerSecondAreNamed) {
  TempDir dir;
  const std::string plan = dir.Write("plan.yaml", kPlan), truth = dir.Write("truth.yaml", TruthSpec());
  const std::string sim = dir.File("sim.csv");
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + sim + " --output rate_rad_s --seed 6", dir)
                .code,
            0);
  std::istringstream in(testing::ReadText(sim));
  std::string log = "t;gyro\n", line;
  while (std::getline(in, line)) {
    double t, rate, temp;
    char station[32];
    if (std::sscanf(line.c_str(), "%lf,%31[^,],%lf,%lf", &t, station, &rate, &temp) != 4) continue;
    log += std::to_string(t) + ";" + std::to_string(rate) + "\n";
  }
  const std::string raw = dir.Write("raw.log", log);
  const Result r = Gyrocal("import --plan " + plan + " --in " + raw + " --delimiter ';' --columns time_s=t,rate_deg_s=gyro"
                           " --out " + dir.File("c.csv"),
                           dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no plateau matches station"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("moving plateaus are 0.0174533 times a plan's rate: deg/s and rad/s mixed up"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c.csv")));
}

TEST(AnalogImport, BadScalesAndSyntaxAreRefusedByName) {
  TempDir dir;
  const std::string plan = dir.Write("plan.yaml", kPlan);
  const std::string log = dir.Write("daq.csv", "Zeit [ms];Kreisel [mV]\n0;100,1\n10;100,2\n");
  const std::string out = dir.File("out.csv");
  const std::string base = "import --plan " + plan + " --in " + log + " --out " + out +
                           " --columns 'time_ms=Zeit [ms],rate_deg_s=Kreisel [mV]' ";
  const struct {
    std::string args, says;
  } cases[] = {
      {"--scale 'rate=10:mV/(deg/min)' --decimal ,", "the unit 'mV/(deg/min)' is not SOURCE/(deg/s), (deg/h) or (rad/s)"},
      {"--scale 'rate=0:mV/(deg/s)' --decimal ,", "the scale factor is not a finite, non-zero number"},
      {"--scale 'rate=10' --decimal ,", "not KEY=K:UNIT[:ZERO]"},
      {"--scale 'temp=10:mV/degC' --decimal ,", "no temp_C column is mapped in --columns"},
      {"--scale 'time_ms=10:mV/(deg/s)' --decimal ,", "time_ms is neither a rate nor a temperature (temp_C, temp_chamber_C): only those take a scale"},
      {"--scale 'rate=10:mV/(deg/s)' --decimal ';'", "--decimal: ';' is not '.' or ','"},
      {"--scale 'rate=10:mV/(deg/s)' --decimal , --delimiter ,",
       "the decimal mark ',' is also the field delimiter: give --delimiter"},
      {"--scale 'rate=10:mV/(deg/s)'", "column 'Kreisel [mV]': '100,1' is not a finite number"},
  };
  for (const auto& c : cases) {
    const Result r = Gyrocal(base + c.args, dir);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

// A MEMS triad's analog log: three gyros at a nominal 5 mV/(deg/s) about a
// 2500 mV zero, ';' between fields, a decimal comma, time in ms and a
// preamble. One --scale for the three rates; the canonical rates are the
// simulated ones (to the log's 5 decimals of mV), the fit finds the
// nominal's eps_K of 0, and the raw log, its map and the scale are in the
// triad spec's provenance.
TEST(AnalogImport, ATriadsMillivoltLogIsScaledForItsThreeGyros) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const std::string plan = source + "/testplans/triad_rate_table.yaml";
  const std::string sim = dir.File("sim.csv");
  ASSERT_EQ(Gyrocal("simulate --spec " + source + "/data/specs/mems_gyro_nominal.yaml --plan " + plan + " --out " + sim +
                        " --output rate_deg_s --seed 3",
                    dir).code, 0);
  std::istringstream in(testing::ReadText(sim));
  std::string log = "IMU-Protokoll\nGeraet;MEMS-3\n\nZeit [ms];Gx [mV];Gy [mV];Gz [mV];Temp [degC]\n", line;
  std::vector<double> first_rates;
  for (bool header = true; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || (header && !(header = false))) continue;
    double t, x, y, z, temp;
    char station[32];
    if (std::sscanf(line.c_str(), "%lf,%31[^,],%lf,%lf,%lf,%lf", &t, station, &x, &y, &z, &temp) != 6) continue;
    if (first_rates.empty()) first_rates = {x, y, z};
    char row[128];
    std::snprintf(row, sizeof row, "%ld;%.5f;%.5f;%.5f;%.2f\n", std::lround(t * 1e3), 2500 + 5 * x, 2500 + 5 * y,
                  2500 + 5 * z, temp);
    for (char* c = row; *c; ++c)
      if (*c == '.') *c = ',';
    log += row;
  }
  const std::string raw = dir.Write("daq.csv", log), canonical = dir.File("canonical.csv");
  const Result imported = Gyrocal("import --plan " + plan + " --in " + raw + " --out " + canonical +
                                      " --columns 'time_ms=Zeit [ms],rate_x_deg_s=Gx [mV],rate_y_deg_s=Gy [mV],"
                                      "rate_z_deg_s=Gz [mV],temp_C=Temp [degC]' --scale 'rate=5:mV/(deg/s):2500' --decimal ,",
                                  dir);
  ASSERT_EQ(imported.code, 0) << imported.err;
  // The first rows (settling) are not a station's; the simulated rates come
  // back from millivolts in every station.
  const std::string spec = dir.File("fit.yaml");
  const Result fitted = Gyrocal("fit --plan " + plan + " --data " + canonical + " --out " + spec, dir);
  ASSERT_EQ(fitted.code, 0) << fitted.err;
  const TriadSpec t = ReadTriadSpec(spec);
  for (const Spec& axis : t.axes) {
    const Estimate& eps = axis.Param("eps_K_ppm");
    ASSERT_TRUE(eps.sigma);
    EXPECT_LT(std::abs(eps.value), 3 * *eps.sigma + 1.0);  // the nominal's 0, to the mV rounding's 1 ppm
    ASSERT_TRUE(axis.ieee952 && axis.ieee952->scale_factor_instrument);
    const Ieee952Figure& k = *axis.ieee952->scale_factor_instrument;
    EXPECT_EQ(k.unit, "mV/(deg/s)");
    ASSERT_TRUE(k.sigma);
    EXPECT_NEAR(k.value, 5.0, 3 * *k.sigma + 5e-6);
    ASSERT_TRUE(axis.provenance && !axis.provenance->data.empty() && axis.provenance->data[0].imported);
    const ImportRecord& r = *axis.provenance->data[0].imported;
    EXPECT_EQ(r.raw[0].sha256, Sha256OfFile(raw));
    ASSERT_TRUE(r.output_scale);
    EXPECT_EQ(*r.output_scale, 5.0);
    EXPECT_EQ(r.output_zero, 2500.0);
    EXPECT_EQ(r.syntax, "delimiter ';', decimal ',', header on line 4");
  }
  // Without --decimal the comma is named.
  const Result comma = Gyrocal("import --plan " + plan + " --in " + raw + " --out " + dir.File("x.csv") +
                                   " --columns 'time_ms=Zeit [ms],rate_x_deg_s=Gx [mV],rate_y_deg_s=Gy [mV],"
                                   "rate_z_deg_s=Gz [mV]' --scale 'rate=5:mV/(deg/s):2500'",
                               dir);
  EXPECT_EQ(comma.code, 2);
  EXPECT_NE(comma.err.find("(a decimal comma? give --decimal ,)"), std::string::npos) << comma.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.csv")));
}

}  // namespace
}  // namespace gyrocal
