// Degenerate inputs and faults: each gets a clear error or a named warning,
// and a failure never leaves a half file or clobbers a good one.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "calib/accept.h"
#include "io/csv.h"
#include "io/number.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"
#include "estimators/fit.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/limits_io.h"
#include "io/observations_io.h"
#include "pipeline/simulate_files.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kBin = GYROCAL_BINARY;
const std::string kTableI = kSource + "/data/specs/table1_fog.yaml";

int Shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* kHead = "gyrocal_plan: 1\nsite: {latitude_deg: 10}\nsample_rate_hz: 10\nsettle_s: 0\nstations:\n";

TEST(Degenerate, ConstantDataIsRefusedByName) {
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", std::string(kHead) +
                                                     "  - {id: still, mount: {IRA: up, IRX: east}, duration_s: 10}\n"));
  std::string csv = "time_s,rate_deg_h\n";
  for (int k = 0; k < 100; ++k) csv += FormatDouble(k * 0.1) + ",6.5\n";
  const std::string data = dir.Write("d.csv", csv);
  const Observations obs = ReadObservations(plan, data, {});
  try {
    FitBins(plan, obs.bins, nullptr, 25, 3600, FitOptions{});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("station 'still': no scatter to estimate its noise from"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Shell(kBin + " allan --data " + data + " --out " + dir.File("a.csv") + " 2>" + dir.File("e.txt")), 2);
  EXPECT_NE(testing::ReadText(dir.File("e.txt")).find("the rate is constant"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.csv")));
}

TEST(Degenerate, OneSampleAndZeroDurationStations) {
  TempDir dir;
  auto path = dir.Write("p.yaml", std::string(kHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 0.04}\n");
  ExpectError([&] { ReadPlan(path); }, path, 6, "station 'a': 'duration_s' is shorter than one sample");
  path = dir.Write("p.yaml", std::string(kHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 0}\n");
  ExpectError([&] { ReadPlan(path); }, path, 6, "'duration_s' must be positive");
  // A one-sample station in the data, where the plan wants ten.
  const Plan plan = ReadPlan(dir.Write("q.yaml", std::string(kHead) +
                                                     "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 1}\n"
                                                     "  - {id: b, mount: {IRA: up, IRX: east}, duration_s: 1}\n"));
  std::string csv = "time_s,station,rate_deg_h\n0,a,1\n";
  for (int k = 0; k < 10; ++k) csv += FormatDouble(0.1 + k * 0.1) + ",b,1\n";
  const std::string data = dir.Write("d.csv", csv);
  ExpectError([&] { ReadObservations(plan, data, {}); }, data, 2,
              "station 'a' holds 1 samples (0.1 s), under half of the plan's 1 s (10 samples)");
}

TEST(Degenerate, DuplicateStationIds) {
  TempDir dir;
  const auto path = dir.Write("p.yaml", std::string(kHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 1}\n"
                                                             "  - {id: a, mount: {IRA: down, IRX: east}, duration_s: 1}\n");
  ExpectError([&] { ReadPlan(path); }, path, 7, "duplicate station id 'a'");
}

TEST(Degenerate, LatitudeAtThePoles) {
  TempDir dir;
  for (const char* lat : {"90", "-90"}) {
    std::string text = std::string(kHead).replace(std::string(kHead).find("10}"), 2, lat);
    const Plan plan = ReadPlan(dir.Write("p.yaml", text + "  - {id: n, mount: {IRA: north, IRX: east}, duration_s: 5}\n"
                                                          "  - {id: u, mount: {IRA: up, IRX: east}, duration_s: 5}\n"));
    Spec spec;
    SimulateOptions sim;
    sim.noise = false;
    SimulateToCsv(spec, plan, sim, dir.File("d.csv"), "");
    const auto bins = ReadObservations(plan, dir.File("d.csv"), {}).bins;
    // All of the Earth rate is vertical: north sees none of it, up all of it.
    EXPECT_NEAR(bins[0].mean_output_deg_h, 0.0, 1e-9);
    EXPECT_NEAR(std::abs(bins[1].mean_output_deg_h), 15.04106687606545, 1e-9);
  }
  const auto bad = dir.Write("b.yaml", std::string(kHead).replace(std::string(kHead).find("10}"), 2, "90.5") +
                                           "  - {id: n, mount: {IRA: north, IRX: east}, duration_s: 5}\n");
  ExpectError([&] { ReadPlan(bad); }, bad, 2, "'site.latitude_deg' must lie in [-90, 90]");
}

TEST(Degenerate, ZeroTableRateWhereThePlanNeedsOneNamesTheUndeterminedAngles) {
  // The misalignment stations with the table stopped: theta only sees the
  // Earth rate (far too weakly), so plan check names both angles.
  TempDir dir;
  const Plan plan = ReadPlan(dir.Write("p.yaml", std::string(kHead) +
                                                     "  - {id: irx, mount: {IRX: up, IRY: north}, duration_s: 60}\n"
                                                     "  - {id: iry, mount: {IRY: up, IRA: east}, duration_s: 60}\n"));
  const PlanCheck c = CheckPlan(plan, ReadSpec(kTableI), {});
  EXPECT_FALSE(c.sigma[ParamIndex("theta_x_mrad")]);
  EXPECT_FALSE(c.sigma[ParamIndex("theta_y_mrad")]);
}

TEST(Degenerate, NanAndInfInEveryKindOfFile) {
  TempDir dir;
  auto csv = dir.Write("d.csv", "time_s,rate_deg_h,temp_C\n0,1,25\n0.1,1,NaN\n");
  ExpectError([&] { DataReader r(csv); DataRow row; while (r.Next(&row)) {} }, csv, 3, "'NaN' is not finite");
  auto plan = dir.Write("p.yaml", std::string(kHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 1, temp_C: inf}\n");
  ExpectError([&] { ReadPlan(plan); }, plan, 6, "is not finite");
  auto spec = dir.Write("s.yaml", "gyrocal_spec: 1\nparameters:\n  bias_deg_h: {value: 1, sigma: nan}\n");
  ExpectError([&] { ReadSpec(spec); }, spec, 3, "is not finite");
  auto limits = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: -inf}\n");
  ExpectError([&] { ReadLimits(limits); }, limits, 3, "is not finite");
}

TEST(Degenerate, AnEnormousNumberOfStations) {
  TempDir dir;
  std::string text = kHead;
  const int n = 20000;
  for (int i = 0; i < n; ++i)
    text += "  - {id: s" + std::to_string(i) + ", mount: {IRA: " + (i % 2 ? "up" : "down") +
            ", IRX: east}, table_rate_deg_s: " + std::to_string((i % 7) * 10 - 30) + ", duration_s: 2}\n";
  const auto path = dir.Write("p.yaml", text);
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = ReadPlan(path);
  EXPECT_EQ(plan.stations.size(), static_cast<size_t>(n));
  const PlanCheck c = CheckPlan(plan, ReadSpec(kTableI), {});
  EXPECT_EQ(c.bins, n);
  EXPECT_TRUE(c.sigma[ParamIndex("eps_K_ppm")]);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  // With a Gauss-Markov term the bins are correlated: past the dense limit
  // the covariance goes in state-space form, as fast.
  Spec gm = ReadSpec(kTableI);
  gm.noise[kMarkovSigma_deg_h].value = 1.0;
  const auto t1 = std::chrono::steady_clock::now();
  const PlanCheck g = CheckPlan(plan, gm, {});
  EXPECT_TRUE(g.sigma[ParamIndex("eps_K_ppm")]);
  EXPECT_GT(*g.sigma[ParamIndex("bias_deg_h")], *c.sigma[ParamIndex("bias_deg_h")]);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 30.0);
}

TEST(Degenerate, YamlAliasBomb) {
  TempDir dir;
  std::string bomb = "gyrocal_spec: 1\nfit:\n  a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  std::string prev = "a";
  for (char c = 'b'; c <= 'j'; ++c) {
    bomb += std::string("  ") + c + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) bomb += (i ? ", *" : "*") + prev;
    bomb += "]\n";
    prev = std::string(1, c);
  }
  const auto path = dir.Write("bomb.yaml", bomb);  // 10^10 nodes if expanded
  const auto t0 = std::chrono::steady_clock::now();
  ExpectError([&] { ReadSpec(path); }, path, 3, "YAML alias bomb");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  // In a plan the stations must be maps, so a bomb there fails at once.
  const auto plan = dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 0}\nsample_rate_hz: 1\n"
                                        "x: &x [1, 1, 1]\nstations: [*x, *x]\n");
  EXPECT_THROW(ReadPlan(plan), Error);
}

TEST(Degenerate, BadFilesDoNotLeakFileDescriptors) {
  // Found by fuzzing: a reader that threw from its constructor (empty file,
  // bad header) kept the file open; 270 000 bad inputs later the process
  // could open no more files.
  TempDir dir;
  const std::string empty = dir.Write("e.csv", "");
  const std::string twice = dir.Write("h.csv", "time_s,time_s\n");
  auto open_fds = [] {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) n += e.exists() ? 1 : 0;
    return n;
  };
  const int before = open_fds();
  for (int i = 0; i < 2000; ++i) {
    EXPECT_THROW(CsvReader r(empty), Error);
    EXPECT_THROW(CsvReader r(twice), Error);
    EXPECT_THROW(DataReader r(twice), Error);
  }
  EXPECT_LE(open_fds(), before + 1);
}

// ---- Faults ---------------------------------------------------------------

const std::string kLongPlan =
    "gyrocal_plan: 1\nsite: {latitude_deg: 10}\nsample_rate_hz: 1000\nstations:\n"
    "  - {id: long, mount: {IRA: up, IRX: east}, duration_s: 20000}\n";

TEST(Faults, KillDuringACsvWriteLeavesThePreviousFile) {
  TempDir dir;
  const std::string plan = dir.Write("p.yaml", kLongPlan);
  const std::string out = dir.Write("out.csv", "previous good run\n");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(kBin.c_str(), kBin.c_str(), "simulate", "--spec", kTableI.c_str(), "--plan", plan.c_str(), "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the temporary file has data in it, then kill -9.
  bool writing = false;
  for (int i = 0; i < 500 && !writing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      if (e.path().filename().string().find(".out.csv.gyrocal-") == 0 && std::filesystem::file_size(e.path()) > 0)
        writing = true;
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(writing) << "the simulation never started writing";
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(testing::ReadText(out), "previous good run\n");
}

TEST(Faults, KillDuringASpecWriteLeavesOldOrNewNeverHalf) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/acceptance_campaign.yaml";
  const std::string data = kSource + "/data/campaign/table1_campaign.csv";
  const std::string out = dir.File("s.yaml");
  WriteSpec(ReadSpec(kTableI), out, SpecFormat::kYaml);
  for (int delay_ms : {5, 20, 40, 60, 80, 120}) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      dup2(devnull, 1);
      dup2(devnull, 2);
      execl(kBin.c_str(), kBin.c_str(), "fit", "--plan", plan.c_str(), "--data", data.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    // Whatever the moment, the file under the final name is a whole spec.
    const Spec s = ReadSpec(out);
    EXPECT_TRUE(s.Param("eps_K_ppm").value == 2000.0 || s.provenance.has_value()) << delay_ms;
  }
}

TEST(Faults, FullDiskGivesAClearErrorAndNoFile) {
  TempDir dir;
  const std::string plan = dir.Write("p.yaml", kLongPlan);
  const std::string keep = dir.Write("keep.csv", "previous good run\n");
  // ulimit -f 256: at most 256 KiB per file, like a small full disk.
  for (const std::string& out : {dir.File("new.csv"), keep}) {
    const int code = Shell("bash -c 'ulimit -f 256; exec " + kBin + " simulate --spec " + kTableI + " --plan " + plan +
                         " --out " + out + "' 2>" + dir.File("err.txt"));
    EXPECT_EQ(code, 2);
    const std::string err = testing::ReadText(dir.File("err.txt"));
    EXPECT_NE(err.find("gyrocal: " + out + ": cannot write output: File too large; nothing written"), std::string::npos)
        << err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("new.csv")));
  EXPECT_EQ(testing::ReadText(keep), "previous good run\n");
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".gyrocal-"), std::string::npos) << e.path();
}

TEST(Faults, CompensateRunsInBoundedMemory) {
  // A 1 kHz hour (3.6 million rows, ~150 MB): compensation streams, so its
  // peak memory stays far below the file size (a file larger than memory
  // works the same way).
  TempDir dir;
  const std::string plan = dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 10}\nsample_rate_hz: 1000\n"
                                               "stations:\n  - {id: a, mount: {IRA: up, IRX: east}, temp_C: 20, "
                                               "temp_ramp_C_per_min: 0.5, duration_s: 3600}\n");
  ASSERT_EQ(Shell(kBin + " simulate --spec " + kTableI + " --plan " + plan + " --out " + dir.File("d.csv") + " 2>/dev/null"), 0);
  const auto bytes = std::filesystem::file_size(dir.File("d.csv"));
  ASSERT_GT(bytes, 100u << 20);
  // Peak resident memory of the command itself, by /usr/bin/time (a forked
  // child would inherit this test process's high-water mark).
  ASSERT_EQ(Shell("/usr/bin/time -f %M -o " + dir.File("rss.txt") + " " + kBin + " compensate --spec " + kTableI +
                  " --data " + dir.File("d.csv") + " --out " + dir.File("c.csv") + " >/dev/null 2>&1"),
            0);
  const double peak_mb = std::stod(testing::ReadText(dir.File("rss.txt"))) / 1024.0;
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine make the peak meaningless (" << peak_mb << " MB)";
#endif
  EXPECT_LT(peak_mb, 40.0) << "peak " << peak_mb << " MB for a " << bytes / (1 << 20) << " MB file";
  EXPECT_EQ(std::filesystem::file_size(dir.File("c.csv")) > bytes / 2, true);
}

}  // namespace
}  // namespace gyrocal
