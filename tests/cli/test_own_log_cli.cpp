// A plan's Allan station read from its own static log (the station's
// `data:`): a triad's and a single gyro's noise terms from an overnight log
// beside the main log, and every way such a log is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "calib/triad.h"
#include "gyrocal_runner.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The shipped overnight plan with its Allan station at 3 h (the test's
// time), in the folder `folder` of dir.
std::string OvernightPlanText() {
  return Replaced(testing::ReadText(kSource + "/testplans/mems_triad_overnight.yaml"), "duration_s: 36000",
                  "duration_s: 10800");
}

std::string WriteIn(const TempDir& dir, const std::string& folder, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir.path() / folder);
  const std::string path = (dir.path() / folder / name).string();
  std::ofstream(path) << text;
  return path;
}

// Three MEMS gyros, each with flicker and a rate random walk that a 3 h log
// at 10 Hz shows.
const char* kTriadTruth = R"(gyrocal_spec: 1
sensor: triad
gyro: {model: MEMS-IMU}
T_ref_C: 25
axes:
  x:
    parameters: {bias_deg_h: 288, g_X_deg_h_per_g: 30}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8, K_deg_h_rt_h: 40}
  y:
    parameters: {bias_deg_h: -150, g_Y_deg_h_per_g: 50}
    noise: {N_deg_rt_h: 0.25, B_deg_h: 6, K_deg_h_rt_h: 30}
  z:
    parameters: {bias_deg_h: 40, g_Z_deg_h_per_g: 12}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8, K_deg_h_rt_h: 40}
)";

int LineOf(const std::string& text, const std::string& part) {
  const size_t at = text.find(part);
  return at == std::string::npos ? -1 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// The overnight log, given as a second --data (the plan's folder lacks it),
// gives each gyro B and K, within 2 sigma of the truth (seeds fixed); the
// spec's provenance names both files with their SHA-256. The same plan
// without the station leaves them undetermined; without the log the fit
// names the plan's line and the path it looked for.
TEST(OwnLogCli, ATriadsOvernightLogDeterminesBAndK) {
  TempDir dir;
  const std::string plan_text = OvernightPlanText();
  const std::string plan = WriteIn(dir, "plan", "plan.yaml", plan_text);
  const std::string truth = dir.Write("truth.yaml", kTriadTruth);
  auto r = Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("main.csv") + " --seed 3", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("in 12 stations"), std::string::npos) << r.err;  // the main log leaves the night out
  r = Gyrocal("simulate --spec " + truth + " --plan " + plan + " --station overnight --out " +
                  dir.File("overnight.csv") + " --seed 4",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("108000 samples of 3 gyros in 1 stations"), std::string::npos) << r.err;

  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("main.csv") + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(plan + ":" + std::to_string(LineOf(plan_text, "data: overnight.csv")) +
                       ": station 'overnight' 'data': cannot read its own log " + dir.File("plan/overnight.csv")),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));

  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("main.csv") + " --data " + dir.File("overnight.csv") +
                  " --out " + dir.File("s.yaml"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto fit = TriadSpecToJson(ReadTriadSpec(dir.File("s.yaml")));
  const auto t = TriadSpecToJson(ReadTriadSpec(truth));
  for (const char* axis : kTriadAxisNames)
    for (const char* key : {"B_deg_h", "K_deg_h_rt_h"}) {
      const auto& e = fit["axes"][axis]["noise"][key];
      ASSERT_TRUE(e.contains("sigma")) << axis << " " << key << ": " << e.dump();
      const double truth_value = t["axes"][axis]["noise"][key]["value"].get<double>();
      EXPECT_NEAR(e["value"].get<double>(), truth_value, 2 * e["sigma"].get<double>()) << axis << " " << key;
    }
  const auto& data = fit["provenance"]["data"];
  ASSERT_EQ(data.size(), 2u) << data.dump();
  EXPECT_EQ(data[0]["file"], dir.File("main.csv"));
  EXPECT_FALSE(data[0].contains("station"));
  EXPECT_EQ(data[1]["file"], dir.File("overnight.csv"));
  EXPECT_EQ(data[1]["station"], "overnight");
  EXPECT_EQ(data[1]["rows"], 108000);
  EXPECT_EQ(data[1]["sha256"].get<std::string>().size(), 64u);
  EXPECT_NE(data[0]["sha256"], data[1]["sha256"]);

  const std::string without = WriteIn(dir, "plan", "without.yaml",
                                      std::regex_replace(plan_text, std::regex("  - \\{id: overnight[^\n]*\n"), ""));
  r = Gyrocal("fit --plan " + without + " --data " + dir.File("main.csv") + " --out " + dir.File("s0.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto fit0 = TriadSpecToJson(ReadTriadSpec(dir.File("s0.yaml")));
  for (const char* axis : kTriadAxisNames)
    for (const char* key : {"B_deg_h", "K_deg_h_rt_h"}) {
      const auto& e = fit0["axes"][axis]["noise"][key];
      EXPECT_TRUE(e.value("undetermined", false)) << axis << " " << key << ": " << e.dump();
      EXPECT_FALSE(e.contains("sigma")) << axis << " " << key;
    }
}

// A single gyro's plan: two static and two rate stations in the main log,
// an Allan station of 2 h in its own log beside the plan.
std::string SinglePlanText(const std::string& night) {
  return "gyrocal_plan: 1\n"
         "site: {latitude_deg: 45}\n"
         "sample_rate_hz: 10\n"
         "stations:\n"
         "  - {id: up, mount: {IRA: up, IRX: north}, duration_s: 120}\n"
         "  - {id: p100, mount: {IRA: up, IRX: north}, table_rate_deg_s: 100, duration_s: 120}\n"
         "  - {id: m100, mount: {IRA: up, IRX: north}, table_rate_deg_s: -100, duration_s: 120}\n"
         "  - {id: down, mount: {IRA: down, IRX: north}, duration_s: 120}\n" +
         night;
}
const char* kNight = "  - {id: night, mount: {IRA: up, IRX: north}, duration_s: 7200, allan: true, data: night.csv}\n";

const char* kSingleTruth = "gyrocal_spec: 1\nT_ref_C: 25\nparameters: {eps_K_ppm: 300, bias_deg_h: 20}\n"
                           "noise: {N_deg_rt_h: 0.3, B_deg_h: 10}\n";

// The single gyro the same: B from the night's log beside the plan, within
// 2 sigma of the truth; without the station, undetermined.
TEST(OwnLogCli, ASingleGyrosOwnLogDeterminesB) {
  TempDir dir;
  const std::string plan = dir.Write("p.yaml", SinglePlanText(kNight));
  const std::string truth = dir.Write("truth.yaml", kSingleTruth);
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("main.csv") + " --seed 5", dir).code, 0);
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --station night --out " + dir.File("night.csv") +
                        " --seed 6",
                    dir)
                .code,
            0);
  auto r = Gyrocal("fit --plan " + plan + " --data " + dir.File("main.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const Spec s = ReadSpec(dir.File("s.yaml"));
  const Estimate& B = s.noise[kB_deg_h];
  ASSERT_FALSE(B.undetermined);
  ASSERT_TRUE(B.sigma.has_value());
  EXPECT_NEAR(B.value, 10.0, 2 * *B.sigma);
  ASSERT_EQ(s.provenance->data.size(), 2u);
  EXPECT_EQ(s.provenance->data[1].station, "night");
  EXPECT_EQ(s.provenance->data[1].file, dir.File("night.csv"));
  EXPECT_NE(s.fit->noise_section.find("station night"), std::string::npos) << s.fit->noise_section;

  const std::string without = dir.Write("p0.yaml", SinglePlanText(""));
  r = Gyrocal("fit --plan " + without + " --data " + dir.File("main.csv") + " --out " + dir.File("s0.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(ReadSpec(dir.File("s0.yaml")).noise[kB_deg_h].undetermined);

  // plan check predicts the station from its duration, no data needed.
  r = Gyrocal("plan check --plan " + plan + " --spec " + truth, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("the longest allan station reaches 3.28e+03 s"), std::string::npos) << r.out;
}

// Each bad own log exits 2 naming the plan's line (or the options), and
// writes nothing: a clipped night, a table that turned, an --out that is the
// log, the log given twice.
TEST(OwnLogCli, ABadOwnLogIsRefusedAndNothingWritten) {
  TempDir dir;
  const std::string text = SinglePlanText(kNight);
  const int line = LineOf(text, "data: night.csv");
  const std::string plan = dir.Write("p.yaml", text);
  const std::string truth = dir.Write("truth.yaml", kSingleTruth);
  ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + plan + " --out " + dir.File("main.csv"), dir).code, 0);
  const auto fit = [&](const std::string& more) {
    return Gyrocal("fit --plan " + plan + " --data " + dir.File("main.csv") + more, dir);
  };
  const auto night = [&](const std::string& plan_text) {
    const std::string p = dir.Write("sim.yaml", plan_text);
    ASSERT_EQ(Gyrocal("simulate --spec " + truth + " --plan " + p + " --station night --out " + dir.File("night.csv"), dir)
                  .code,
              0);
  };
  // 80% of the night.
  night(Replaced(text, "duration_s: 7200", "duration_s: 5760"));
  auto r = fit(" --out " + dir.File("s.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(plan + ":" + std::to_string(line) + ": station 'night': its own log " + dir.File("night.csv") +
                       " holds 5760 s, under 90% of the plan's duration_s 7200 s"),
            std::string::npos)
      << r.err;
  // The table turning at 1 deg/s through the night.
  night(Replaced(text, "duration_s: 7200", "table_rate_deg_s: 1, duration_s: 7200"));
  r = fit(" --out " + dir.File("s.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(plan + ":" + std::to_string(line) + ": station 'night': its own log " + dir.File("night.csv") +
                       " is not the gyro at rest"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(was the table turning?)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
  // --out naming the log, by the plan's path and by a second --data.
  night(text);
  const std::string before = testing::ReadText(dir.File("night.csv"));
  r = fit(" --out " + dir.File("night.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("the plan's data (station night)"), std::string::npos) << r.err;
  r = fit(" --data " + dir.File("night.csv") + " --out " + dir.File("night.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(testing::ReadText(dir.File("night.csv")), before);
  // The log twice, by two paths of its file name.
  std::filesystem::create_directories(dir.path() / "b");
  std::filesystem::copy_file(dir.File("night.csv"), dir.File("b/night.csv"));
  r = fit(" --data " + dir.File("night.csv") + " --data " + dir.File("b/night.csv") + " --out " + dir.File("s.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("both name the own log of station 'night'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
  // The order of the --data does not matter: the own log is found by its file name.
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("b/night.csv") + " --data " + dir.File("main.csv") +
                  " --out " + dir.File("s.yaml"),
              dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace gyrocal

namespace gyrocal {
namespace {

// An IMU session has no Allan station: a separate static log is refused by
// name, at its line, for the free-rotation plan and the Ferraris stations.
TEST(OwnLogCli, AnImuPlanRefusesASeparateStaticLog) {
  TempDir dir;
  std::string text = testing::ReadText(kSource + "/testplans/imu_free_rotation.yaml");
  text = Replaced(text, "sample_rate_hz: 100\n", "sample_rate_hz: 100\nallan_data: overnight.csv\n");
  const std::string plan = dir.Write("imu.yaml", text);
  const std::string data = dir.Write("d.csv", "time_s\n0\n");
  auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(plan + ":" + std::to_string(LineOf(text, "allan_data")) +
                       ": 'allan_data': an IMU plan (sensor: imu) has no Allan station"),
            std::string::npos)
      << r.err;
  std::string ferraris = testing::ReadText(kSource + "/testplans/imu_ferraris.yaml");
  ferraris = Replaced(ferraris, "{id: z_up, mount: {Z: up}}", "{id: z_up, mount: {Z: up}, data: night.csv}");
  const std::string fplan = dir.Write("f.yaml", ferraris);
  r = Gyrocal("fit --plan " + fplan + " --data " + data + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(fplan + ":" + std::to_string(LineOf(ferraris, "data: night.csv")) + ": 'data': an IMU plan"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
}

}  // namespace
}  // namespace gyrocal
