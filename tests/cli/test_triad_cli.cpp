// A gyro triad end to end: simulate a MEMS IMU from a triad's spec, fit it
// from one campaign, and find the truth within the sigmas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>
#include <sstream>
#include <regex>
#include <tuple>

#include "calib/triad.h"
#include "gyrocal_runner.h"
#include "calib/kinematics.h"
#include "calib/units.h"
#include "io/csv.h"
#include "io/plan_io.h"
#include "io/triad_spec_io.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

// A shipped triad plan with its `sample_rate_hz: 200` line replaced (a
// lower rate for the test's time, and any keys to add), written to the test
// folder.
std::string ShippedPlan(const TempDir& dir, const std::string& name, const std::string& rate_line) {
  std::string text = testing::ReadText(kSource + "/testplans/" + name);
  text = std::regex_replace(text, std::regex("sample_rate_hz: 200"), rate_line);
  const std::string path = dir.File("plan.yaml");
  std::ofstream(path) << text;
  return path;
}

// The shipped MEMS acceptance campaign at 50 Hz.
std::string CampaignPlan(const TempDir& dir) {
  return ShippedPlan(dir, "mems_imu_acceptance.yaml", "sample_rate_hz: 50");
}

// Three gyros, each with its own scale factor, angles and g-terms (gyro z
// has no g-sensitivity across its axis), in the triad's own names.
const char* kTruth = R"(gyrocal_spec: 1
sensor: triad
gyro: {model: MEMS-IMU}
T_ref_C: 25
axes:
  x:
    parameters: {eps_K_ppm: 300, bias_deg_h: 288, ia_Y_mrad: 2.0, ia_Z_mrad: -1.0,
                 g_X_deg_h_per_g: 30, g_Y_deg_h_per_g: 5, g_Z_deg_h_per_g: -12}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8}
  y:
    parameters: {eps_K_ppm: -250, bias_deg_h: -150, ia_Z_mrad: 3.0, ia_X_mrad: 0.5,
                 g_Y_deg_h_per_g: 50, g_X_deg_h_per_g: -20}
    noise: {N_deg_rt_h: 0.25, B_deg_h: 6}
  z:
    parameters: {eps_K_ppm: 400, bias_deg_h: 40, ia_X_mrad: -2.5, ia_Y_mrad: 1.5, g_Z_deg_h_per_g: 12}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8}
)";

// A triad's spec with warnings, its own and a gyro's (in that gyro's fit
// notes): listed by accept, each gyro's by its name; INCONCLUSIVE by
// default, the verdict standing with on_warning: report; written again, the
// list is kept once each.
// A clean random walk (K 6 deg/h/sqrt(h)) shows most in the plan's longest
// still record, its Allan station: a seed's gyro z was warned "the misfit
// sits at station allan: a fault there" (chi2/dof 2.54), and no walk was
// searched for. An Allan station's misfit is the noise model's: the
// residuals carry the walk (K, or B where it fits them better), and the
// run fits without a warning, over three seeds.
TEST(TriadCli, ARandomWalkAtTheAllanStationIsNoiseNotAFault) {
  TempDir dir;
  const std::string truth = testing::ReplacedOnce(testing::ReadText(kSource + "/data/specs/mems_gyro_nominal.yaml"),
                                                  "  B_deg_h: 10", "  K_deg_h_rt_h: 6");
  const std::string spec = dir.Write("rw.yaml", truth), log = dir.File("rw.csv"), out = dir.File("fit.yaml");
  const std::string plan = kSource + "/testplans/mems_imu_acceptance.yaml";
  for (const char* seed : {"6", "7", "8"}) {
    ASSERT_EQ(Gyrocal("simulate --spec " + spec + " --plan " + plan + " --out " + log + " --seed " + seed, dir).code,
              0);
    const auto r = Gyrocal("fit --plan " + plan + " --data " + log + " --out " + out, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("the misfit sits at station allan"), std::string::npos) << seed << "\n" << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << seed << "\n" << r.err;
    // The walk is searched for, not refused as a fault: some gyro carries K.
    // (Not every gyro: the first fit absorbs part of a walk, and the bias
    // is then under-covered, bench/triad_honesty.cpp, docs/triad.md.)
    const TriadSpec fitted = ReadTriadSpec(out);
    int walks = 0;
    for (int i = 0; i < kTriadAxes; ++i) {
      ASSERT_TRUE(fitted.axes[i].fit.has_value() && fitted.axes[i].fit->First());
      walks += fitted.axes[i].fit->First()->noise_model.find("K = ") != std::string::npos;
    }
    EXPECT_GE(walks, 1) << seed;
  }
}

// A triad's log (time_s,station,rate_x,rate_y,rate_z,...) with gyro
// `column`'s samples (0: x) at the given stations times `factor`: a table
// that slipped there, or a log spliced from another run.
std::string WithStationsScaled(const std::string& log, int column, const std::vector<std::string>& stations,
                               double factor) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    for (const std::string& id : stations) {
      if (line.find("," + id + ",") == std::string::npos) continue;
      size_t a = line.find(',', line.find(',') + 1) + 1;
      for (int c = 0; c < column; ++c) a = line.find(',', a) + 1;
      const size_t b = line.find(',', a);
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", factor * std::stod(line.substr(a, b - a)));
      line = line.substr(0, a) + value + line.substr(b);
    }
    out += line + "\n";
  }
  return out;
}

// The shipped triad rate table at 50 Hz, simulated from the MEMS nominal
// (seed 2): its plan, and its clean log's path.
struct TriadTable {
  TempDir dir;
  std::string plan = ShippedPlan(dir, "triad_rate_table.yaml", "sample_rate_hz: 50");
  std::string log = dir.File("clean.csv");
  TriadTable() {
    const std::string spec = kSource + "/data/specs/mems_gyro_nominal.yaml";
    EXPECT_EQ(Gyrocal("simulate --spec " + spec + " --plan " + plan + " --out " + log + " --seed 2", dir).code, 0);
  }
  testing::Result Fit(const std::string& data, const std::string& out, const std::string& extra = "") const {
    return Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File(out) + extra, dir);
  }
  std::string NoiseModel(const std::string& out, int axis) const {
    return ReadTriadSpec(dir.File(out)).axes[axis].fit->First()->noise_model;
  }
};

// One station 1% off on gyro x (a table that slipped at +100 deg/s): the
// triad's up and down mounts see the same rate, so the fit without either
// fits, and the single path's test (chi2 back inside the noise without it)
// did not fire on MEMS noise. The residuals then asked for flicker B = 700
// deg/h, which hid the fault at sigmas 85 times the clean ones, without a
// word. The fault is named, and no flicker is fitted; the clean log is
// fitted with flicker and no warning. A 0.03% slip is named as one of the
// pair that disagree (the data cannot say which is off).
TEST(TriadCli, AStationOffByOnePercentIsAFaultNotFlicker) {
  TriadTable t;
  const std::string clean = testing::ReadText(t.log);
  auto r = t.Fit(t.log, "clean.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(t.NoiseModel("clean.yaml", 0).find("from the bins' residuals"), std::string::npos);
  r = t.Fit(t.dir.Write("faulty.csv", WithStationsScaled(clean, 0, {"x-up-p100"}, 1.01)), "faulty.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: gyro x: the misfit sits at station x-up-p100 ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a fault there, not noise"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("gyro y: the misfit"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("the noise is coloured"), std::string::npos) << r.err;  // it is a fault, not noise
  EXPECT_EQ(t.NoiseModel("faulty.yaml", 0).find("from the bins' residuals"), std::string::npos);
  r = t.Fit(t.dir.Write("slip.csv", WithStationsScaled(clean, 1, {"y-up-m300"}, 1.0003)), "slip.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("gyro y: the misfit sits at station (y-up-m300 or y-down-p300|"
                                                  "y-down-p300 or y-up-m300) \\(either alone leaves the others "
                                                  "fitting\\)")))
      << r.err;
}

// Both stations of a +/-300 deg/s pair 0.3% off at gyro x's up mount (its
// down mount sees the same rates and agrees): no one station carries it,
// and the residuals asked for B = 1070 deg/h, carried silently (eps_K
// -1300 +/- 290 ppm of a gyro at 0). Flicker that large would show inside
// every bin: their own scatter allows about 93 deg/h (N 0.3 deg/sqrt(h) at
// 50 Hz, 30 s bins: sqrt(pi 0.3^2 3600 50 / ln(375)) = 92.6). Refused as
// noise and named.
TEST(TriadCli, NoiseTheBinsOwnScatterContradictsIsAMisfit) {
  TriadTable t;
  const auto r = t.Fit(t.dir.Write("pair.csv", WithStationsScaled(testing::ReadText(t.log), 0,
                                                                    {"x-up-p300", "x-up-m300"}, 1.003)),
                       "pair.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex limit("gyro x: the bins' residuals ask for flicker B = [0-9.]+ deg/h, beyond the ([0-9.]+) deg/h "
                         "that the bins' own scatter allows \\(such noise would show inside every bin\\): a misfit");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, limit)) << r.err;
  EXPECT_NEAR(std::stod(m[1]), 92.6, 5);
  EXPECT_NE(r.err.find("x-up-p300"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("the noise is coloured"), std::string::npos) << r.err;
  EXPECT_EQ(t.NoiseModel("pair.yaml", 0).find("from the bins' residuals"), std::string::npos);
  EXPECT_NE(t.NoiseModel("pair.yaml", 1).find("from the bins' residuals"), std::string::npos);  // y is clean
}

// One sample of 1e10 deg/h (a corrupt field, below the readers' 1e15) on
// gyro y at a rate station: its fit did not converge, exit 1, naming
// nothing. The failure now carries the fault the data scan found.
TEST(TriadCli, ASpikeTheSolverFailsOnIsNamedWithTheFailure) {
  TriadTable t;
  std::istringstream in(testing::ReadText(t.log));
  std::string line, spiked;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 2000) {  // station x-up-m10 at 39.94 s; time_s,station,rate_x,rate_y,...
      const size_t a = line.find(',', line.find(',', line.find(',') + 1) + 1) + 1, b = line.find(',', a);
      line = line.substr(0, a) + "1e10" + line.substr(b);
    }
    spiked += line + "\n";
  }
  const auto r = t.Fit(t.dir.Write("spike.csv", spiked), "s.yaml");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("the fit did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the data hold a fault that may be why: station x-up-m10: 1 samples beyond 10 robust sigmas"),
            std::string::npos)
      << r.err;
}

// A held value the data contradict (--fix x.bias_deg_h=5000, the gyro's
// bias a few deg/h) was carried by a random walk fitted to the residuals:
// gyro x's sigmas 20 times their own, no word. It is named, with the
// estimate, and no noise term grows to hide it; a held value the data
// agree with (the gyro's own bias) draws no warning.
TEST(TriadCli, AHeldValueTheDataContradictIsNamed) {
  TriadTable t;
  auto r = t.Fit(t.log, "s.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  const Estimate bias = ReadTriadSpec(t.dir.File("s.yaml")).axes[0].Param("bias_deg_h");
  ASSERT_TRUE(bias.sigma.has_value());
  r = t.Fit(t.log, "s.yaml", " --fix x.bias_deg_h=5000");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: gyro x: the data contradict the held bias_deg_h = 5000 deg/h: estimated, it is "),
            std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("gyro y: the data contradict"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("the noise is coloured"), std::string::npos) << r.err;
  EXPECT_EQ(t.NoiseModel("s.yaml", 0).find("from the bins' residuals"), std::string::npos);
  // The gyro's own bias, and one 2.5 of its sigmas away: the data agree
  // (judged with the noise the free fit carries; the bins' white scatter
  // alone put a value 2.4 sigma out at 5.2).
  for (double z : {0.0, 2.5}) {
    char value[32];
    std::snprintf(value, sizeof value, "%.6g", bias.value + z * *bias.sigma);
    r = t.Fit(t.log, "s.yaml", std::string(" --fix x.bias_deg_h=") + value);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("contradict"), std::string::npos) << z << "\n" << r.err;
  }
}

TEST(TriadCli, ATriadSpecsWarningsReachItsAcceptance) {
  TempDir dir;
  std::string text = kTruth;
  text.insert(text.find("axes:"), "warnings: [\"session: a turn left out\"]\n");
  text.insert(text.find("    noise: {N_deg_rt_h: 0.25"), "    fit: {notes: [\"WARNING: the misfit sits at station p3\"]}\n");
  const std::string spec = dir.Write("t.yaml", text), clean = dir.Write("c.yaml", kTruth);
  const std::string limits = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  all.bias_deg_h: {max_abs: 500}\n");
  const std::string report = dir.Write("r.yaml", "gyrocal_limits: 1\ndecision: {on_warning: report}\n"
                                                 "limits:\n  all.bias_deg_h: {max_abs: 500}\n");
  auto r = Gyrocal("accept --spec " + clean + " --limits " + limits, dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  r = Gyrocal("accept --spec " + spec + " --limits " + limits + " --report " + dir.File("a.md"), dir);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("spec warning: session: a turn left out\nspec warning: gyro y: the misfit sits at station p3\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("overall: INCONCLUSIVE  (the spec carries 2 warnings"), std::string::npos) << r.out;
  EXPECT_NE(testing::ReadText(dir.File("a.md")).find("- gyro y: the misfit sits at station p3\n"), std::string::npos);
  r = Gyrocal("accept --spec " + spec + " --limits " + report, dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("spec warning: gyro y: the misfit"), std::string::npos) << r.out;
  // Through the triad's writer and reader, YAML and JSON.
  const TriadSpec t = ReadTriadSpec(spec);
  const std::vector<std::string> expected = {"session: a turn left out", "gyro y: the misfit sits at station p3"};
  EXPECT_EQ(TriadWarnings(t), expected);
  for (SpecFormat format : {SpecFormat::kYaml, SpecFormat::kJson}) {
    const std::string path = dir.File(format == SpecFormat::kYaml ? "back.yaml" : "back.json");
    WriteTriadSpec(t, path, format);
    const TriadSpec back = ReadTriadSpec(path);
    EXPECT_EQ(back.warnings, expected);
    EXPECT_EQ(TriadWarnings(back), expected);
  }
}

double ValueOf(const nlohmann::ordered_json& p, const std::string& key) {
  return p.contains(key) ? p[key].value("value", 0.0) : 0.0;
}

TEST(TriadCli, SimulatedMemsImuFitsBackToItsTruthWithinTheSigmas) {
  TempDir dir;
  const std::string plan = CampaignPlan(dir), truth_path = dir.File("truth.yaml");
  std::ofstream(truth_path) << kTruth;
  auto r = Gyrocal("simulate --spec " + truth_path + " --plan " + plan + " --out " + dir.File("d.csv") +
                       " --output rate_rad_s --seed 3",
                   dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto truth = TriadSpecToJson(ReadTriadSpec(truth_path));
  const TriadSpec fitted = ReadTriadSpec(dir.File("s.yaml"));
  const auto fit = TriadSpecToJson(fitted);
  int checked = 0;
  for (const char* axis : kTriadAxisNames) {
    const auto& p = fit["axes"][axis]["parameters"];
    const auto& t = truth["axes"][axis]["parameters"];
    for (auto it = p.begin(); it != p.end(); ++it) {
      const auto& e = it.value();
      const double true_value = ValueOf(t, it.key());
      if (e.contains("sigma") && !e.value("not_significant", false)) {
        EXPECT_NEAR(e["value"].get<double>(), true_value, 4 * e["sigma"].get<double>()) << axis << " " << it.key();
        ++checked;
      } else if (e.value("not_significant", false)) {  // only a small true term may hide
        EXPECT_LT(std::abs(true_value), e["bound_95"].get<double>() + 4 * e["sigma"].get<double>()) << axis << " " << it.key();
      }
    }
  }
  EXPECT_GE(checked, 15);  // eps_K, bias, two ia angles and the g along its axis, per gyro
  for (const auto& [axis, key] : {std::pair{"x", "g_X_deg_h_per_g"}, {"y", "g_Y_deg_h_per_g"},
                                  {"z", "g_Z_deg_h_per_g"}, {"y", "g_X_deg_h_per_g"}, {"x", "g_Z_deg_h_per_g"}}) {
    const auto& e = fit["axes"][axis]["parameters"][key];
    EXPECT_TRUE(e.contains("sigma") && !e.value("not_significant", false)) << axis << " " << key << ": " << e.dump();
  }
  const TriadSpec true_triad = ReadTriadSpec(truth_path);
  for (int p = 0; p < 3; ++p) {
    ASSERT_TRUE(fitted.inter_axis_angles_deg[p].sigma);
    EXPECT_NEAR(fitted.inter_axis_angles_deg[p].value, true_triad.inter_axis_angles_deg[p].value,
                4 * *fitted.inter_axis_angles_deg[p].sigma);
  }
  EXPECT_NE(r.out.find("== gyro z"), std::string::npos);
  EXPECT_NE(r.out.find("inter-axis angles"), std::string::npos);
  // The truth is linear but g-sensitive (g_X 30, g_Y 50 deg/h/g along the
  // table axis): IEEE 952's nonlinearity, from one mount's rate stations,
  // shows no more than the noise (through both mounts g counted as 1900 ppm).
  for (const char* axis : kTriadAxisNames) {
    const auto& f = fit["axes"][axis]["ieee952"];
    EXPECT_EQ(f["rate_table_stations"].get<int>(), 6) << axis;
    EXPECT_TRUE(f["nonlinearity_separate_ppm"]["within_noise"].get<bool>()) << axis << ": " << f.dump();
  }
  // The shipped MEMS limits pass every row, a row per gyro; the truth's
  // largest g-term (50 deg/h/g = 0.0139 deg/s/g, y.g_Y) fails a 0.01
  // deg/s/g limit. A spec that carries warnings is INCONCLUSIVE overall
  // unless the limits say on_warning: report.
  const std::string shipped = testing::ReadText(kSource + "/testplans/limits_mems_imu.yaml");
  const std::string reporting = dir.Write("report.yaml", shipped + "decision: {on_warning: report}\n");
  r = Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + kSource + "/testplans/limits_mems_imu.yaml", dir);
  EXPECT_EQ(r.code, TriadWarnings(fitted).empty() ? 0 : 3) << r.out << r.err;
  r = Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + reporting + " --report " + dir.File("accept.md"),
              dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const std::string md = testing::ReadText(dir.File("accept.md"));
  EXPECT_NE(md.find("| `x.eps_K_ppm` |"), std::string::npos) << md;
  EXPECT_NE(md.find("- data: `" + dir.File("d.csv") + "`"), std::string::npos) << md;
  EXPECT_NE(r.out.find("z.bias_deg_h"), std::string::npos);
  EXPECT_NE(r.out.find("inter_axis_angle_yz_deg"), std::string::npos);
  std::ofstream(dir.File("tight.yaml")) << "gyrocal_limits: 1\nlimits:\n  g_sensitivity_deg_s_per_g: {max_abs: 0.01}\n";
  r = Gyrocal("accept --spec " + dir.File("s.yaml") + " --limits " + dir.File("tight.yaml"), dir);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("y.g_Y_deg_h_per_g"), std::string::npos) << r.out;
  // The sheet: the angles, then each gyro with its g-terms.
  r = Gyrocal("report --spec " + dir.File("s.yaml") + " --out " + dir.File("sheet.html"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string sheet = testing::ReadText(dir.File("sheet.html"));
  EXPECT_NE(sheet.find("inter_axis_angles_deg.yz"), std::string::npos);
  EXPECT_NE(sheet.find("<code>g_Y_deg_h_per_g</code>"), std::string::npos);
  EXPECT_NE(sheet.find("Gyro z (input axis Z)"), std::string::npos);
  // Each gyro's IEEE 952 figures beside eps_K, saying which a limit judges,
  // and the signs stated once.
  size_t figures = 0;
  for (size_t at = 0; (at = sheet.find("scale-factor error about IRA, ppm", at)) != std::string::npos; ++at) ++figures;
  EXPECT_EQ(figures, 3u) << sheet;
  EXPECT_NE(sheet.find("<code>y.scale_factor_error_ppm</code> judges the IEEE 952 figure"), std::string::npos);
  EXPECT_NE(sheet.find("a positive bias makes the output larger than the input, a positive eps_K makes it smaller"),
            std::string::npos);
  // Each gyro's measured Allan deviation: allan --gyro reads its column (the
  // same table as that column alone in a one-gyro file), and the sheet draws
  // the three tables, given in gyro order.
  {
    std::ifstream in(dir.File("d.csv"));
    std::ofstream alone(dir.File("y_only.csv"));
    std::string line;
    std::vector<std::string> head;
    int t = -1, y = -1, st = -1;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
      if (head.empty()) {
        head = f;
        for (int i = 0; i < static_cast<int>(f.size()); ++i) {
          if (f[i] == "time_s") t = i;
          if (f[i] == "rate_y_rad_s") y = i;
          if (f[i] == "station") st = i;
        }
        ASSERT_TRUE(t >= 0 && y >= 0 && st >= 0) << line;
        alone << "time_s,station,rate_rad_s\n";
        continue;
      }
      alone << f[t] << "," << f[st] << "," << f[y] << "\n";
    }
  }
  for (const char* g : {"x", "y", "z"}) {
    r = Gyrocal(std::string("allan --data ") + dir.File("d.csv") + " --station allan --gyro " + g + " --out " +
                    dir.File(std::string("a") + g + ".csv"),
                dir);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  r = Gyrocal("allan --data " + dir.File("y_only.csv") + " --station allan --out " + dir.File("a_alone.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(testing::ReadText(dir.File("ay.csv")), testing::ReadText(dir.File("a_alone.csv")));
  EXPECT_NE(testing::ReadText(dir.File("ax.csv")), testing::ReadText(dir.File("ay.csv")));
  r = Gyrocal("allan --data " + dir.File("d.csv") + " --station allan --gyro w --out " + dir.File("aw.csv"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--gyro 'w': must be x, y or z"), std::string::npos) << r.err;
  const std::string tables = " --allan " + dir.File("ax.csv") + " --allan " + dir.File("ay.csv");
  r = Gyrocal("report --spec " + dir.File("s.yaml") + tables + " --out " + dir.File("two.html"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--allan: 2 Allan tables for a triad's spec: give three"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("two.html")));
  r = Gyrocal("report --spec " + dir.File("s.yaml") + tables + " --allan " + dir.File("ax.csv") + " --out " +
                  dir.File("twice.html"),
              dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  r = Gyrocal("allan --data " + dir.File("d.csv") + " --station allan --out " + dir.File("a_none.csv"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("this is a triad's log"), std::string::npos) << r.err;
  r = Gyrocal("report --spec " + dir.File("s.yaml") + tables + " --allan " + dir.File("az.csv") + " --out " +
                  dir.File("three.html"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string drawn = testing::ReadText(dir.File("three.html"));
  size_t series = 0;
  for (size_t at = 0; (at = drawn.find("ADEV, 68% bounds", at)) != std::string::npos; ++at) ++series;
  EXPECT_EQ(series, 3u);
  // Kalibr and MATLAB read what the triad's export writes (Kalibr's
  // accelerometer fields supplied: a gyro triad's spec does not hold them).
  r = Gyrocal("export --spec " + dir.File("s.yaml") + " --to kalibr --update-rate-hz 50 --accelerometer-noise 2e-3,3e-4 "
              "--out " + dir.File("k.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string kalibr = testing::ReadText(dir.File("k.yaml"));
  EXPECT_NE(kalibr.find("model: scale-misalignment"), std::string::npos);
  EXPECT_NE(kalibr.find("C_gyro_i: [["), std::string::npos);
  r = Gyrocal("export --spec " + dir.File("s.yaml") + " --to matlab --out " + dir.File("m.m"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(testing::ReadText(dir.File("m.m")).find("'AxesMisalignment', [99.9"), std::string::npos)
      << testing::ReadText(dir.File("m.m"));  // x: eps_K near 300 ppm on the diagonal
}

// A tactical MEMS triad (the plan's default grade, no g_sensitivity key):
// its g-terms are tested, not dropped. Gyro z's real 1.3 deg/h/g comes back
// within its sigma, gyro x's 10.1 deg/h/g (past the old tactical range of
// 10) is a value, not a refusal, and gyro y, without one, shows none.
const char* kTacticalTruth = R"(gyrocal_spec: 1
sensor: triad
gyro: {model: TACTICAL-IMU}
T_ref_C: 25
axes:
  x:
    parameters: {eps_K_ppm: 150, bias_deg_h: 3, ia_Y_mrad: 0.5, ia_Z_mrad: -0.3, g_X_deg_h_per_g: 10.1}
    noise: {N_deg_rt_h: 0.15}
  y:
    parameters: {eps_K_ppm: -120, bias_deg_h: -2, ia_Z_mrad: 0.4, ia_X_mrad: 0.2}
    noise: {N_deg_rt_h: 0.15}
  z:
    parameters: {eps_K_ppm: 90, bias_deg_h: 4, ia_X_mrad: -0.6, ia_Y_mrad: 0.3, g_Z_deg_h_per_g: 1.3}
    noise: {N_deg_rt_h: 0.15}
)";

TEST(TriadCli, ATacticalTriadsGTermsAreTestedByDefault) {
  TempDir dir;
  std::string text = testing::ReadText(kSource + "/testplans/mems_imu_acceptance.yaml");
  text = std::regex_replace(text, std::regex("sample_rate_hz: 200"), "sample_rate_hz: 50");
  text = std::regex_replace(text, std::regex("\\ngrade: consumer\\n"), "\n");
  text = std::regex_replace(text, std::regex("\\ng_sensitivity: linear\\n"), "\n");
  ASSERT_EQ(text.find("g_sensitivity:"), std::string::npos);
  ASSERT_EQ(text.find("grade:"), std::string::npos);
  const std::string plan = dir.File("plan.yaml"), truth = dir.File("truth.yaml");
  std::ofstream(plan) << text;
  std::ofstream(truth) << kTacticalTruth;
  auto r = Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("d.csv") + " --seed 11", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fit = TriadSpecToJson(ReadTriadSpec(dir.File("s.yaml")));
  for (const auto& [axis, key, truth_value] : {std::tuple{"x", "g_X_deg_h_per_g", 10.1}, {"z", "g_Z_deg_h_per_g", 1.3}}) {
    const auto& e = fit["axes"][axis]["parameters"][key];
    ASSERT_TRUE(e.contains("sigma") && !e.value("not_significant", false)) << axis << " " << key << ": " << e.dump();
    EXPECT_NEAR(e["value"].get<double>(), truth_value, 3 * e["sigma"].get<double>()) << axis << " " << key;
    EXPECT_LT(e["sigma"].get<double>(), 0.45) << axis << " " << key;  // 1.3 deg/h/g shown at 3 sigma
  }
  // Gyro y has no g-term along its axis: tested, and found not significant.
  const auto& y = fit["axes"]["y"]["parameters"]["g_Y_deg_h_per_g"];
  EXPECT_TRUE(y.value("not_significant", false) || std::abs(y.value("value", 0.0)) < 3 * y.value("sigma", 1.0))
      << y.dump();
}

// A triad's implausible value is named as the triad's spec names it.
TEST(TriadCli, AnImplausibleTermIsNamedByItsTriadKey) {
  TempDir dir;
  std::string text = testing::ReadText(kSource + "/testplans/mems_imu_acceptance.yaml");
  text = std::regex_replace(text, std::regex("sample_rate_hz: 200"), "sample_rate_hz: 50");
  text = std::regex_replace(text, std::regex("\\ngrade: consumer\\n"), "\n");
  const std::string plan = dir.File("plan.yaml"), truth = dir.File("truth.yaml");
  std::ofstream(plan) << text;
  // 0.5 deg/s/g written as deg/h/g: 1800, past the tactical 100.
  std::ofstream(truth) << std::regex_replace(kTacticalTruth, std::regex("g_Z_deg_h_per_g: 1.3"),
                                             "g_Z_deg_h_per_g: 1800");
  auto r = Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("d.csv") + " --seed 12", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("gyro z: the fit gives z.g_Z_deg_h_per_g = "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("g_IRA"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
}

// Compensation is the exact inverse of the triad's model: the noise-free
// output of a triad with scale factors, angles and g-terms (on a table whose
// turning unit sits off its axis) comes back as the true rate in unit axes,
// sample by sample.
TEST(TriadCli, CompensationInvertsTheTriadModelSampleBySample) {
  TempDir dir;
  const std::string plan_path =
      ShippedPlan(dir, "triad_rate_table.yaml", "sample_rate_hz: 10\noffset_from_table_axis_m: [0.05, -0.02, 0.1]");
  const std::string truth_path = dir.File("truth.yaml");
  std::ofstream(truth_path) << kTruth;
  auto r = Gyrocal("simulate --no-noise --spec " + truth_path + " --plan " + plan_path + " --out " + dir.File("d.csv") +
                       " --output rate_deg_s",
                   dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("compensate --spec " + truth_path + " --plan " + plan_path + " --data " + dir.File("d.csv") + " --out " +
                  dir.File("c.csv"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Plan plan = ReadPlan(plan_path);
  CsvReader csv(dir.File("c.csv"));
  int64_t k = 0;
  double worst = 0;
  while (csv.Next()) {
    const int si = plan.FindStation(std::string(csv.Field(csv.Column("station"))));
    const Station& st = plan.stations[si];
    const Eigen::Vector3d truth_deg_h = StationKinematics(plan, st).Omega_RA_deg_h((k - st.first_sample) / plan.sample_rate_hz);
    for (int i = 0; i < 3; ++i) {
      const double w = units::DegSToDegH(csv.Number(csv.Column(std::string("rate_") + kTriadAxisNames[i] + "_deg_s")));
      worst = std::max(worst, std::abs(w - truth_deg_h(i)));
    }
    ++k;
  }
  EXPECT_EQ(k, plan.TotalSamples());
  EXPECT_LT(worst, 1e-6);  // deg/h, of rates up to 1.08e6 deg/h
  // The same from accelerometer columns (acc_x_g ..) instead of the plan.
  {
    CsvReader sim(dir.File("d.csv"));
    std::ofstream acc(dir.File("acc.csv"));
    acc.precision(17);
    acc << "time_s,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s,acc_x_g,acc_y_g,acc_z_g\n";
    for (int64_t row = 0; sim.Next(); ++row) {
      const Station& st = plan.stations[plan.FindStation(std::string(sim.Field(sim.Column("station"))))];
      const StationKinematics kin(plan, st);
      const double a = kin.Alpha_rad((row - st.first_sample) / plan.sample_rate_hz);
      const Eigen::Vector3d f = kin.SpecificForce_RA_g(std::cos(a), std::sin(a));
      acc << sim.Field(0) << "," << sim.Field(2) << "," << sim.Field(3) << "," << sim.Field(4) << "," << f(0) << ","
          << f(1) << "," << f(2) << "\n";
    }
  }
  r = Gyrocal("compensate --spec " + truth_path + " --data " + dir.File("acc.csv") + " --out " + dir.File("ca.csv"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  CsvReader with_acc(dir.File("ca.csv")), with_plan(dir.File("c.csv"));
  double diff = 0;
  while (with_acc.Next() && with_plan.Next())
    diff = std::max(diff, std::abs(with_acc.Number(1) - with_plan.Number(with_plan.Column("rate_x_deg_s"))));
  EXPECT_LT(diff, 1e-12);  // deg/s
  // Without the plan the g-terms have no specific force: refused, nothing written.
  r = Gyrocal("compensate --spec " + truth_path + " --data " + dir.File("d.csv") + " --out " + dir.File("c2.csv"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("g-sensitivity"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c2.csv")));
}

// An IMU's own log of a rate-table campaign: milliseconds, ';', columns
// gx, gy, gz in rad/s, no station column and no encoder, and 1.5 s ramps
// between the stations. import finds every station (rotations about X and Y
// as about Z), the fit on it recovers the truth; the same log with gy
// counting the other way is refused, naming gyro y, until --columns
// negates it.
TEST(TriadCli, AnImusOwnLogIsCutIntoStationsAndItsSignChecked) {
  TempDir dir;
  const std::string plan_path = ShippedPlan(dir, "triad_rate_table.yaml", "sample_rate_hz: 50");
  const std::string truth_path = dir.File("truth.yaml");
  std::ofstream(truth_path) << kTruth;
  auto r = Gyrocal("simulate --spec " + truth_path + " --plan " + plan_path + " --out " + dir.File("sim.csv") +
                       " --output rate_rad_s --seed 5",
                   dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto write_log = [&](const std::string& path, double gy_sign) {
    CsvReader csv(dir.File("sim.csv"));
    std::ofstream out(path);
    out << "Timestamp [ms];gx;gy;gz\n";
    std::string last_station;
    double shift_s = 0, last[3] = {0, 0, 0};
    const int ramp_rows = 75;  // 1.5 s at 50 Hz
    while (csv.Next()) {
      const std::string st(csv.Field(1));
      double w[3] = {csv.Number(2), gy_sign * csv.Number(3), csv.Number(4)};
      const double t = csv.Number(0);
      if (!last_station.empty() && st != last_station) {
        for (int k = 1; k <= ramp_rows; ++k) {  // the table ramps from one rate to the next
          const double f = k / (ramp_rows + 1.0);
          out << 1e3 * (t + shift_s) << ";" << last[0] + f * (w[0] - last[0]) << ";" << last[1] + f * (w[1] - last[1])
              << ";" << last[2] + f * (w[2] - last[2]) << "\n";
          shift_s += 0.02;
        }
      }
      out << 1e3 * (t + shift_s) << ";" << w[0] << ";" << w[1] << ";" << w[2] << "\n";
      for (int i = 0; i < 3; ++i) last[i] = w[i];
      last_station = st;
    }
  };
  write_log(dir.File("imu.log"), 1.0);
  const std::string map = " --columns 'time_ms=Timestamp [ms],rate_x_rad_s=gx,rate_y_rad_s=gy,rate_z_rad_s=gz'";
  r = Gyrocal("import --plan " + plan_path + " --in " + dir.File("imu.log") + " --out " + dir.File("d.csv") + map, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("y-down-m300"), std::string::npos) << r.out;
  // The single gyro's import report and timeline plot, for the three gyros:
  // a row per station with its mean rates, a shaded band per station.
  r = Gyrocal("import --plan " + plan_path + " --in " + dir.File("imu.log") + " --out " + dir.File("d2.csv") + map +
                  " --report " + dir.File("r.md") + " --plot " + dir.File("p.svg"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(testing::ReadText(dir.File("d2.csv")).substr(testing::ReadText(dir.File("d2.csv")).find("\ntime_s")),
            testing::ReadText(dir.File("d.csv")).substr(testing::ReadText(dir.File("d.csv")).find("\ntime_s")));
  const Plan plan = ReadPlan(plan_path);
  const std::string md = testing::ReadText(dir.File("r.md"));
  EXPECT_NE(md.find("found as plateaus of the largest gyro rate"), std::string::npos) << md;
  const std::string svg = testing::ReadText(dir.File("p.svg"));
  size_t bands = 0;
  for (size_t at = svg.find("class=\"band\""); at != std::string::npos; at = svg.find("class=\"band\"", at + 1))
    ++bands;
  EXPECT_EQ(bands, plan.stations.size());
  for (const char* gyro : {"gyro x", "gyro y", "gyro z"}) EXPECT_NE(svg.find(gyro), std::string::npos) << gyro;
  for (const Station& st : plan.stations) {
    const size_t row = md.find("| " + st.id + " |");
    ASSERT_NE(row, std::string::npos) << st.id;
    // The commanded table rate closes the row.
    const std::string line = md.substr(row, md.find('\n', row) - row);
    char rate[32];
    std::snprintf(rate, sizeof rate, "| %.6g |", st.table_rate_deg_s);
    EXPECT_EQ(line.substr(line.size() - std::strlen(rate)), rate) << line;
  }
  r = Gyrocal("fit --plan " + plan_path + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fit = TriadSpecToJson(ReadTriadSpec(dir.File("s.yaml")));
  const auto truth = TriadSpecToJson(ReadTriadSpec(truth_path));
  for (const char* axis : kTriadAxisNames)
    for (const char* key : {"eps_K_ppm", "bias_deg_h"}) {
      const auto& e = fit["axes"][axis]["parameters"][key];
      EXPECT_NEAR(e["value"].get<double>(), ValueOf(truth["axes"][axis]["parameters"], key), 4 * e["sigma"].get<double>())
          << axis << " " << key;
    }
  // gy counting the other way: refused by name, nothing written; negated, accepted.
  write_log(dir.File("flipped.log"), -1.0);
  r = Gyrocal("import --plan " + plan_path + " --in " + dir.File("flipped.log") + " --out " + dir.File("f.csv") + map, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("gyro y"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("f.csv")));
  r = Gyrocal("import --plan " + plan_path + " --in " + dir.File("flipped.log") + " --out " + dir.File("f.csv") + map +
                  " --report " + dir.File("f.md") + " --plot " + dir.File("f.svg"),
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.File("f.md")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("f.svg")));
  r = Gyrocal("import --plan " + plan_path + " --in " + dir.File("flipped.log") + " --out " + dir.File("f.csv") +
                  " --columns 'time_ms=Timestamp [ms],rate_x_rad_s=gx,rate_y_rad_s=-gy,rate_z_rad_s=gz'",
              dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

// Terms held or freed per gyro (x.KEY, all.KEY) from the command line and
// the plan's fit keys; a key no gyro has is refused by name.
TEST(TriadCli, TermsAreHeldAndFreedGyroByGyro) {
  TempDir dir;
  const std::string plan =
      ShippedPlan(dir, "triad_rate_table.yaml", "sample_rate_hz: 20\nfit: {fix: [y.bias_deg_h=-150]}");
  const std::string truth = dir.File("truth.yaml");
  std::ofstream(truth) << kTruth;
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("d.csv"), dir).code, 0);
  auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml") +
                       " --fix x.ia_Y_mrad=2 --fix all.eps_K_asym_ppm --free z.g_Y_deg_h_per_g",
                   dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto p = TriadSpecToJson(ReadTriadSpec(dir.File("s.yaml")))["axes"];
  EXPECT_TRUE(p["x"]["parameters"]["ia_Y_mrad"].value("fixed", false));
  EXPECT_NEAR(p["x"]["parameters"]["ia_Y_mrad"]["value"].get<double>(), 2.0, 1e-12);
  EXPECT_TRUE(p["y"]["parameters"]["bias_deg_h"].value("fixed", false));
  EXPECT_DOUBLE_EQ(p["y"]["parameters"]["bias_deg_h"]["value"].get<double>(), -150.0);
  EXPECT_FALSE(p["z"]["parameters"]["ia_Y_mrad"].value("fixed", false));
  for (const char* axis : kTriadAxisNames) EXPECT_TRUE(p[axis]["parameters"]["eps_K_asym_ppm"].value("fixed", false));
  const auto& freed = p["z"]["parameters"]["g_Y_deg_h_per_g"];
  EXPECT_TRUE(freed.contains("sigma") && !freed.value("not_significant", false)) << freed.dump();
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("t.yaml") + " --fix y.ia_Y_mrad", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'y.ia_Y_mrad' names a term no gyro of the triad has"), std::string::npos) << r.err;
}

// Plan check names what a triad plan cannot separate: 24 positions without a
// tilted one leave the quadratic cross terms and one square term
// undetermined; without the scale factor's rates, eps_K and the angles.
TEST(TriadCli, PlanCheckNamesWhatAPlanCannotSeparate) {
  TempDir dir;
  std::string text = testing::ReadText(kSource + "/testplans/triad_24_position.yaml");
  text = std::regex_replace(text, std::regex("g_sensitivity: linear"), "g_sensitivity: quadratic");
  std::ofstream(dir.File("plan.yaml")) << text;
  const auto r = Gyrocal("plan check --plan " + dir.File("plan.yaml") + " --spec " + kSource +
                             "/data/specs/mems_gyro_nominal.yaml --format json",
                         dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // One JSON document, each gyro's check under its axis.
  const auto x = nlohmann::json::parse(r.out)["x"]["parameters"];
  for (const char* key : {"gg_XY_deg_h_per_g2", "gg_XZ_deg_h_per_g2", "gg_YZ_deg_h_per_g2", "eps_K_ppm", "ia_Y_mrad"})
    EXPECT_TRUE(x[key].value("undetermined", false)) << key;
  for (const char* key : {"bias_deg_h", "g_X_deg_h_per_g", "g_Y_deg_h_per_g", "g_Z_deg_h_per_g"})
    EXPECT_FALSE(x[key].value("undetermined", false)) << key;
  int squares = 0;
  for (const char* key : {"gg_XX_deg_h_per_g2", "gg_YY_deg_h_per_g2", "gg_ZZ_deg_h_per_g2"})
    squares += x[key].value("undetermined", false) ? 0 : 1;
  EXPECT_EQ(squares, 2);  // their sum is the bias: |f| = 1 g
}

// A triad's data read as one gyro's, or a triad's spec where one gyro's is
// wanted, is refused by name.
TEST(TriadCli, ATriadsFilesAreNotTakenForOneGyros) {
  TempDir dir;
  const std::string plan = CampaignPlan(dir), truth_path = dir.File("truth.yaml");
  std::ofstream(truth_path) << kTruth;
  auto r = Gyrocal("plan check --plan " + kSource + "/testplans/six_position.yaml --spec " + truth_path, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("a triad's spec"), std::string::npos) << r.err;
}

// The three columns are read by passes side by side: a bad field in the z
// column alone is still named by file and line, exit 2, nothing written.
TEST(TriadCli, ABadFieldInOneGyrosColumnIsNamedByItsLine) {
  TempDir dir;
  const std::string plan = CampaignPlan(dir), truth_path = dir.File("truth.yaml"), data = dir.File("d.csv");
  std::ofstream(truth_path) << kTruth;
  ASSERT_EQ(Gyrocal("simulate --spec " + truth_path + " --plan " + plan + " --out " + data + " --seed 3", dir).code, 0);
  std::string text = testing::ReadText(data);
  size_t line_start = 0;
  int line = 1;
  for (int k = 0; k < 5000; ++k, ++line) line_start = text.find('\n', line_start) + 1;
  const size_t last_comma = text.rfind(',', text.find('\n', line_start));
  const size_t z_field = text.rfind(',', last_comma - 1) + 1;  // rate_z_deg_h, before temp_C
  text.replace(z_field, last_comma - z_field, "n/a");
  std::ofstream(data) << text;
  const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("fit.yaml"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(data + ":" + std::to_string(line) + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("n/a"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("fit.yaml")));
}


// A frozen stream in a triad's log: 3 s of station x-up-p300 where the
// logger repeated its last row in every gyro column. It was fitted with no
// word (a freeze in each station grew the sigmas 8 to 30 times). Each
// gyro's pass finds its column's runs of repeats; where all three meet, the
// station is named with the span and the --exclude that leaves it out; the
// clean log gets no such word.
TEST(TriadCli, AFrozenStreamIsNamedWithItsStation) {
  TriadTable t;
  std::istringstream in(testing::ReadText(t.log));
  std::string line, out, held;
  double t0 = -1;
  while (std::getline(in, line)) {
    if (line.find(",x-up-p300,") != std::string::npos) {
      const double time = std::stod(line.substr(0, line.find(',')));
      if (t0 < 0) t0 = time;
      const size_t rates = line.find(',', line.find(',') + 1), temp = line.rfind(',');
      if (time - t0 >= 5 && time - t0 < 8 && !held.empty()) line = line.substr(0, rates) + held + line.substr(temp);
      else held = line.substr(rates, temp - rates);
    }
    out += line + "\n";
  }
  const auto r = t.Fit(t.dir.Write("frozen.csv", out), "frozen.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* gyro : {"x", "y", "z"})
    EXPECT_NE(r.err.find(std::string("warning: gyro ") + gyro + ": station x-up-p300: every gyro column repeats its "
                         "last sample at t = 4.98-7.98 s from the station's start: a frozen stream"),
              std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--exclude x-up-p300:4.98-7.98 leaves the span out"), std::string::npos) << r.err;
  const auto clean = t.Fit(t.log, "clean.yaml");
  EXPECT_EQ(clean.err.find("frozen"), std::string::npos) << clean.err;
}

}  // namespace
}  // namespace gyrocal
