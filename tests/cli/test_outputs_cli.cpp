// test_outputs_cli.cpp: every command's outputs, as a careless user and a
// lab's scripts give them: --out naming an input (by any spelling), devices
// and FIFOs, a missing folder for one of several outputs, kill -9 and
// SIGTERM mid-write, a full disk. No input changes, no output is damaged,
// nothing is left behind.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <filesystem>
#include <random>
#include <thread>

#include "gyrocal_runner.h"

namespace gyrocal::testing {
namespace {

namespace fs = std::filesystem;
const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kCampaign = kSource + "/data/campaign/table1_campaign.csv";
const std::string kSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kLimits = kSource + "/testplans/limits_table1.yaml";

Result RunIn(const TempDir& dir, const std::string& args) { return GyrocalIn(dir.path(), args); }

int Temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".gyrocal-") != std::string::npos ||
        e.path().filename().string().find(".tmp.") != std::string::npos)
      ++n;
  return n;
}

// A small campaign file of the shipped plan's first stations, the spec the
// fit makes of the whole campaign, and copies of the inputs a test may name.
class Outputs : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy_file(kSpec, dir_.File("spec.yaml"));
    fs::copy_file(kPlan, dir_.File("plan.yaml"));
    fs::copy_file(kLimits, dir_.File("limits.yaml"));
    std::string head;
    {
      const std::string all = ReadText(kCampaign);
      size_t at = 0;
      for (int line = 0; line < 2000 && at != std::string::npos; ++line) at = all.find('\n', at + 1);
      head = all.substr(0, at + 1);
    }
    dir_.Write("d.csv", head);
  }
  // Runs the command in the test's folder; asserts that it failed with exit
  // 2 naming `fragment`, and that every file of the folder is as it was.
  void ExpectRefused(const std::string& args, const std::string& fragment) {
    const auto before = Snapshot();
    const Result r = RunIn(dir_, args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(Snapshot(), before) << args << ": a file changed";
  }
  std::map<std::string, std::string> Snapshot() const {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir_.path()))
      if (e.is_regular_file() && e.path().filename() != "stderr.txt")
        files[e.path().string()] = ReadText(e.path().string());
    return files;
  }
  Result Run(const std::string& args) { return RunIn(dir_, args); }
  TempDir dir_;
};

TEST_F(Outputs, AnOutputNamingAnInputIsRefusedWhateverItsSpelling) {
  fs::create_directory(dir_.File("x"));
  fs::create_symlink(dir_.File("d.csv"), dir_.File("link.csv"));
  const std::string folder = dir_.path().filename().string();
  for (const std::string& out : std::vector<std::string>{"d.csv", "./d.csv", "x/../d.csv", "link.csv", "../" + folder + "/d.csv"}) {
    ExpectRefused("fit --plan plan.yaml --data d.csv --out " + out, "--out names the same file as the input --data");
    ExpectRefused("compensate --spec spec.yaml --data d.csv --out " + out, "--out names the same file as the input --data");
    ExpectRefused("allan --data d.csv --station sf+1 --out " + out, "--out names the same file as the input --data");
    ExpectRefused("import --plan plan.yaml --in d.csv --out " + out, "--out names the same file as the input --in");
  }
  ExpectRefused("fit --plan plan.yaml --data d.csv --out plan.yaml", "--out names the same file as the input --plan");
  ExpectRefused("accept --spec spec.yaml --limits limits.yaml --report spec.yaml",
                "--report names the same file as the input --spec");
  ExpectRefused("accept --spec spec.yaml --limits limits.yaml --report ./limits.yaml",
                "--report names the same file as the input --limits");
  ExpectRefused("export --spec spec.yaml --to json --out spec.yaml", "--out names the same file as the input --spec");
  ExpectRefused("report --spec spec.yaml --out ./spec.yaml", "--out names the same file as the input --spec");
  ExpectRefused("simulate --spec spec.yaml --plan plan.yaml --out plan.yaml", "--out names the same file as the input --plan");
  ExpectRefused("fit --plan plan.yaml --data d.csv --out s.yaml --nominal spec.yaml --reference x/../s.yaml --out spec.yaml",
                "");  // --out twice is a usage error: exit 2, nothing written
  ExpectRefused("import --plan plan.yaml --in d.csv --out c.csv --report ./c.csv", "--report and --out name the same file");
}

TEST_F(Outputs, ADeviceIsWrittenThroughNeverReplaced) {
  const Result null_run = Run("export --spec spec.yaml --to json --out /dev/null");
  EXPECT_EQ(null_run.code, 0) << null_run.err;
  const Result full = Run("export --spec spec.yaml --to json --out /dev/full");
  EXPECT_EQ(full.code, 2);
  EXPECT_NE(full.err.find("/dev/full: cannot write output: No space left on device"), std::string::npos) << full.err;
  EXPECT_EQ(full.err.find("wrote"), std::string::npos) << "a failed output reported as written: " << full.err;
  for (const char* dev : {"/dev/null", "/dev/full"}) {
    struct stat st;
    ASSERT_EQ(::stat(dev, &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << dev << " is no longer a device";
  }
}

TEST_F(Outputs, AFifoIsWrittenThroughToItsReader) {
  const std::string fifo = dir_.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = ReadText(fifo); });
  const Result r = Run("export --spec spec.yaml --to json --out pipe");
  reader.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(got.find("\"eps_K_ppm\""), std::string::npos);
  struct stat st;
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST_F(Outputs, OneOutputThatCannotBeWrittenKeepsEveryOtherAsItWas) {
  dir_.Write("c.csv", "previous canonical csv\n");
  dir_.Write("r.md", "previous report\n");
  ExpectRefused("import --plan plan.yaml --in " + kCampaign + " --out c.csv --report r.md --plot no/such/folder/p.svg",
                "no/such/folder/p.svg: cannot create output");
  dir_.Write("a.csv", "previous allan table\n");
  dir_.Write("n.yaml", ReadText(kSpec));
  ExpectRefused("allan --data d.csv --station sf+1 --out a.csv --spec-out n.yaml --plot no/such/folder/a.svg",
                "no/such/folder/a.svg");
  EXPECT_EQ(Temporaries(dir_.path()), 0);
}

// The program started in the test's folder with these arguments; its pid.
pid_t Start(const TempDir& dir, std::vector<std::string> args) {
  args.insert(args.begin(), GYROCAL_BINARY);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.path().c_str()) != 0) ::_exit(127);
    if (!::freopen("/dev/null", "w", stderr) || !::freopen("/dev/null", "w", stdout)) ::_exit(127);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// import, compensate and fit killed at random points, 20 rounds: each
// previous output stays whole, and the next run removes what they left.
TEST_F(Outputs, KillNineLeavesNoLitterAfterTheNextRun) {
  std::string big = "time_s,rate_deg_h,temp_C\n";
  for (int k = 0; k < 400000; ++k) big += std::to_string(k * 0.01) + ",3600.5,25\n";
  dir_.Write("big.csv", big);
  const std::vector<std::vector<std::string>> commands = {
      {"compensate", "--spec", "spec.yaml", "--data", "big.csv", "--out", "comp.csv"},
      {"import", "--plan", "plan.yaml", "--in", kCampaign, "--out", "imp.csv", "--report", "imp.md"},
      {"fit", "--plan", "plan.yaml", "--data", kCampaign, "--out", "fit.yaml"}};
  const std::vector<std::string> outputs = {"comp.csv", "imp.csv", "imp.md", "fit.yaml"};
  // What each output is when its run is not killed: a killed run leaves
  // the previous output, or one as long as this (renamed whole), never a part.
  std::map<std::string, size_t> whole_size;
  for (const auto& c : commands) ASSERT_EQ(::waitpid(Start(dir_, c), nullptr, 0) > 0, true);
  for (const std::string& name : outputs) whole_size[name] = ReadText(dir_.File(name)).size();
  for (const std::string& name : outputs) dir_.Write(name, "previous output\n");
  std::mt19937 rng(33);
  std::uniform_int_distribution<int> delay_ms(0, 300);
  for (int round = 0; round < 20; ++round) {
    const pid_t pid = Start(dir_, commands[round % commands.size()]);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    for (const std::string& name : outputs) {
      const std::string now = ReadText(dir_.File(name));
      const double ratio = static_cast<double>(now.size()) / static_cast<double>(whole_size[name]);
      EXPECT_TRUE(now == "previous output\n" || (ratio > 0.98 && ratio < 1.02))
          << "round " << round << ": " << name << " is neither the previous output nor a whole new one";
    }
  }
  const Result after = Run("compensate --spec spec.yaml --data d.csv --out out2.csv");
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_EQ(Temporaries(dir_.path()), 0);
}

TEST_F(Outputs, SigtermRemovesTheRunsOwnTemporaries) {
  std::string big = "time_s,rate_deg_h,temp_C\n";
  for (int k = 0; k < 1500000; ++k) big += std::to_string(k * 0.01) + ",3600.5,25\n";
  dir_.Write("big.csv", big);
  const std::string cmd = std::string(GYROCAL_BINARY);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::chdir(dir_.path().c_str());
    ::freopen("/dev/null", "w", stderr);
    ::execl(cmd.c_str(), cmd.c_str(), "compensate", "--spec", "spec.yaml", "--data", "big.csv", "--out", "out.csv",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until its temporary exists, then stop it.
  for (int k = 0; k < 4000 && Temporaries(dir_.path()) == 0; ++k)  // up to 20 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(Temporaries(dir_.path()), 1) << "the run never started its output";
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_EQ(Temporaries(dir_.path()), 0);
  EXPECT_FALSE(fs::exists(dir_.File("out.csv")));
}

// A 1 MB tmpfs, where one can be mounted (root in CI): an output that does
// not fit fails the run, every existing output intact.
TEST_F(Outputs, AFullDiskKeepsEveryOutputIntactOrSaysWhyItCannotTest) {
  const std::string mnt = dir_.File("small");
  fs::create_directory(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "no tmpfs could be mounted here (needs root): " << std::strerror(errno);
  struct Unmount {
    std::string at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{mnt};
  std::string big = "time_s,rate_deg_h,temp_C\n";
  for (int k = 0; k < 100000; ++k) big += std::to_string(k * 0.01) + ",3600.5,25\n";
  dir_.Write("big.csv", big);  // compensated, about 3 MB: more than the disk holds
  const std::string previous = "previous compensated output\n";
  dir_.Write("small/out.csv", previous);
  const Result r = Run("compensate --spec spec.yaml --data big.csv --out small/out.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(mnt + "/out.csv"), previous);
  EXPECT_EQ(Temporaries(mnt), 0);
}

}  // namespace
}  // namespace gyrocal::testing

namespace gyrocal::testing {
namespace {

// A plan whose file name holds a newline: the provenance comment heading the
// simulated CSV stays one line, so the header is still the second line.
TEST_F(Outputs, AFileNameWithANewlineCannotBreakACsvHeader) {
  const std::string plan = dir_.File("six\nposition.yaml");
  fs::copy_file(kSource + "/testplans/six_position.yaml", plan);
  const pid_t pid = Start(dir_, {"simulate", "--spec", "spec.yaml", "--plan", plan, "--out", "sim.csv", "--seed", "1"});
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string csv = ReadText(dir_.File("sim.csv"));
  const size_t first = csv.find('\n');
  ASSERT_NE(first, std::string::npos);
  EXPECT_EQ(csv[0], '#');
  EXPECT_NE(csv.substr(0, first).find("six\\nposition.yaml"), std::string::npos) << csv.substr(0, first);
  EXPECT_EQ(csv.compare(first + 1, 7, "time_s,"), 0) << csv.substr(0, 300);
}

}  // namespace
}  // namespace gyrocal::testing

namespace gyrocal::testing {
namespace {

// stdout redirected to a file: /dev/stdout is a link to /proc/self/fd/1,
// which is that file. The bytes go through to it; the link stays a link.
TEST_F(Outputs, DevStdoutIsWrittenThroughAndStaysALink) {
  const std::string to = dir_.File("redirected.json");
  const std::string cmd = "cd '" + dir_.path().string() + "' && " + GYROCAL_BINARY +
                          " export --spec spec.yaml --to json --out /dev/stdout > '" + to + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_NE(ReadText(to).find("\"eps_K_ppm\""), std::string::npos);
  struct stat st;
  ASSERT_EQ(::lstat("/dev/stdout", &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "/dev/stdout is no longer a link";
}

// An output that is a link to a regular file: the file it points at gets
// the new bytes, the link is kept.
TEST_F(Outputs, ALinkToAFileKeepsTheLinkAndReplacesTheFile) {
  fs::create_directory(dir_.File("real"));
  dir_.Write("real/sheet.json", "previous\n");
  fs::create_symlink(dir_.File("real/sheet.json"), dir_.File("link.json"));
  const Result r = Run("export --spec spec.yaml --to json --out link.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_.File("link.json")));
  EXPECT_NE(ReadText(dir_.File("real/sheet.json")).find("\"eps_K_ppm\""), std::string::npos);
  EXPECT_EQ(Temporaries(dir_.path()), 0);
  EXPECT_EQ(Temporaries(dir_.File("real")), 0);
}

// An IMU's spec against a single gyro's limits judged nothing and said PASS.
TEST_F(Outputs, ATriadSpecAgainstSingleGyroLimitsIsRefused) {
  const Result fit = Run("fit --plan " + kSource + "/testplans/imu_free_rotation.yaml --data " + kSource +
                         "/data/imu/hand_session.csv --out imu.yaml");
  ASSERT_EQ(fit.code, 0) << fit.err;
  const Result r = Run("accept --spec imu.yaml --limits limits.yaml --report acc.md");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("names a single gyro's quantity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("all.bias_deg_h"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_.File("acc.md")));
}

// The mirror: a triad's key (x.bias_deg_h, all.N_deg_rt_h) against one
// gyro's spec judged nothing and said INCONCLUSIVE ("not determined by the
// tests"), and plan design searched 100 h for it. Refused, naming the line.
TEST_F(Outputs, ATriadsLimitAgainstASingleGyroIsRefused) {
  dir_.Write("triad_limits.yaml",
             "gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 500}\n  x.bias_deg_h: {max_abs: 1.5}\n"
             "decision: {coverage_k: 2, rule: iso14253}\n");
  Result r = Run("accept --spec spec.yaml --limits triad_limits.yaml --report acc.md");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("triad_limits.yaml:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("names a triad's quantity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("name the gyro's own, bias_deg_h"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_.File("acc.md")));
  r = Run("plan design --spec spec.yaml --limits triad_limits.yaml --budget-h 1 --out designed.yaml");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("names a triad's quantity"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_.File("designed.yaml")));
}

}  // namespace
}  // namespace gyrocal::testing

namespace gyrocal::testing {
namespace {

// A plot that fails (its folder missing) leaves no scratch folder of gnuplot's.
TEST_F(Outputs, AFailedPlotLeavesNoScratchFolder) {
  std::string csv = "time_s,rate_deg_h\n";
  for (int k = 0; k < 4000; ++k) csv += std::to_string(k * 0.01) + "," + std::to_string(5.0 + (k * 7919 % 61) - 30) + "\n";
  dir_.Write("s.csv", csv);
  fs::create_directory(dir_.File("tmp"));
  const Result r = RunGyrocal("cd '" + dir_.path().string() + "' && TMPDIR='" + dir_.File("tmp") + "' ",
                              "allan --data s.csv --out a.csv --plot nofolder/a.svg", dir_.File("stderr.txt"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_.File("tmp"))) << "a scratch folder was left in TMPDIR";
}

}  // namespace
}  // namespace gyrocal::testing
