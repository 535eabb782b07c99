// The gyrocal program: exit codes, "gyrocal: FILE:LINE: what" messages, and
// no output written (or existing output touched) on failure.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>

#include "calib/rng.h"
#include "calib/params.h"
#include "calib/spec.h"
#include "test_helpers.h"
#include "cli/gyrocal_runner.h"
#include "io/spec_io.h"
#include "io/number.h"
#include "io/plan_io.h"

namespace gyrocal {
namespace {

using testing::TempDir;
using testing::Gyrocal;
using testing::Result;
const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kCampaignPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kCampaignData = kSource + "/data/campaign/table1_campaign.csv";

// Runs the simulator over plan into dir/out (extra: more options); true
// when it succeeded.
bool Simulate(const TempDir& dir, const std::string& plan, const std::string& out, const std::string& extra = "") {
  const Result r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File(out) + extra, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0;
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> f;
  std::istringstream fields(line);
  for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
  return f;
}

// The fields of each data row of a gyrocal CSV (comments and header left
// out).
std::vector<std::vector<std::string>> DataRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("time_s", 0) == 0) continue;
    rows.push_back(SplitFields(line));
  }
  return rows;
}

// The text with each data row replaced by row(fields); comments and the
// header kept (header given to header() when set).
std::string MapDataRows(const std::string& text, const std::function<std::string(std::vector<std::string>)>& row,
                        const std::function<std::string(const std::string&)>& header = nullptr) {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
    } else if (line.rfind("time_s", 0) == 0) {
      out += (header ? header(line) : line) + "\n";
    } else {
      out += row(SplitFields(line)) + "\n";
    }
  }
  return out;
}

std::string JoinFields(const std::vector<std::string>& f) {
  std::string s;
  for (size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
  return s;
}

TEST(Cli, HelpAndUsage) {
  TempDir dir;
  EXPECT_EQ(Gyrocal("--help", dir).code, 0);
  const Result h = Gyrocal("simulate --help", dir);
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--seed"), std::string::npos);
  EXPECT_EQ(Gyrocal("compensate --help", dir).code, 0);
  const Result plan_help = Gyrocal("plan --help", dir);
  EXPECT_EQ(plan_help.code, 0);
  EXPECT_NE(plan_help.out.find("subcommands:\n  check"), std::string::npos) << plan_help.out;
  EXPECT_NE(Gyrocal("import --help", dir).out.find("--columns"), std::string::npos);
  EXPECT_EQ(Gyrocal("", dir).code, 2);
  const Result bad = Gyrocal("frobnicate", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("unknown command 'frobnicate'"), std::string::npos);
  const Result missing = Gyrocal("simulate --spec " + kSpec, dir);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("is required but missing"), std::string::npos) << missing.err;
}

// compensate --plan compares with the rate about IA (the spec's
// misalignment), which is what compensation recovers: on noise-free data
// every station agrees to 1e-3 deg/h, also at +/-300 deg/s, where the cos
// loss of 5 mrad is 13 deg/h about IRA, and on the IRX-up stations, where
// IRA sees none of the table rate and IA about 1.5 deg/s of it.
TEST(Cli, CompensateSummaryIsAboutTheInputAxis) {
  TempDir dir;
  Result r = Gyrocal("simulate --spec " + kSpec + " --plan " + kCampaignPlan + " --out " + dir.File("raw.csv") +
                         " --no-noise",
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("compensate --spec " + kSpec + " --data " + dir.File("raw.csv") + " --out " + dir.File("c.csv") +
                  " --plan " + kCampaignPlan,
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_NE(line.find("IA_ref_deg_h"), std::string::npos) << line;
  int stations = 0;
  bool irx_up = false;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string id;
    double samples, raw, comp, ref, diff;
    ASSERT_TRUE(bool(f >> id >> samples >> raw >> comp >> ref >> diff)) << line;
    EXPECT_NEAR(diff, 0.0, 1e-3) << line;
    irx_up = irx_up || (id.rfind("irx-up", 0) == 0 && std::abs(ref) > 3600);
    ++stations;
  }
  EXPECT_EQ(stations, static_cast<int>(ReadPlan(kCampaignPlan).stations.size()));
  EXPECT_TRUE(irx_up);
  // Without a station column the plan's timeline names the stations, as fit
  // reads them: the same summary.
  std::ofstream(dir.File("bare.csv")) << MapDataRows(
      testing::ReadText(dir.File("raw.csv")),
      [](std::vector<std::string> f) {
        f.erase(f.begin() + 1);
        return JoinFields(f);
      },
      [](const std::string&) { return "time_s,rate_deg_h,temp_C"; });
  const Result bare = Gyrocal("compensate --spec " + kSpec + " --data " + dir.File("bare.csv") + " --out " +
                                  dir.File("c2.csv") + " --plan " + kCampaignPlan,
                              dir);
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_EQ(bare.out, r.out);
}

TEST(Cli, SimulateThenCompensateOnShippedFiles) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  Result r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File("raw.csv") + " --seed 3", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("compensate --spec " + kSpec + " --data " + dir.File("raw.csv") + " --out " + dir.File("c.csv") +
                  " --plan " + plan,
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // The summary names each station with its reference rate.
  EXPECT_NE(r.out.find("sf+400"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("IA_ref_deg_h"), std::string::npos);
  for (const char* kind : {"rate_deg_s", "rate_rad_s", "dtheta_deg"}) {
    r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File("k.csv") + " --output " + kind,
                dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(testing::ReadText(dir.File("k.csv")).find(kind), std::string::npos);
  }
  // Pulses need the plan's pulse size.
  r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File("p.csv") + " --output pulses", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("S0_arcsec_per_pulse"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("p.csv")));
}

TEST(Cli, BadInputNamesFileAndLineExitsTwoAndWritesNothing) {
  TempDir dir;
  const std::string out = dir.Write("out.csv", "keep me\n");
  const std::string data = dir.Write("bad.csv", "time_s,rate_deg_h\n0,1\n0.1,x1\n");
  Result r = Gyrocal("compensate --spec " + kSpec + " --data " + data + " --out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + data + ":3: column 'rate_deg_h': 'x1' is not a number\n");
  EXPECT_EQ(testing::ReadText(out), "keep me\n");

  const std::string plan = dir.Write("plan.yaml",
                                     "gyrocal_plan: 1\nsite: {latitude_deg: 0}\nsample_rate_hz: 10\nstations:\n"
                                     "  - {id: a, mount: {IRA: up, IRX: up}, duration_s: 10}\n");
  r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + plan + ":5: station 'a' mount: mount directions of IRA and IRX are not perpendicular\n");
  EXPECT_EQ(testing::ReadText(out), "keep me\n");

  r = Gyrocal("simulate --spec " + dir.File("nope.yaml") + " --plan " + plan + " --out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("gyrocal: " + dir.File("nope.yaml") + ": cannot open file", 0), 0u) << r.err;

  r = Gyrocal("simulate --spec " + kSpec + " --plan " + kSource + "/testplans/misalignment.yaml --out " +
                  dir.File("no/such/dir/x.csv"),
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot create output"), std::string::npos) << r.err;

  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 3);  // out.csv, bad.csv, plan.yaml: no temporaries
}

TEST(Cli, CompensatePulsesWithPlanPulseSize) {
  TempDir dir;
  const std::string plan = dir.Write("p.yaml",
                                     "gyrocal_plan: 1\nsite: {latitude_deg: 10}\nsample_rate_hz: 100\n"
                                     "S0_arcsec_per_pulse: 0.25\nstations:\n"
                                     "  - {id: a, mount: {IRA: up, IRX: east}, table_rate_deg_s: 2, duration_s: 5, settle_s: 1}\n");
  Result r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File("p.csv") +
                         " --output pulses --no-noise",
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("compensate --spec " + kSpec + " --data " + dir.File("p.csv") + " --out " + dir.File("c.csv"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pulse size"), std::string::npos) << r.err;
  r = Gyrocal("compensate --spec " + kSpec + " --data " + dir.File("p.csv") + " --out " + dir.File("c.csv") +
                  " --plan " + plan,
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // The station mean of the compensated output is the true input: with IRA
  // up and the table turning at w = 2 deg/s, alpha = w t,
  //   omega_RA = [Wn sin(alpha), Wn cos(alpha), Wu + w]   (Wn, Wu: Earth north, up)
  //   I = sin(ty) omega_x - sin(tx) cos(ty) omega_y + cos(tx) cos(ty) omega_z,
  // to within the one pulse that quantization can hold back: 0.25 arcsec over 5 s.
  const double tx = 5e-3, ty = -5e-3, lat = 10 * M_PI / 180, W = 15.04106687606545;
  double input_deg_h = 0;
  for (int k = 0; k < 500; ++k) {
    const double alpha = 2.0 * M_PI / 180 * k * 0.01;
    input_deg_h += std::sin(ty) * W * std::cos(lat) * std::sin(alpha) -
                   std::sin(tx) * std::cos(ty) * W * std::cos(lat) * std::cos(alpha) +
                   std::cos(tx) * std::cos(ty) * (W * std::sin(lat) + 7200.0);
  }
  input_deg_h /= 500;
  std::istringstream lines(r.out);
  std::string header, id;
  long long n;
  double raw, comp;
  std::getline(lines, header);
  lines >> id >> n >> raw >> comp;
  EXPECT_EQ(id, "a");
  EXPECT_NEAR(comp, input_deg_h, 0.25 / 5.0 * 1.002 + 1e-6);
}


TEST(CliFit, SampleCampaignGivesASpecWithinSigmaOfTableI) {
  TempDir dir;
  const Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("eps_K_ppm"), std::string::npos) << r.out;
  const Spec s = ReadSpec(dir.File("s.yaml"));  // what fit writes, fit reads
  // The sample campaign was simulated from Table I: every estimate within 4
  // sigma of it. Table I has none of the optional terms, and this seed's data
  // show none: each is held at 0, its test's value within 4 sigma of 0 and
  // its 95% bound |value| + 1.96 sigma.
  const Spec truth = ReadSpec(kSpec);
  for (int k = 0; k < static_cast<int>(kParams.size()); ++k) {
    const Estimate& e = s.parameters[k];
    if (k >= kFirstGParam) {  // a tactical gyro's model has no g-terms: none is written
      EXPECT_TRUE(TermAbsent(k, e)) << kParams[k].key;
      continue;
    }
    if (IsCoreParam(k)) {
      ASSERT_TRUE(e.sigma) << kParams[k].key;
      EXPECT_NEAR(e.value, truth.parameters[k].value, 4 * *e.sigma) << kParams[k].key;
      continue;
    }
    ASSERT_TRUE(e.not_significant) << kParams[k].key;
    EXPECT_EQ(e.value, 0.0) << kParams[k].key;
    EXPECT_NEAR(e.tested_value, 0.0, 4 * e.tested_sigma) << kParams[k].key;
    EXPECT_NEAR(e.bound_95, std::abs(e.tested_value) + 1.96 * e.tested_sigma, 1e-3 * e.tested_sigma);
  }
  EXPECT_NE(r.out.find("not shown by the data"), std::string::npos) << r.out;
  ASSERT_TRUE(s.provenance && s.covariance && s.ieee952 && s.fit);
  EXPECT_EQ(s.provenance->data[0].sha256.size(), 64u);
  EXPECT_EQ(s.covariance->parameters.size(), size_t{kNumCoreParams});
  EXPECT_EQ(s.covariance->matrix.rows(), Eigen::Index{kNumCoreParams});
  EXPECT_TRUE(s.ieee952->scale_factor.sigma.has_value());
  EXPECT_EQ(s.fit->per_run.size(), 1u);
  // JSON output of the same tree.
  const Result j = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --format json --out " +
                               dir.File("s.json"),
                           dir);
  ASSERT_EQ(j.code, 0) << j.err;
  const auto tree = nlohmann::json::parse(testing::ReadText(dir.File("s.json")));
  EXPECT_EQ(tree["parameters"]["bias_deg_h"]["value"].get<double>(), s.Param("bias_deg_h").value);
}

TEST(CliFit, UndeterminedParametersAreNamedAndGetNoNumber) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  Result r = Gyrocal("simulate --spec " + kSpec + " --plan " + plan + " --out " + dir.File("d.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("undetermined (no value): theta_x_mrad, theta_y_mrad"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("theta_x_mrad   "), std::string::npos) << r.out;  // no table row for it
  const std::string text = testing::ReadText(dir.File("s.yaml"));
  const size_t at = text.find("theta_x_mrad:");
  EXPECT_EQ(text.substr(at, text.find("theta_y_mrad") - at), "theta_x_mrad:\n    undetermined: true\n  ");
  EXPECT_TRUE(ReadSpec(dir.File("s.yaml")).Param("theta_x_mrad").undetermined);
}

// --fix and --free on the command line and as plan keys: a fixed term is
// written with its value and `fixed: true`, a freed one is estimated though
// the data do not show it, an unknown name is exit 2 naming it.
TEST(CliFit, FixAndFreeFromTheCommandLineAndThePlan) {
  TempDir dir;
  const std::string out = dir.File("s.yaml");
  Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + out +
                         " --fix eps_K_nl2_ppm=7.5 --fix bias_T2_deg_h_per_C2 --free eps_K_asym_ppm",
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  Spec s = ReadSpec(out);
  EXPECT_TRUE(s.Param("eps_K_nl2_ppm").fixed);
  EXPECT_EQ(s.Param("eps_K_nl2_ppm").value, 7.5);
  EXPECT_FALSE(s.Param("eps_K_nl2_ppm").sigma);
  EXPECT_TRUE(s.Param("bias_T2_deg_h_per_C2").fixed);
  EXPECT_EQ(s.Param("bias_T2_deg_h_per_C2").value, 0.0);
  EXPECT_TRUE(s.Param("eps_K_asym_ppm").sigma);  // Table I has none; estimated all the same
  EXPECT_FALSE(s.Param("eps_K_asym_ppm").not_significant);
  EXPECT_TRUE(s.Param("eps_K_nl3_ppm").not_significant);
  const size_t row = r.out.find("eps_K_nl2_ppm ");
  ASSERT_NE(row, std::string::npos) << r.out;
  const std::string line = r.out.substr(row, r.out.find('\n', row) - row);
  EXPECT_NE(line.find(" 7.5 "), std::string::npos) << line;
  EXPECT_NE(line.find(" fixed "), std::string::npos) << line;

  // The same as plan keys; the command line overrides the plan's choice.
  const std::string plan = dir.Write("p.yaml", "fit: {fix: [eps_K_asym_ppm=3], free: [eps_K_nl3_ppm]}\n" +
                                                   testing::ReadText(kCampaignPlan));
  r = Gyrocal("fit --plan " + plan + " --data " + kCampaignData + " --out " + out + " --free eps_K_asym_ppm", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  s = ReadSpec(out);
  EXPECT_TRUE(s.Param("eps_K_asym_ppm").sigma);
  EXPECT_TRUE(s.Param("eps_K_nl3_ppm").sigma);

  r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + out + " --fix eps_K_nl4_ppm", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--fix: 'eps_K_nl4_ppm' is not a model parameter"), std::string::npos) << r.err;
  const std::string bad_plan = dir.Write("b.yaml", "fit: {free: [bias_T3]}\n" + testing::ReadText(kCampaignPlan));
  r = Gyrocal("fit --plan " + bad_plan + " --data " + kCampaignData + " --out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad_plan + ":1: 'fit.free': 'bias_T3' is not a model parameter"), std::string::npos) << r.err;
  r = Gyrocal("plan check --plan " + kCampaignPlan + " --spec " + kSpec + " --free nl2", dir);
  EXPECT_EQ(r.code, 2);
}

// The nominal is --nominal to fit and was only --spec to plan check and
// plan design: either name gives the same table, both or neither refused.
TEST(CliPlanCheck, TheNominalIsNamedAsFitNamesIt) {
  TempDir dir;
  const std::string plan = " --plan " + kCampaignPlan;
  const Result spec = Gyrocal("plan check" + plan + " --spec " + kSpec, dir);
  const Result nominal = Gyrocal("plan check" + plan + " --nominal " + kSpec, dir);
  ASSERT_EQ(spec.code, 0) << spec.err;
  EXPECT_EQ(nominal.code, 0) << nominal.err;
  EXPECT_EQ(nominal.out, spec.out);
  Result r = Gyrocal("plan check" + plan + " --nominal " + kSpec + " --spec " + kSpec, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--spec and --nominal name the same file: give one"), std::string::npos) << r.err;
  r = Gyrocal("plan check" + plan, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'--spec' (or '--nominal') is required"), std::string::npos) << r.err;
}

// plan check: `sigma` for the model without the optional terms, and
// `sigma_all_terms` with every term the plan determines.
TEST(CliPlanCheck, TheCostOfEachOptionalTerm) {
  TempDir dir;
  Result r = Gyrocal("plan check --plan " + kSource + "/testplans/thermal_rates.yaml --spec " + kSpec + " --format json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out)["parameters"];
  const double core = j["eps_K_ppm"]["sigma"].get<double>(), all = j["eps_K_ppm"]["sigma_all_terms"].get<double>();
  EXPECT_GT(all, 6 * core);
  EXPECT_TRUE(j["eps_K_nl2_ppm"]["sigma"].is_null());
  EXPECT_GT(j["eps_K_nl2_ppm"]["sigma_all_terms"].get<double>(), 0);
  // Freeing P2 puts it in the model: eps_K's sigma grows, and P2 gets one.
  r = Gyrocal("plan check --plan " + kSource + "/testplans/thermal_rates.yaml --spec " + kSpec +
                  " --format json --free eps_K_nl2_ppm --fix bias_Tdot_deg_h_per_C_min",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out)["parameters"];
  EXPECT_GT(j["eps_K_ppm"]["sigma"].get<double>(), 1.5 * core);
  EXPECT_GT(j["eps_K_nl2_ppm"]["sigma"].get<double>(), 0);
  EXPECT_TRUE(j["bias_Tdot_deg_h_per_C_min"]["fixed"].get<bool>());
  r = Gyrocal("plan check --plan " + kSource + "/testplans/thermal_rates.yaml --spec " + kSpec, dir);
  EXPECT_NE(r.out.find("1-sigma all terms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(optional)"), std::string::npos) << r.out;
}

TEST(CliFit, BadInputExitsTwoSolverFailureExitsOneNothingWritten) {
  TempDir dir;
  const std::string out = dir.Write("s.yaml", "previous spec\n");
  const std::string bad = dir.Write("bad.csv", "time_s,station,rate_deg_h\n0,sf+1,1\n0.05,nowhere,1\n");
  Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + bad + " --out " + out, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + bad + ":3: station 'nowhere' is not in the plan " + kCampaignPlan + "\n");
  r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + out + " --max-iterations 1", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + out + " --loss l1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(testing::ReadText(out), "previous spec\n");
}

// deg/s numbers under a rate_deg_h header: the solver struggles, and its
// glog lines ("Logging before InitGoogleLogging", "near rank deficient")
// never reach the user.
TEST(CliFit, NoSolverLogLinesReachTheUser) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  ASSERT_TRUE(Simulate(dir, plan, "s.csv", " --output rate_deg_s"));
  std::ofstream(dir.File("mislabelled.csv"))
      << MapDataRows(testing::ReadText(dir.File("s.csv")), JoinFields, [](const std::string&) {
           return "time_s,station,rate_deg_h,temp_C";  // deg/s numbers under a deg/h header
         });
  const Result r = Gyrocal("fit --plan " + plan + " --data " + dir.File("mislabelled.csv") + " --out " +
                               dir.File("f.yaml"),
                           dir);
  EXPECT_EQ(r.err.find("InitGoogleLogging"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("rank deficient"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("rank deficient"), std::string::npos) << r.out;
}

// A rate-table run with its output mislabelled or negated: refused with exit
// 2, a hint naming the mistake ("unit" or "sign"), and no spec written.
TEST(CliFit, WrongUnitOrSignIsRefusedWithAHint) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  ASSERT_TRUE(Simulate(dir, plan, "s.csv"));
  const std::string text = testing::ReadText(dir.File("s.csv"));
  auto fit = [&](const std::string& data) {
    std::ofstream(dir.File("d.csv")) << data;
    return Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("f.yaml"), dir);
  };
  // deg/h numbers under rate_deg_s: 3600x too large.
  const Result unit =
      fit(MapDataRows(text, JoinFields, [](const std::string&) { return "time_s,station,rate_deg_s,temp_C"; }));
  EXPECT_EQ(unit.code, 2) << unit.err;
  EXPECT_NE(unit.err.find("3600x larger"), std::string::npos) << unit.err;
  EXPECT_NE(unit.err.find("(unit)"), std::string::npos) << unit.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("f.yaml")));
  // time_s,station,rate_deg_h,temp_C: the output negated, and divided by
  // 3600 under rate_deg_h (deg/s data mislabelled).
  auto with_output = [&](double factor) {
    return MapDataRows(text, [factor](std::vector<std::string> f) {
      f[2] = FormatDouble(factor * std::stod(f[2]));
      return JoinFields(f);
    });
  };
  const std::string negated = with_output(-1.0), scaled = with_output(1.0 / 3600.0);
  const Result small = fit(scaled);
  EXPECT_EQ(small.code, 2) << small.err;
  EXPECT_NE(small.err.find("3600x smaller"), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("a rate_deg_h column holding deg/s? (unit)"), std::string::npos) << small.err;
  const Result sign = fit(negated);
  EXPECT_EQ(sign.code, 2) << sign.err;
  EXPECT_NE(sign.err.find("opposite sign"), std::string::npos) << sign.err;
  EXPECT_NE(sign.err.find("(sign)"), std::string::npos) << sign.err;
  EXPECT_NE(sign.err.find("station "), std::string::npos) << sign.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("f.yaml")));
  // The same data as it is fits.
  EXPECT_EQ(fit(text).code, 0);
}

// A thermal plan's data without temp_C: the fit says that the setpoints
// stood in, on stderr and in the spec. Never silent.
TEST(CliFit, MissingTemperatureIsNoted) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/thermal_soak.yaml";
  ASSERT_TRUE(Simulate(dir, plan, "s.csv"));
  // time_s,station,rate_deg_h,temp_C: the last column dropped.
  std::ofstream(dir.File("d.csv")) << MapDataRows(
      testing::ReadText(dir.File("s.csv")),
      [](std::vector<std::string> f) {
        f.pop_back();
        return JoinFields(f);
      },
      [](const std::string&) { return "time_s,station,rate_deg_h"; });
  const Result r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("f.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: the data has no temp_C column"), std::string::npos) << r.err;
  const Spec s = ReadSpec(dir.File("f.yaml"));
  ASSERT_TRUE(s.fit.has_value());
  // The plan holds IA up only: besides the temperature, the notes say it
  // cannot check the rate sign convention.
  // And the misalignment the plan cannot see, held at 0, is in the sigmas.
  ASSERT_EQ(s.fit->notes.size(), 3u);
  EXPECT_NE(s.fit->notes[0].find("setpoints"), std::string::npos);
  EXPECT_EQ(s.fit->notes[1].rfind("held terms in the sigmas (type B): theta_x_mrad held at 0 mrad", 0), 0u)
      << s.fit->notes[1];
  EXPECT_NE(s.fit->notes[2].find("does not check the rate sign convention"), std::string::npos);
  // With its temp_C the same run carries no such note.
  const Result with = Gyrocal("fit --plan " + plan + " --data " + dir.File("s.csv") + " --out " + dir.File("g.yaml"), dir);
  ASSERT_EQ(with.code, 0) << with.err;
  EXPECT_EQ(with.err.find("temp_C"), std::string::npos) << with.err;
  EXPECT_EQ(with.err.find("warning"), std::string::npos) << with.err;
}

// A controller's log, semicolons and milliseconds, its table counting the
// other way, a pre-roll and a ramp: imported with --columns, then fitted.
TEST(CliImport, ControllerLogToASpec) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  ASSERT_TRUE(Simulate(dir, plan, "s.csv", " --output rate_deg_s --no-noise"));
  // time_s,station,rate_deg_s,temp_C -> the controller's form, after 30 s at rest.
  const Plan p = ReadPlan(plan);
  std::string log = "Zeit [ms];Drehrate Tisch [deg/s];Kreisel [deg/s]\n";
  for (int i = 0; i < 3000; ++i) log += FormatDouble(1e5 + 10.0 * i) + ";0;0.0000111\n";
  for (const auto& f : DataRows(testing::ReadText(dir.File("s.csv")))) {
    const double table = p.stations[p.FindStation(f[1])].table_rate_deg_s;
    log += FormatDouble(1e5 + 3e4 + 1e3 * std::stod(f[0])) + ";" + FormatDouble(-table) + ";" + f[2] + "\n";
  }
  std::ofstream(dir.File("controller.txt")) << log;
  const Result r = Gyrocal("import --plan " + plan + " --in " + dir.File("controller.txt") + " --out " +
                               dir.File("d.csv") + " --report " + dir.File("import.md") + " --plot " +
                               dir.File("import.svg") +
                               " --columns 'time_ms=Zeit [ms],table_rate_deg_s=-Drehrate Tisch [deg/s],"
                               "rate_deg_s=Kreisel [deg/s]'",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("sf+400"), std::string::npos) << r.out;
  EXPECT_NE(testing::ReadText(dir.File("import.md")).find("| sf-400 |"), std::string::npos);
  // The plot: the table rate and the gyro output, each with every station
  // shaded and labelled, as well-formed SVG.
  const std::string svg = testing::ReadText(dir.File("import.svg"));
  size_t bands = 0;
  for (size_t at = svg.find("class=\"band\""); at != std::string::npos; at = svg.find("class=\"band\"", at + 1)) ++bands;
  EXPECT_EQ(bands, 2 * p.stations.size());
  for (const Station& st : p.stations) EXPECT_NE(svg.find(">" + st.id + "</text>"), std::string::npos) << st.id;
  EXPECT_NE(svg.find("table rate [deg/s]"), std::string::npos);
  EXPECT_NE(svg.find("gyro output [deg/s]"), std::string::npos);
  EXPECT_EQ(std::system(("/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' " +
                         dir.File("import.svg"))
                            .c_str()),
            0);
  const Result f = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --nominal " + kSpec +
                               " --out " + dir.File("f.yaml"),
                           dir);
  ASSERT_EQ(f.code, 0) << f.err;
  const Spec s = ReadSpec(dir.File("f.yaml"));
  // Noise-free data: eps_K back to the 2000 ppm it was made with (the plan cannot determine the
  // misalignment, held at the nominal's, which is the truth here).
  EXPECT_NEAR(s.Param("eps_K_ppm").value, 2000.0, 0.01);
  // Without --columns the error lists the columns found and the delimiter.
  const Result bad = Gyrocal("import --plan " + plan + " --in " + dir.File("controller.txt") + " --out " +
                                 dir.File("e.csv"),
                             dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("found 'Zeit [ms]', 'Drehrate Tisch [deg/s]', 'Kreisel [deg/s]' with delimiter ';'"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("e.csv")));
}

TEST(CliPlanCheck, JsonNamesWhatAPlanCannotDetermine) {
  TempDir dir;
  const Result r = Gyrocal("plan check --plan " + kSource + "/testplans/rate_table_scale_factor.yaml --spec " + kSpec +
                               " --format json",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["parameters"]["theta_x_mrad"]["undetermined"].get<bool>());
  EXPECT_TRUE(j["parameters"]["theta_y_mrad"]["undetermined"].get<bool>());
  EXPECT_GT(j["parameters"]["eps_K_ppm"]["sigma"].get<double>(), 0.0);
  EXPECT_FALSE(j["parameters"]["eps_K_ppm"].contains("undetermined"));
  EXPECT_EQ(Gyrocal("plan verify --plan x", dir).code, 2);
}

TEST(CliAllan, CampaignNeedsAStationAndWritesTheTable) {
  TempDir dir;
  Result r = Gyrocal("allan --data " + kCampaignData + " --out " + dir.File("a.csv"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds 33 stations (sf+1, sf-1,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("choose one with --station"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.csv")));
  r = Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv") + " --spec-out " +
                  dir.File("n.yaml"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = testing::ReadText(dir.File("a.csv"));
  EXPECT_EQ(table.substr(0, table.find('\n')), "tau_s,adev_deg_h,adev_lo_deg_h,adev_hi_deg_h,clusters,edf,noise_alpha");
  EXPECT_NE(table.find("\n0.05,"), std::string::npos);  // tau0 of the 20 Hz campaign
  // The noise section: N of Table I (0.6 deg/sqrt(h), output divided by 1.002) within 4 sigma.
  const Spec n = ReadSpec(dir.File("n.yaml"));
  ASSERT_FALSE(n.noise[kN_deg_rt_h].undetermined);
  EXPECT_NEAR(n.noise[kN_deg_rt_h].value, 0.6 / 1.002, 4 * *n.noise[kN_deg_rt_h].sigma);
  EXPECT_TRUE(n.noise[kB_deg_h].undetermined);
  EXPECT_TRUE(n.Param("bias_deg_h").undetermined);  // an Allan run says nothing about it
  EXPECT_NE(r.out.find("N_deg_rt_h"), std::string::npos);
  EXPECT_NE(r.out.find("Annex C read-outs"), std::string::npos);
}

TEST(CliAllan, SpecOutMergesIntoAFittedSpec) {
  TempDir dir;
  Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Spec before = ReadSpec(dir.File("s.yaml"));
  // The fit already took its noise section from the campaign's allan station.
  ASSERT_FALSE(before.noise[kN_deg_rt_h].undetermined);
  r = Gyrocal("allan --data " + kCampaignData + " --station drift --taus decade --out " + dir.File("a.csv") +
                  " --spec-out " + dir.File("s.yaml"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Spec after = ReadSpec(dir.File("s.yaml"));
  EXPECT_EQ(after.Param("eps_K_ppm").value, before.Param("eps_K_ppm").value);  // parameters kept
  ASSERT_TRUE(after.provenance && before.provenance);
  EXPECT_EQ(after.provenance->time_utc, before.provenance->time_utc);
  EXPECT_EQ(after.provenance->data[0].sha256, before.provenance->data[0].sha256);
  EXPECT_EQ(SpecToText(after, SpecFormat::kYaml).substr(SpecToText(after, SpecFormat::kYaml).find("fit:")),
            SpecToText(before, SpecFormat::kYaml).substr(SpecToText(before, SpecFormat::kYaml).find("fit:")));
  EXPECT_NEAR(after.noise[kN_deg_rt_h].value, before.noise[kN_deg_rt_h].value, 3 * *before.noise[kN_deg_rt_h].sigma);
}

TEST(CliAllan, PlotWithAndWithoutGnuplot) {
  TempDir dir;
  const std::string args = "allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv") + " --plot ";
  Result r = Gyrocal(args + dir.File("a.svg"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    const std::string svg = testing::ReadText(dir.File("a.svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("fitted total"), std::string::npos);
    EXPECT_NE(svg.find("model / data"), std::string::npos);  // the residual panel
    EXPECT_NE(svg.find("fitted taus"), std::string::npos);   // the shaded range
  }
  // Without gnuplot on the PATH: the plot asked for cannot be drawn, so the
  // run fails naming why, and its table is not replaced either (a run's
  // outputs come together or not at all).
  r = Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv") + " --plot " +
                  dir.File("b.svg"),
              dir);
  const std::string table_before = testing::ReadText(dir.File("a.csv"));
  const Result none = [&] {
    const std::string cmd = "PATH=/nonexistent " + std::string(GYROCAL_BINARY) + " " + args + dir.File("c.svg") +
                            " >/dev/null 2>" + dir.File("err.txt");
    Result x;
    x.code = WEXITSTATUS(std::system(cmd.c_str()));
    x.err = testing::ReadText(dir.File("err.txt"));
    return x;
  }();
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("gnuplot is not installed"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("nothing written"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c.svg")));
  EXPECT_EQ(testing::ReadText(dir.File("a.csv")), table_before);
}

TEST(CliAllan, AListOfTausIsTakenInIncreasingOrder) {
  TempDir dir;
  const Result r = Gyrocal(
      "allan --data " + kCampaignData + " --station drift --taus 100,1,10 --out " + dir.File("a.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = testing::ReadText(dir.File("a.csv"));
  std::vector<std::string> taus;
  for (size_t at = table.find('\n'); at != std::string::npos && at + 1 < table.size(); at = table.find('\n', at + 1))
    taus.push_back(table.substr(at + 1, table.find(',', at + 1) - at - 1));
  EXPECT_EQ(taus, (std::vector<std::string>{"1", "10", "100"}));
}

// A static log with 30 spikes of 200 sigma (a DAQ glitch): allan warns
// with their count and first time; --clip-outliers clips them, lowers the
// deviation at every tau, and the spec's noise notes say so.
TEST(CliAllan, OutliersAreWarnedOfAndClippedOnRequest) {
  TempDir dir;
  Rng rng(11);
  std::string csv = "time_s,rate_deg_h\n";
  for (int i = 0; i < 200000; ++i) {
    const double spike = i >= 1000 && (i - 1000) % 6000 == 0 && (i - 1000) / 6000 < 30 ? 200.0 : 0.0;
    csv += FormatDouble(0.01 * i) + "," + FormatDouble(5.0 + rng.Normal() + spike) + "\n";
  }
  const std::string d = dir.Write("static.csv", csv);
  const Result warned = Gyrocal("allan --data " + d + " --out " + dir.File("a.csv"), dir);
  ASSERT_EQ(warned.code, 0) << warned.err;
  EXPECT_NE(warned.err.find(": 30 samples lie beyond 10 robust sigmas"), std::string::npos) << warned.err;
  EXPECT_NE(warned.err.find("the first at t = 10, 70, 130"), std::string::npos) << warned.err;
  EXPECT_NE(warned.err.find("--clip-outliers K"), std::string::npos) << warned.err;
  const Result clipped = Gyrocal("allan --data " + d + " --out " + dir.File("c.csv") + " --clip-outliers 10 --spec-out " +
                                     dir.File("n.yaml"),
                                 dir);
  ASSERT_EQ(clipped.code, 0) << clipped.err;
  EXPECT_NE(clipped.err.find(": clipped"), std::string::npos) << clipped.err;
  EXPECT_NE(testing::ReadText(dir.File("n.yaml")).find("30 outlier samples clipped at 10 robust sigmas"),
            std::string::npos);
  const auto adev = [](const std::string& table) {
    std::vector<double> out;
    for (const auto& row : DataRows(table))
      if (row[0] != "tau_s") out.push_back(std::stod(row[1]));
    return out;
  };
  const std::vector<double> a = adev(testing::ReadText(dir.File("a.csv"))), c = adev(testing::ReadText(dir.File("c.csv")));
  ASSERT_EQ(a.size(), c.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_LT(c[i], a[i]) << i;
  // Clean white noise of 1 deg/h at 100 Hz has 1 deg/h at tau0: the clipped
  // log is back within 5% of it, the raw one 40% above.
  EXPECT_NEAR(c[0], 1.0, 0.05);
  EXPECT_GT(a[0], 1.3);
}

// A model that misses its data is never silent. White noise behind an
// 8-sample moving average (a MEMS output filter) bends the short taus away
// from any power law: each tau the table marks MISSED (beyond twice its 68%
// bounds) is named in the warning, and the spec's notes say so. Plain white
// noise is met at every tau, with no warning.
TEST(CliAllan, AModelThatMissesTheDataIsNeverSilent) {
  TempDir dir;
  const auto log = [&](const std::string& name, int average) {
    Rng rng(5);
    std::vector<double> w(200000 + average);
    for (double& v : w) v = rng.Normal();
    std::string csv = "time_s,rate_deg_h\n";
    for (int i = 0; i < 200000; ++i) {
      double m = 0;
      for (int k = 0; k < average; ++k) m += w[i + k] / average;
      csv += FormatDouble(0.01 * i) + "," + FormatDouble(m) + "\n";
    }
    return dir.Write(name, csv);
  };
  const Result white = Gyrocal("allan --data " + log("white.csv", 1) + " --out " + dir.File("w.csv"), dir);
  ASSERT_EQ(white.code, 0) << white.err;
  EXPECT_EQ(white.err.find("misses the data"), std::string::npos) << white.err;
  EXPECT_EQ(white.out.find("MISSED"), std::string::npos) << white.out;
  EXPECT_NE(white.out.find("model against data: chi2/dof"), std::string::npos) << white.out;
  const Result filtered = Gyrocal("allan --data " + log("mems.csv", 8) + " --out " + dir.File("m.csv") +
                                      " --spec-out " + dir.File("m.yaml"),
                                  dir);
  ASSERT_EQ(filtered.code, 0) << filtered.err;
  std::istringstream rows(filtered.out);
  int missed = 0;
  for (std::string line; std::getline(rows, line);) {
    if (line.find("MISSED") == std::string::npos) continue;
    ++missed;
    std::istringstream f(line);
    double tau;
    f >> tau;
    char text[32];
    std::snprintf(text, sizeof text, "%.4g s (model/data", tau);
    EXPECT_NE(filtered.err.find(text), std::string::npos) << text << "\n" << filtered.err;
  }
  if (missed > 0) {
    EXPECT_NE(filtered.err.find("warning: the noise model misses the data"), std::string::npos);
    EXPECT_NE(testing::ReadText(dir.File("m.yaml")).find("the model misses the data at"), std::string::npos);
  }
  // Past the left-out taus the average's mark, N^2 (1/tau - T_f/tau^2) with
  // T_f half its 0.08 s, is fitted: N comes back unbiased (unit white noise
  // at 100 Hz: N = 1 / (60 sqrt(100)) deg/sqrt(h)), and the notes say so.
  const Estimate n = ReadSpec(dir.File("m.yaml")).noise[kN_deg_rt_h];
  ASSERT_FALSE(n.undetermined);
  EXPECT_NEAR(n.value, 1.0 / 600, 3 * *n.sigma);
  EXPECT_LT(*n.sigma, 0.02 / 600);
  EXPECT_NE(n.note.find("the sensor filter's mark on the white term fitted: T_f 0.0"), std::string::npos) << n.note;
  EXPECT_NE(filtered.out.find("T_f 0.0"), std::string::npos) << filtered.out;
}

// The fitted tau range is stated on stdout and in the spec's notes;
// --tau-min moves its start.
TEST(CliAllan, TheFittedTauRangeIsStatedAndTauMinMovesIt) {
  TempDir dir;
  Result r = Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv") + " --spec-out " +
                         dir.File("n.yaml") + " --tau-min 1",
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("terms fitted over taus 1.6 to "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not fitted (sensor filter)"), std::string::npos) << r.out;
  EXPECT_NE(ReadSpec(dir.File("n.yaml")).noise[kN_deg_rt_h].note.find("taus below 1 s left out (--tau-min)"),
            std::string::npos);
  r = Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("terms fitted over taus 0.05 to "), std::string::npos) << r.out;  // white noise: no filter
  EXPECT_EQ(Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("b.csv") + " --tau-min -1", dir).code, 2);
}

TEST(CliAllan, UnevenSamplingIsRefusedWithItsLine) {
  TempDir dir;
  // A step of 2.5 intervals: no whole number of dropped samples explains it.
  const std::string d = dir.Write("d.csv", "time_s,rate_deg_h\n0,1\n0.1,2\n0.2,3\n0.45,1\n0.55,2\n");
  const Result r = Gyrocal("allan --data " + d + " --out " + dir.File("a.csv"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(d + ":5: uneven sampling: step 0.25 s where the mean interval is 0.1375 s"), std::string::npos)
      << r.err;
  // Two whole samples missing are bridged instead, and said so.
  const std::string g = dir.Write("g.csv", "time_s,rate_deg_h\n0,1\n0.1,2\n0.2,3\n0.5,1\n0.6,2\n0.7,1\n");
  const Result b = Gyrocal("allan --data " + g + " --out " + dir.File("b.csv"), dir);
  EXPECT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.err.find("note: 2 missing samples bridged by linear interpolation"), std::string::npos) << b.err;
}

// fit --nominal on the thermal plan: bias_T1, near its nominal, is measured
// (kept, its z against zero printed); the misalignment the plan cannot see
// is held at the nominal's value, and the table, the file and the sheet say
// it was not measured.
TEST(CliFit, TheNominalStandsOnlyForWhatTheDataCannotDetermine) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/thermal_rates.yaml";
  const std::string nominal = dir.Write("n.yaml", "gyrocal_spec: 1\nT_ref_C: 25\nparameters:\n  theta_x_mrad: {value: 0.1}\n"
                                                  "  bias_T1_deg_h_per_C: {value: 0.004}\nnoise:\n  N_deg_rt_h: {value: 0.01}\n");
  ASSERT_EQ(Gyrocal("simulate --spec " + nominal + " --plan " + plan + " --out " + dir.File("d.csv") + " --seed 5", dir).code, 0);
  Result r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --nominal " + nominal + " --out " +
                         dir.File("s.yaml"),
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("kept bias_T1_deg_h_per_C (z 13.1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("undetermined (no value): theta_x_mrad (held at the nominal's 0.1, not measured), theta_y_mrad\n"),
            std::string::npos)
      << r.out;
  const Spec s = ReadSpec(dir.File("s.yaml"));
  EXPECT_NEAR(s.Param("bias_T1_deg_h_per_C").value, 0.004, 3 * s.Param("bias_T1_deg_h_per_C").sigma.value_or(0));
  EXPECT_EQ(s.Param("theta_x_mrad").held_from, "nominal");
  EXPECT_TRUE(s.Param("theta_y_mrad").held_from.empty());  // held at 0: the nominal gave none
  ASSERT_EQ(Gyrocal("report --spec " + dir.File("s.yaml") + " --out " + dir.File("sheet.html"), dir).code, 0);
  EXPECT_NE(testing::ReadText(dir.File("sheet.html")).find("; held at the nominal's 0.1, not measured"), std::string::npos);
}

// A spec whose fit warned is never a plain PASS: by default INCONCLUSIVE
// (exit 3) with a reason naming the warnings; `decision.on_warning: report`
// lets the verdict stand and lists them; a FAIL stays a FAIL. A spec
// written before the list (its warnings only in fit.notes) counts the same.
TEST(CliAccept, ASpecWithWarningsIsNeverAPlainPass) {
  TempDir dir;
  const std::string nominal = testing::ReadText(kSpec);
  const std::string clean = dir.Write("clean.yaml", nominal);
  const std::string warned =
      dir.Write("warned.yaml", nominal + "warnings: [\"chi2/dof 2.03: the model misses the data beyond its noise\"]\n");
  const std::string old_style = dir.Write(
      "old.yaml", nominal + "fit:\n  notes: [\"WARNING: the misfit sits at station ramp-up\", \"a plain note\"]\n");
  const std::string limits = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 100}\n");
  const std::string report = dir.Write("r.yaml", "gyrocal_limits: 1\ndecision: {on_warning: report}\n"
                                                 "limits:\n  bias_deg_h: {max_abs: 100}\n");
  const std::string fails = dir.Write("f.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 1}\n");
  Result r = Gyrocal("accept --spec " + clean + " --limits " + limits, dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  const std::string unmeasured = "overall: PASS  (1 of 1 row passes on a value without a sigma, not on a measurement";
  EXPECT_NE(r.out.find(unmeasured), std::string::npos) << r.out;  // a nominal's value

  r = Gyrocal("accept --spec " + warned + " --limits " + limits + " --report " + dir.File("w.md"), dir);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("spec warning: chi2/dof 2.03: the model misses the data beyond its noise\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("overall: INCONCLUSIVE  (the spec carries 1 warning (decision.on_warning: inconclusive): "
                       "chi2/dof 2.03: the model misses the data beyond its noise)"),
            std::string::npos)
      << r.out;
  std::string md = testing::ReadText(dir.File("w.md"));
  EXPECT_NE(md.find("**Overall verdict: INCONCLUSIVE**\n\n## Warnings of the spec\n"), std::string::npos) << md;
  EXPECT_NE(md.find("- chi2/dof 2.03: the model misses the data beyond its noise\n"), std::string::npos) << md;

  r = Gyrocal("accept --spec " + warned + " --limits " + report + " --report " + dir.File("r.md"), dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("spec warning: chi2/dof 2.03"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(unmeasured), std::string::npos) << r.out;
  md = testing::ReadText(dir.File("r.md"));
  EXPECT_NE(md.find("**Overall verdict: PASS**"), std::string::npos) << md;
  EXPECT_NE(md.find("(decision.on_warning: report; the verdict stands)"), std::string::npos) << md;
  EXPECT_NE(md.find("- chi2/dof 2.03"), std::string::npos) << md;

  r = Gyrocal("accept --spec " + old_style + " --limits " + limits, dir);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("spec warning: the misfit sits at station ramp-up\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("a plain note"), std::string::npos) << r.out;

  r = Gyrocal("accept --spec " + warned + " --limits " + fails, dir);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("spec warning: chi2/dof 2.03"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("overall: FAIL\n"), std::string::npos) << r.out;

  // The sheet shows the list at its top, as it shows the fit's WARNING notes.
  r = Gyrocal("report --spec " + warned + " --out " + dir.File("sheet.html"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(testing::ReadText(dir.File("sheet.html")).find("<li>chi2/dof 2.03: the model misses the data beyond its noise</li>"),
            std::string::npos);

  // An unknown on_warning is refused, naming file, line and key; no report.
  const std::string bad = dir.Write("bad.yaml", "gyrocal_limits: 1\ndecision:\n  on_warning: ignore\n"
                                                "limits:\n  bias_deg_h: {max_abs: 100}\n");
  r = Gyrocal("accept --spec " + warned + " --limits " + bad + " --report " + dir.File("bad.md"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + bad + ":3: 'decision.on_warning' is 'ignore', not inconclusive or report\n");
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.md")));
}

TEST(CliAccept, ExitCodesAndReport) {
  TempDir dir;
  Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string pass = dir.Write("pass.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 10}\n"
                                                  "  theta_x_mrad: {max_abs: 6}\n");
  const std::string fail = dir.Write("fail.yaml", "gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 1000}\n");
  // bias is ~5.4 +/- 0.56 here: a limit of 6 deg/h straddles value + 2 sigma.
  const std::string inc = dir.Write("inc.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max: 6}\n");
  EXPECT_EQ(Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + pass, dir).code, 0);
  EXPECT_EQ(Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + fail, dir).code, 1);
  r = Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + inc + " --report " + dir.File("r.md"), dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("overall: INCONCLUSIVE"), std::string::npos) << r.out;
  EXPECT_NE(testing::ReadText(dir.File("r.md")).find("**Overall verdict: INCONCLUSIVE**"), std::string::npos);
  const std::string bad = dir.Write("bad.yaml", "gyrocal_limits: 1\nlimits:\n  bias: {max: 6}\n");
  r = Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + bad + " --report " + dir.File("r2.md"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + bad +
                       ":3: unknown key 'bias': not a parameter, noise term or figure of a spec (figures: "
                       "scale_factor_error_ppm, nonlinearity_ppm, nonlinearity_separate_ppm, asymmetry_ppm, bias_repeatability_deg_h, "
            "eps_K_repeatability_ppm, bias_over_temperature_deg_h, scale_factor_error_over_temperature_ppm; a triad's: "
            "x.KEY, all.KEY, inter_axis_angle_deg, g_sensitivity_deg_s_per_g)\n");
  EXPECT_FALSE(std::filesystem::exists(dir.File("r2.md")));
}

// Every kind of spec gyrocal writes validates against the JSON Schema, and
// the schema rejects a broken one.
TEST(SpecSchema, EverySpecGyrocalWritesIsValid) {
  if (std::system("/usr/bin/python3 -c 'import jsonschema' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-jsonschema is not installed (scripts/test installs it)";
  TempDir dir;
  const std::string rate_plan = kSource + "/testplans/rate_table_scale_factor.yaml";
  const std::vector<std::string> steps = {
      "export --spec " + kSpec + " --to json --out " + dir.File("table1.json"),
      "fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --format json --out " + dir.File("fit.json"),
      "simulate --spec " + kSpec + " --plan " + rate_plan + " --out " + dir.File("r1.csv") + " --seed 1",
      "simulate --spec " + kSpec + " --plan " + rate_plan + " --out " + dir.File("r2.csv") + " --seed 2",
      "fit --plan " + rate_plan + " --data " + dir.File("r1.csv") + " --data " + dir.File("r2.csv") + " --nominal " +
          kSpec + " --loss huber --out " + dir.File("runs.yaml"),
      "export --spec " + dir.File("runs.yaml") + " --to json --out " + dir.File("runs.json"),
      "allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv") + " --spec-out " +
          dir.File("noise.yaml"),
      "export --spec " + dir.File("noise.yaml") + " --to json --out " + dir.File("noise.json"),
      "simulate --spec " + kSpec + " --plan " + kSource + "/testplans/triad_12_position.yaml --out " + dir.File("t.csv"),
      "fit --plan " + kSource + "/testplans/triad_12_position.yaml --data " + dir.File("t.csv") + " --format json --out " +
          dir.File("triad.json"),
      "fit --plan " + kSource + "/testplans/imu_free_rotation.yaml --data " + kSource +
          "/data/imu/hand_session.csv --format json --out " + dir.File("imu.json"),
  };
  for (const auto& step : steps) {
    const Result r = Gyrocal(step, dir);
    ASSERT_EQ(r.code, 0) << step << "\n" << r.err;
  }
  const std::string validate = "/usr/bin/python3 " + kSource + "/tests/validate_schema.py " + kSource +
                               "/schemas/gyrocal_spec_v1.schema.json ";
  const std::string files = dir.File("table1.json") + " " + dir.File("fit.json") + " " + dir.File("runs.json") + " " +
                            dir.File("noise.json") + " " + dir.File("triad.json") + " " + dir.File("imu.json");
  EXPECT_EQ(std::system((validate + files + " > " + dir.File("v.txt") + " 2>&1").c_str()), 0)
      << testing::ReadText(dir.File("v.txt"));
  // A misspelt key and a negative sigma are caught.
  auto tree = nlohmann::json::parse(testing::ReadText(dir.File("fit.json")));
  tree["parameters"]["bias_deg_s"] = {{"value", 6.0}};
  tree["noise"]["N_deg_rt_h"]["sigma"] = -1.0;
  std::ofstream(dir.File("broken.json")) << tree.dump();
  EXPECT_NE(std::system((validate + dir.File("broken.json") + " > " + dir.File("v2.txt") + " 2>&1").c_str()), 0);
  const std::string why = testing::ReadText(dir.File("v2.txt"));
  EXPECT_NE(why.find("bias_deg_s"), std::string::npos) << why;
  EXPECT_NE(why.find("N_deg_rt_h"), std::string::npos) << why;
}

// Every shipped plan and limits file is valid against its schema, and the
// schemas catch what ReadPlan and ReadLimits refuse: a misspelt key, an
// unknown direction, a limit on a key no spec has, two bounds at once.
TEST(PlanAndLimitsSchemas, ShippedFilesAreValidAndMistakesAreCaught) {
  if (std::system("/usr/bin/python3 -c 'import jsonschema, yaml' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-jsonschema or python3-yaml is not installed (scripts/test installs them)";
  TempDir dir;
  const std::string validate = "/usr/bin/python3 " + kSource + "/tests/validate_schema.py " + kSource + "/schemas/";
  auto valid = [&](const std::string& schema, const std::string& files) {
    return std::system((validate + schema + " " + files + " > " + dir.File("v.txt") + " 2>&1").c_str()) == 0;
  };
  std::string plans;
  for (const char* p : {"acceptance_campaign", "misalignment", "rate_table_scale_factor", "six_position",
                        "static_drift", "thermal_ramp", "thermal_soak", "thermal_rates", "imu_free_rotation", "imu_ferraris"})
    plans += kSource + "/testplans/" + p + ".yaml ";
  EXPECT_TRUE(valid("gyrocal_plan_v1.schema.json", plans)) << testing::ReadText(dir.File("v.txt"));
  EXPECT_TRUE(valid("gyrocal_limits_v1.schema.json", kSource + "/testplans/limits_table1.yaml"))
      << testing::ReadText(dir.File("v.txt"));
  const std::string head = "gyrocal_plan: 1\nsite: {latitude_deg: 45}\nsample_rate_hz: 100\nstations:\n";
  const std::string bad_key = dir.Write("k.yaml", head + "  - {id: a, mount: {IRA: up, IRX: east}, duraton_s: 60}\n");
  EXPECT_FALSE(valid("gyrocal_plan_v1.schema.json", bad_key));
  EXPECT_NE(testing::ReadText(dir.File("v.txt")).find("duraton_s"), std::string::npos);
  const std::string bad_dir = dir.Write("d.yaml", head + "  - {id: a, mount: {IRA: upp, IRX: east}, duration_s: 60}\n");
  EXPECT_FALSE(valid("gyrocal_plan_v1.schema.json", bad_dir));
  EXPECT_TRUE(valid("gyrocal_plan_v1.schema.json",
                    dir.Write("ok.yaml", head + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n")));
  const std::string fit_keys = "fit: {fix: [eps_K_nl2_ppm, bias_T2_deg_h_per_C2=0.001], free: [eps_K_asym_ppm]}\n";
  EXPECT_TRUE(valid("gyrocal_plan_v1.schema.json",
                    dir.Write("f.yaml", fit_keys + head + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n")));
  EXPECT_FALSE(valid("gyrocal_plan_v1.schema.json",
                     dir.Write("f2.yaml", "fit: {fix: [eps_K_nl4_ppm]}\n" + head +
                                              "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n")));
  const std::string lhead = "gyrocal_limits: 1\nlimits:\n";
  EXPECT_FALSE(valid("gyrocal_limits_v1.schema.json", dir.Write("l1.yaml", lhead + "  bias_deg_s: {max_abs: 1}\n")));
  EXPECT_FALSE(valid("gyrocal_limits_v1.schema.json",
                     dir.Write("l2.yaml", lhead + "  bias_deg_h: {max_abs: 1, range: [0, 1]}\n")));
  EXPECT_TRUE(valid("gyrocal_limits_v1.schema.json", dir.Write("l3.yaml", lhead + "  bias_deg_h: {min: -1, max: 2}\n")));
}

// The regenerated spec sheet, opened in a real browser: headless Chromium
// renders it; a blank page or a console error fails the test.
TEST(CliReport, SpecSheetRendersInChromium) {
  TempDir dir;
  Result r = Gyrocal("fit --plan " + kCampaignPlan + " --data " + kCampaignData + " --out " + dir.File("s.yaml") +
                         " --model FOG-9000 --serial 0042 --test-date 2026-12-14 --reference " + kSpec,
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("allan --data " + kCampaignData + " --station drift --out " + dir.File("a.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("report --spec " + dir.File("s.yaml") + " --allan " + dir.File("a.csv") + " --out " + dir.File("sheet.html"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::ReadText(dir.File("sheet.html"));
  for (const char* part : {"1. Scale factor", "2. Bias", "3. Input-axis alignment", "4. Drift and noise",
                           "5. Environmental sensitivities", "<svg", "Allan deviation", "Bias against temperature",
                           "Scale-factor residuals", "eps_K_ppm", "undetermined"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  // What a customer reads: who, when, how well the model fits, what each
  // figure means; not the internal reference the fit was compared with.
  for (const char* part : {"FOG-9000 s/n 0042", "2026-12-14 (given with --test-date)", "chi<sup>2</sup>/dof = ",
                           "noise model: ", "not above its noise floor", "a cos loss of", "about the input axis IA",
                           "(a line per sign)", "station, 1-sigma"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  EXPECT_EQ(html.find("--reference"), std::string::npos);
  EXPECT_EQ(html.find("table1_fog"), std::string::npos);
  // Every value with a sigma: the sigma to two significant digits, the value
  // to the same decimal place.
  const std::string value_open = "<td class=\"num\">", sigma_open = "</td><td class=\"num\">&plusmn; ";
  const auto decimals = [](const std::string& x) {
    const size_t dot = x.find('.');
    return dot == std::string::npos ? size_t{0} : x.size() - dot - 1;
  };
  int pairs = 0;
  for (size_t at = html.find(sigma_open); at != std::string::npos; at = html.find(sigma_open, at + 1), ++pairs) {
    const size_t v = html.rfind(value_open, at) + value_open.size(), s = at + sigma_open.size();
    // Mantissas: "1.2e-08" +/- "5.0e-08" share the sigma's power of ten.
    const std::string value = html.substr(v, at - v), sigma_text = html.substr(s, html.find("</td>", s) - s);
    const std::string sigma = sigma_text.substr(0, sigma_text.find('e'));
    EXPECT_EQ(decimals(value.substr(0, value.find('e'))), decimals(sigma)) << value << " +/- " << sigma_text;
    std::string digits;
    for (char c : sigma)
      if (c >= '0' && c <= '9') digits += c;
    std::string significant = digits.substr(std::min(digits.find_first_not_of('0'), digits.size()));
    if (sigma.find('.') == std::string::npos)  // "1200": rounded to hundreds, the zeros hold places
      significant = significant.substr(0, significant.find_last_not_of('0') + 1);
    EXPECT_EQ(significant.size(), 2u) << value << " +/- " << sigma;
  }
  EXPECT_GE(pairs, 6);
  EXPECT_NE(html.find("not shown by the data: |value| &lt; "), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained, nothing to run
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no external resources

  if (std::system("test -x /usr/bin/chromium") != 0) GTEST_SKIP() << "chromium is not installed (scripts/test installs it)";
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --user-data-dir=" + dir.File("profile") +
      " --enable-logging=stderr --v=0 --window-size=1200,3200 ";
  const std::string url = "file://" + dir.File("sheet.html");
  ASSERT_EQ(std::system(("timeout 120 /usr/bin/chromium" + flags + "--screenshot=" + dir.File("shot.png") + " " + url +
                         " > /dev/null 2> " + dir.File("chromium.log"))
                            .c_str()),
            0)
      << testing::ReadText(dir.File("chromium.log"));
  const std::string log = testing::ReadText(dir.File("chromium.log"));
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << log;  // "INFO:CONSOLE:line] message" from the page
  const std::string png = testing::ReadText(dir.File("shot.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // A blank 1200 x 3200 page compresses to a few kB; tables and three plots do not.
  EXPECT_GT(png.size(), 60000u) << "the screenshot looks blank";
  // What the browser made of it: the rendered DOM still has the content.
  ASSERT_EQ(std::system(("timeout 120 /usr/bin/chromium" + flags + "--dump-dom " + url + " > " + dir.File("dom.html") +
                         " 2>/dev/null")
                            .c_str()),
            0);
  const std::string dom = testing::ReadText(dir.File("dom.html"));
  EXPECT_NE(dom.find("angle random walk N"), std::string::npos);
  EXPECT_NE(dom.find("<circle"), std::string::npos);
}

}  // namespace
}  // namespace gyrocal
