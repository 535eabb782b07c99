// A tactical triad's spec through gyrocal accept and gyrocal export: rows
// only for axes that have the quantity, bounds at the stated coverage, the
// rule on the console, g-sensitivity in deg/h/g; Kalibr files with every
// field Kalibr requires (or a refusal), --strict for each gyro, and MATLAB's
// gyroparams with every determined term. Numbers against hand conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gyrocal_runner.h"
#include "io/number.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::TempDir;

// Biases of a few deg/h, ARW about 0.15 deg/sqrt(h), a g-sensitivity of
// 1.3 deg/h/g on gyro x; B and K undetermined on gyro x (a short Allan
// station), with their upper bounds.
const char* kTactical = R"(gyrocal_spec: 1
sensor: triad
gyro: {model: TAC-IMU, serial: T1}
T_ref_C: 25
axes:
  x:
    parameters: {eps_K_ppm: {value: 300, sigma: 5}, bias_deg_h: {value: 3.0, sigma: 0.1},
                 ia_Y_mrad: {value: 0.5, sigma: 0.05}, ia_Z_mrad: {value: -0.4, sigma: 0.05},
                 g_X_deg_h_per_g: {value: 1.3, sigma: 0.1}, g_Y_deg_h_per_g: {value: 0.2, sigma: 0.1}}
    noise: {N_deg_rt_h: {value: 0.15, sigma: 0.01}, B_deg_h: {undetermined: true, upper_bound: 2.0},
            K_deg_h_rt_h: {undetermined: true, upper_bound: 6.0}}
  y:
    parameters: {eps_K_ppm: {value: -200, sigma: 5}, bias_deg_h: {value: -2.0, sigma: 0.1},
                 ia_Z_mrad: {value: 0.3, sigma: 0.05}, ia_X_mrad: {value: 0.6, sigma: 0.05},
                 g_Y_deg_h_per_g: {value: 0.4, sigma: 0.1}}
    noise: {N_deg_rt_h: {value: 0.12, sigma: 0.01}, B_deg_h: {value: 1.0, sigma: 0.1},
            K_deg_h_rt_h: {value: 3.0, sigma: 0.5}}
  z:
    parameters: {eps_K_ppm: {value: 100, sigma: 5}, bias_deg_h: {value: 1.0, sigma: 0.1},
                 ia_X_mrad: {value: -0.7, sigma: 0.05}, ia_Y_mrad: {value: 0.2, sigma: 0.05},
                 g_Z_deg_h_per_g: {value: -0.5, sigma: 0.1}}
    noise: {N_deg_rt_h: {value: 0.18, sigma: 0.01}, B_deg_h: {value: 1.5, sigma: 0.1},
            K_deg_h_rt_h: {value: 1.2, sigma: 0.3}}
)";

constexpr double kDegHToRadS = M_PI / 180.0 / 3600.0;

std::string WriteSpec(const TempDir& dir) {
  const std::string path = dir.File("s.yaml");
  std::ofstream(path) << kTactical;
  return path;
}

std::string WriteLimits(const TempDir& dir, const std::string& body) {
  const std::string path = dir.File("limits.yaml");
  std::ofstream(path) << "gyrocal_limits: 1\n" << body;
  return path;
}

testing::Result Accept(const TempDir& dir, const std::string& limits_body, const std::string& extra = "") {
  return Gyrocal("accept --spec " + WriteSpec(dir) + " --limits " + WriteLimits(dir, limits_body) + extra, dir);
}

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// all.ia_X_mrad: gyro x has no ia_X (its angles are towards Y and Z), so
// only y and z get a row, and the unit passes; a key no gyro has is refused.
TEST(TriadOutputsCli, AllNamesOnlyTheGyrosThatHaveTheQuantity) {
  TempDir dir;
  auto r = Accept(dir, "limits:\n  all.ia_X_mrad: {max_abs: 2}\n");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_FALSE(Has(r.out, "x.ia_X_mrad")) << r.out;
  EXPECT_TRUE(Has(r.out, "y.ia_X_mrad")) << r.out;
  EXPECT_TRUE(Has(r.out, "z.ia_X_mrad")) << r.out;
  EXPECT_TRUE(Has(r.out, "overall: PASS")) << r.out;
  for (const char* key : {"all.ia_W_mrad", "x.ia_X_mrad"}) {
    r = Accept(dir, std::string("limits:\n  ") + key + ": {max_abs: 2}\n");
    EXPECT_EQ(r.code, 2) << key << r.out;
    EXPECT_TRUE(Has(r.err, dir.File("limits.yaml"))) << r.err;
    EXPECT_TRUE(Has(r.err, key)) << r.err;
  }
}

// x.B is undetermined, at most 2.0 deg/h at 68%: a 5 deg/h limit at k = 2
// (95%) cannot be shown met on it (INCONCLUSIVE, exit 3); at k = 1 the bound
// is at the stated coverage and passes.
TEST(TriadOutputsCli, AnUndeterminedTermIsJudgedAtTheStatedCoverage) {
  TempDir dir;
  auto r = Accept(dir, "limits:\n  all.B_deg_h: {max: 5}\ndecision: {coverage_k: 2}\n");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_FALSE(Has(r.out, "judged on its upper bound")) << r.out;
  EXPECT_TRUE(Has(r.out, "coverage k = 2 and the spec carries no bound at that coverage")) << r.out;
  r = Accept(dir, "limits:\n  all.B_deg_h: {max: 5}\ndecision: {coverage_k: 1}\n");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "judged on its upper bound (68% confidence)")) << r.out;
}

// The console states the decision rule as the report does.
TEST(TriadOutputsCli, TheConsoleStatesTheDecisionRule) {
  TempDir dir;
  auto r = Accept(dir, "limits:\n  all.bias_deg_h: {max_abs: 10}\n", " --report " + dir.File("a.md"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "Decision rule: iso14253 (ISO 14253-1, three-way): PASS when the interval value +/- 2 "
                         "sigma lies inside the limit"))
      << r.out;
  r = Accept(dir, "limits:\n  all.bias_deg_h: {max_abs: 10}\ndecision: {coverage_k: 3, rule: guarded_acceptance}\n");
  EXPECT_TRUE(Has(r.out, "Decision rule: guarded_acceptance (a supplier proving conformance): PASS only when the "
                         "interval value +/- 3 sigma"))
      << r.out;
}

// The largest g-term, x.g_X = 1.3 +/- 0.1 deg/h/g, is 3.61e-4 deg/s/g: the
// row gives it in deg/h/g beside, on the console and in the report.
TEST(TriadOutputsCli, GSensitivityIsGivenInDegHPerGToo) {
  TempDir dir;
  auto r = Accept(dir, "limits:\n  g_sensitivity_deg_s_per_g: {max_abs: 0.01}\n", " --report " + dir.File("a.md"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "(1.30 +/- 0.10 deg/h/g)")) << r.out;
  EXPECT_TRUE(Has(testing::ReadText(dir.File("a.md")), "(1.30 +/- 0.10 deg/h/g)")) << testing::ReadText(dir.File("a.md"));
  // deg/s/g: 3.6111e-4 +/- 2.78e-5 in the value's power of ten, never "36.1e-05".
  EXPECT_TRUE(Has(r.out, "value 3.61e-04 (1.30 +/- 0.10 deg/h/g) sigma 0.28e-04 ")) << r.out;
  EXPECT_TRUE(Has(testing::ReadText(dir.File("a.md")), "| 3.61e-04 (1.30 +/- 0.10 deg/h/g) | 0.28e-04 |"))
      << testing::ReadText(dir.File("a.md"));
}

// The number after "key: " in a YAML text.
double YamlNumber(const std::string& text, const std::string& key) {
  const size_t at = text.find("\n" + key + ": ");
  EXPECT_NE(at, std::string::npos) << key << "\n" << text;
  if (at == std::string::npos) return NAN;
  const size_t b = at + key.size() + 3;
  double x = NAN;
  ParseDouble(text.substr(b, text.find('\n', b) - b), &x);
  return x;
}

testing::Result Export(const TempDir& dir, const std::string& to, const std::string& extra) {
  std::filesystem::remove(dir.File("out.txt"));
  return Gyrocal("export --spec " + WriteSpec(dir) + " --to " + to + " --out " + dir.File("out.txt") + extra, dir);
}

// Kalibr requires both accelerometer fields, which a gyro triad's spec does
// not hold: refused, naming them and the option, nothing written; with
// --accelerometer-noise they are written, said to be supplied.
TEST(TriadOutputsCli, KalibrRefusesATriadWithoutTheAccelerometerNoise) {
  TempDir dir;
  auto r = Export(dir, "kalibr", " --update-rate-hz 100");
  EXPECT_EQ(r.code, 2) << r.err;
  for (const char* what : {"accelerometer_noise_density", "accelerometer_random_walk", "--accelerometer-noise ND,RW"})
    EXPECT_TRUE(Has(r.err, what)) << what << ": " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.txt")));
  for (const char* bad : {"0,3e-4", "2e-3,-1", "nan,3e-4", "2e-3", "2e-3,inf", "a,b"}) {
    r = Export(dir, "kalibr", std::string(" --update-rate-hz 100 --accelerometer-noise '") + bad + "'");
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_TRUE(Has(r.err, "--accelerometer-noise")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.File("out.txt"))) << bad;
  }
  r = Export(dir, "kalibr", " --update-rate-hz 100 --accelerometer-noise 2e-3,3e-4");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string y = testing::ReadText(dir.File("out.txt"));
  EXPECT_EQ(YamlNumber(y, "accelerometer_noise_density"), 2e-3);
  EXPECT_EQ(YamlNumber(y, "accelerometer_random_walk"), 3e-4);
  EXPECT_TRUE(Has(y, "SUPPLIED by the user (--accelerometer-noise), not measured")) << y;
  // The largest N, z's 0.18 deg/sqrt(h): 0.18 * pi/180 / 60 rad/s/sqrt(Hz).
  EXPECT_NEAR(YamlNumber(y, "gyroscope_noise_density"), 0.18 * M_PI / 180.0 / 60.0, 1e-15);
}

// x.K is an upper bound (6.0 deg/h/sqrt(h)): counted, said so, unless
// --strict, which refuses it naming the gyro's key, as for a single gyro.
TEST(TriadOutputsCli, KalibrStrictRefusesEachGyrosBound) {
  TempDir dir;
  auto r = Export(dir, "kalibr", " --update-rate-hz 100 --accelerometer-noise 2e-3,3e-4");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string y = testing::ReadText(dir.File("out.txt"));
  // 6 deg/h/sqrt(h) = 6/60 deg/h/sqrt(s) = 0.1 * pi/180/3600 rad/s^2/sqrt(Hz).
  EXPECT_NEAR(YamlNumber(y, "gyroscope_random_walk"), 6.0 / 60.0 * kDegHToRadS, 1e-18);
  EXPECT_TRUE(Has(y, "K is undetermined for gyro x")) << y;
  r = Export(dir, "kalibr", " --update-rate-hz 100 --accelerometer-noise 2e-3,3e-4 --strict");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(Has(r.err, "x.K_deg_h_rt_h is undetermined")) << r.err;
  EXPECT_TRUE(Has(r.err, "--strict")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.txt")));
}

// The three numbers of "'Name', [a b c]" in a MATLAB text.
std::array<double, 3> MatlabRow(const std::string& m, const std::string& name) {
  const size_t at = m.find("'" + name + "', [");
  EXPECT_NE(at, std::string::npos) << name << "\n" << m;
  std::array<double, 3> v{NAN, NAN, NAN};
  if (at == std::string::npos) return v;
  std::istringstream in(m.substr(at + name.size() + 5));
  in >> v[0] >> v[1] >> v[2];
  return v;
}

// gyroparams for the triad: the noise where determined (0 and named where
// not), the scale factors on AxesMisalignment's diagonal (gyroparams
// measures AxesMisalignment/100 times the rate), AccelerationBias from the
// g-terms along each axis, the cross-axis g-term named.
TEST(TriadOutputsCli, MatlabGyroparamsCarriesEveryDeterminedTerm) {
  TempDir dir;
  auto r = Export(dir, "matlab", "");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string m = testing::ReadText(dir.File("out.txt"));
  const auto nd = MatlabRow(m, "NoiseDensity"), bi = MatlabRow(m, "BiasInstability"), rw = MatlabRow(m, "RandomWalk");
  const double n_deg_rt_h[3] = {0.15, 0.12, 0.18};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(nd[i], n_deg_rt_h[i] * M_PI / 180.0 / 60.0, 1e-15) << i;
  EXPECT_EQ(bi[0], 0.0);  // x.B undetermined
  EXPECT_NEAR(bi[1], 1.0 * kDegHToRadS, 1e-18);
  EXPECT_NEAR(bi[2], 1.5 * kDegHToRadS, 1e-18);
  EXPECT_EQ(rw[0], 0.0);  // x.K undetermined
  EXPECT_NEAR(rw[1], 3.0 / 60.0 * kDegHToRadS, 1e-18);
  EXPECT_NEAR(rw[2], 1.2 / 60.0 * kDegHToRadS, 1e-18);
  EXPECT_TRUE(Has(m, "x.B_deg_h (BiasInstability): undetermined, at most 2 deg/h")) << m;
  EXPECT_TRUE(Has(m, "x.K_deg_h_rt_h (RandomWalk): undetermined, at most 6 deg/h/sqrt(h)")) << m;
  EXPECT_TRUE(Has(m, "x.g_Y_deg_h_per_g = 0.2 deg/h/g (cross-axis")) << m;
  // Gyro x: input axis [cos, ia_Y, ia_Z] (unit), over 1 + 300e-6.
  const double gain_x = 1.0 / (1.0 + 300e-6);
  const size_t at = m.find("'AxesMisalignment', [");
  ASSERT_NE(at, std::string::npos) << m;
  std::istringstream mis(m.substr(at + 21));
  double xx = 0, xy = 0, xz = 0;
  mis >> xx >> xy >> xz;
  EXPECT_NEAR(xx, 100 * gain_x * std::sqrt(1 - 0.5e-3 * 0.5e-3 - 0.4e-3 * 0.4e-3), 1e-12);
  EXPECT_NEAR(xy, 100 * gain_x * 0.5e-3, 1e-12);
  EXPECT_NEAR(xz, 100 * gain_x * -0.4e-3, 1e-12);
  // 1.3 deg/h/g = 1.3 * pi/180/3600 / 9.80665 (rad/s)/(m/s^2), over the gain.
  EXPECT_NEAR(MatlabRow(m, "AccelerationBias")[0], gain_x * 1.3 * kDegHToRadS / 9.80665, 1e-18);
  EXPECT_NEAR(MatlabRow(m, "ConstantBias")[0], gain_x * 3.0 * kDegHToRadS, 1e-18);
}

}  // namespace
}  // namespace gyrocal
