// test_output_set.cpp: outputs never over an input, never renamed over a
// device, committed together or not at all, and no temporaries left behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "calib/error.h"
#include "io/atomic_file.h"
#include "io/finite_tree.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::TempDir;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The files of a folder whose names mark them as gyrocal's temporaries.
int Temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".gyrocal-") != std::string::npos) ++n;
  return n;
}

TEST(OutputsAndInputs, TheSameFileUnderAnotherSpellingIsRefused) {
  TempDir dir;
  const std::string data = dir.Write("d.csv", "time_s,rate_deg_s\n");
  fs::create_directory(dir.path() / "x");
  fs::create_symlink(data, dir.File("link.csv"));
  const std::string folder_name = dir.path().filename().string();
  for (const std::string& spelling :
       {data, dir.File("./d.csv"), dir.File("x/../d.csv"), dir.File("link.csv"), dir.File("../" + folder_name + "/d.csv")}) {
    const std::string why = ErrorOf([&] { RefuseOutputsThatAreInputs({{"--out", spelling}}, {{"--data", data}}); });
    EXPECT_NE(why.find("--out names the same file as the input --data"), std::string::npos) << spelling << ": " << why;
  }
  // And the input given through the link, the output by its own name.
  EXPECT_NE(ErrorOf([&] { RefuseOutputsThatAreInputs({{"--out", data}}, {{"--data", dir.File("link.csv")}}); }), "");
  EXPECT_EQ(ReadText(data), "time_s,rate_deg_s\n");
}

TEST(OutputsAndInputs, OtherFilesAndNewFilesPass) {
  TempDir dir;
  const std::string data = dir.Write("d.csv", "x\n");
  EXPECT_EQ(ErrorOf([&] { RefuseOutputsThatAreInputs({{"--out", dir.File("new.csv")}}, {{"--data", data}}); }), "");
  EXPECT_EQ(ErrorOf([&] { RefuseOutputsThatAreInputs({{"--out", "/dev/null"}, {"--plot", "/dev/null"}}, {{"--data", data}}); }),
            "");
}

TEST(OutputsAndInputs, TwoOutputsNamingOneFileAreRefused) {
  TempDir dir;
  const std::string why = ErrorOf([&] {
    RefuseOutputsThatAreInputs({{"--out", dir.File("a.csv")}, {"--report", dir.File("./a.csv")}}, {});
  });
  EXPECT_NE(why.find("--report and --out name the same file"), std::string::npos) << why;
}

TEST(OutputTransaction, OutputsAppearTogetherOnCommit) {
  TempDir dir;
  const std::string a = dir.Write("a.csv", "old a\n"), b = dir.Write("b.md", "old b\n");
  {
    OutputTransaction tx;
    WriteFileAtomic(a, "new a\n");
    WriteFileAtomic(b, "new b\n");
    EXPECT_EQ(ReadText(a), "old a\n");  // finished, not yet in place
    EXPECT_EQ(ReadText(b), "old b\n");
    tx.Commit();
  }
  EXPECT_EQ(ReadText(a), "new a\n");
  EXPECT_EQ(ReadText(b), "new b\n");
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(OutputTransaction, OneFailedOutputLeavesEveryOtherAsItWas) {
  TempDir dir;
  const std::string a = dir.Write("a.csv", "old a\n"), b = dir.Write("b.md", "old b\n");
  const std::string why = ErrorOf([&] {
    OutputTransaction tx;
    WriteFileAtomic(a, "new a\n");
    WriteFileAtomic(b, "new b\n");
    WriteFileAtomic(dir.File("no/such/folder/plot.svg"), "<svg/>");  // throws
    tx.Commit();
  });
  EXPECT_NE(why.find("cannot create output"), std::string::npos) << why;
  EXPECT_EQ(ReadText(a), "old a\n");
  EXPECT_EQ(ReadText(b), "old b\n");
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(OutputTransaction, AFullDeviceFailsTheRunBeforeAnyFileIsReplaced) {
  TempDir dir;
  const std::string a = dir.Write("a.csv", "old a\n");
  const std::string why = ErrorOf([&] {
    OutputTransaction tx;
    WriteFileAtomic(a, "new a\n");
    WriteFileAtomic("/dev/full", "some bytes\n");
    tx.Commit();
  });
  EXPECT_NE(why.find("/dev/full: cannot write output: No space left on device"), std::string::npos) << why;
  EXPECT_EQ(ReadText(a), "old a\n");
  struct stat st;
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/full was replaced by a regular file";
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(AtomicOutput, ADeviceIsWrittenThroughNeverRenamedOver) {
  WriteFileAtomic("/dev/null", "discarded\n");
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_NE(ErrorOf([] { WriteFileAtomic("/dev/full", "x"); }).find("No space left on device"), std::string::npos);
}

TEST(AtomicOutput, AFifoGetsTheBytesAndStaysAFifo) {
  TempDir dir;
  const std::string fifo = dir.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = ReadText(fifo); });
  WriteFileAtomic(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(got, "through the pipe\n");
  struct stat st;
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(AtomicOutput, AFolderIsRefusedByName) {
  TempDir dir;
  EXPECT_NE(ErrorOf([&] { WriteFileAtomic(dir.path().string(), "x"); }).find("is a folder"), std::string::npos);
}

TEST(AtomicOutput, TemporariesOfDeadProcessesAreSweptLiveOnesKept) {
  TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // a pid that no longer runs
  const std::string stale = dir.Write(".run.csv.gyrocal-" + std::to_string(child) + ".AbC123", "left by kill -9");
  const std::string live = dir.Write(".run.csv.gyrocal-" + std::to_string(::getppid()) + ".XyZ789", "being written");
  const std::string other = dir.Write(".notes.gyrocal-x.txt", "not a temporary of ours");
  WriteFileAtomic(dir.File("run.csv"), "rows\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

// A device's bytes are staged in the temporary folder: a kill -9 there is
// swept by the next device output as well.
TEST(AtomicOutput, StagingOfADeviceIsSweptAfterAKill) {
  TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const std::string stale = dir.Write(".output.gyrocal-" + std::to_string(child) + ".vVepBo", "68 MB once");
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  ::setenv("TMPDIR", dir.path().c_str(), 1);
  WriteFileAtomic("/dev/null", "discarded\n");
  if (old) ::setenv("TMPDIR", saved.c_str(), 1); else ::unsetenv("TMPDIR");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(Temporaries(dir.path()), 0);
}

TEST(AtomicOutput, TemporariesCarryTheProgramAndPid) {
  TempDir dir;
  AtomicOutput out(dir.File("s.yaml"));
  out.Write("x");
  bool found = false;
  for (const auto& e : fs::directory_iterator(dir.path()))
    found |= e.path().filename().string().rfind(".s.yaml.gyrocal-" + std::to_string(::getpid()) + ".", 0) == 0;
  EXPECT_TRUE(found);
}

TEST(FiniteTree, ANanIsNamedByItsKeyPath) {
  nlohmann::ordered_json tree;
  tree["gyro"]["x"]["eps_K_ppm"] = {{"value", 2991.0}, {"sigma", std::nan("")}};
  const std::string why = ErrorOf([&] { RequireFiniteNumbers(tree, "s.yaml"); });
  EXPECT_NE(why.find("s.yaml: gyro.x.eps_K_ppm.sigma is nan"), std::string::npos) << why;
  tree["gyro"]["x"]["eps_K_ppm"]["sigma"] = 41.0;
  tree["stations"] = {1.0, std::numeric_limits<double>::infinity()};
  EXPECT_NE(ErrorOf([&] { RequireFiniteNumbers(tree, "s.yaml"); }).find("stations[1] is inf"), std::string::npos);
  tree["stations"][1] = 2.0;
  EXPECT_EQ(ErrorOf([&] { RequireFiniteNumbers(tree, "s.yaml"); }), "");
}

TEST(ErrorMessages, AHugeFieldIsCutTo80Characters) {
  const std::string field(5'000'000, 'z');
  const std::string quoted = QuotedField(field);
  EXPECT_EQ(quoted, "'" + std::string(80, 'z') + "' (cut; 5000000 characters)");
  EXPECT_EQ(QuotedField("a\nb\x01"), "'a\\nb\\x01'");
  const Error e("d.csv", 3, "bad field " + std::string(1'000'000, 'q'));
  EXPECT_LT(std::string(e.what()).size(), 2100u);
}

}  // namespace
}  // namespace gyrocal
