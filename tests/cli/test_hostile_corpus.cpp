// test_hostile_corpus.cpp: replays tests/hostile/, one folder per case (its
// README says the format). Each case runs in a copy of its folder, with a
// pre-existing file under every output the command names; a case that
// expects a refusal must leave every file byte for byte as it was.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "gyrocal_runner.h"

namespace gyrocal::testing {
namespace {

namespace fs = std::filesystem;
const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPreexisting = "pre-existing output: must survive a failed run\n";

struct Case {
  std::string name, args;
  int exit_code = 2;
  std::vector<std::string> stderr_fragments, stdout_fragments, stderr_absent, stdout_absent;
  size_t stderr_max_chars = 20000;
};

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

Case ReadCase(const fs::path& dir) {
  Case c;
  c.name = dir.filename().string();
  std::ifstream in(dir / "case");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t colon = line.find(':');
    const std::string key = Trim(line.substr(0, colon));
    std::string value = Trim(line.substr(colon + 1));
    for (size_t at; (at = value.find("\\n")) != std::string::npos;) value.replace(at, 2, "\n");  // \n: a newline
    if (key == "args") c.args = value;
    else if (key == "exit") c.exit_code = std::stoi(value);
    else if (key == "stderr") c.stderr_fragments.push_back(value);
    else if (key == "stdout") c.stdout_fragments.push_back(value);
    else if (key == "stderr_lacks") c.stderr_absent.push_back(value);
    else if (key == "stdout_lacks") c.stdout_absent.push_back(value);
    else if (key == "stderr_max_chars") c.stderr_max_chars = std::stoul(value);
    else ADD_FAILURE() << dir << ": unknown key '" << key << "'";
  }
  return c;
}

// "$SRC/..." names a shipped file; the rest are the case's own.
std::string Expanded(std::string args) {
  for (size_t at; (at = args.find("$SRC")) != std::string::npos;) args.replace(at, 4, kSource);
  return args;
}

// Every output the command names gets a pre-existing file first (unless the
// case ships one, or it is a device).
void PlaceOutputs(const std::string& args, const fs::path& dir) {
  std::istringstream words(args);
  std::string w, prev;
  while (words >> w) {
    if ((prev == "--out" || prev == "--report" || prev == "--plot" || prev == "--spec-out") &&
        w.rfind("/dev/", 0) != 0 && w.find('/') == std::string::npos && !fs::exists(dir / w))
      std::ofstream(dir / w) << kPreexisting;
    prev = w;
  }
}

std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "stderr.txt")
      files[fs::relative(e.path(), dir).string()] = ReadText(e.path().string());
  return files;
}

std::vector<fs::path> CaseFolders() {
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/hostile"))
    if (e.is_directory() && fs::exists(e.path() / "case")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

class Hostile : public ::testing::TestWithParam<fs::path> {};

TEST_P(Hostile, CaseGivesItsExpectedAnswerAndChangesNoFile) {
  const Case c = ReadCase(GetParam());
  ASSERT_FALSE(c.args.empty()) << c.name << ": no args";
  TempDir tmp;
  fs::copy(GetParam(), tmp.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::remove(tmp.path() / "case");
  const std::string args = Expanded(c.args);
  PlaceOutputs(args, tmp.path());
  const auto before = Snapshot(tmp.path());
  const Result r = GyrocalIn(tmp.path(), args);
  EXPECT_EQ(r.code, c.exit_code) << c.name << ": gyrocal " << args << "\n" << r.err;
  for (const std::string& f : c.stderr_fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << c.name << ": stderr lacks '" << f << "':\n" << r.err;
  for (const std::string& f : c.stdout_fragments)
    EXPECT_NE(r.out.find(f), std::string::npos) << c.name << ": stdout lacks '" << f << "'";
  for (const std::string& f : c.stderr_absent)
    EXPECT_EQ(r.err.find(f), std::string::npos) << c.name << ": stderr holds '" << f << "':\n" << r.err.substr(0, 2000);
  for (const std::string& f : c.stdout_absent)
    EXPECT_EQ(r.out.find(f), std::string::npos) << c.name << ": stdout holds '" << f << "'";
  EXPECT_LE(r.err.size(), c.stderr_max_chars) << c.name << ": stderr of " << r.err.size() << " characters";
  EXPECT_EQ(r.err.find("Logging before InitGoogleLogging"), std::string::npos) << c.name << ": glog text";
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << c.name << ": a raw library message";
  if (c.exit_code == 2) {
    const auto after = Snapshot(tmp.path());
    for (const auto& [name, bytes] : before) {
      const auto it = after.find(name);
      EXPECT_TRUE(it != after.end() && it->second == bytes) << c.name << ": " << name << " changed or vanished";
    }
    EXPECT_EQ(after.size(), before.size()) << c.name << ": files were added";
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, Hostile, ::testing::ValuesIn(CaseFolders()),
                         [](const ::testing::TestParamInfo<fs::path>& info) {
                           std::string n = info.param.filename().string();
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace gyrocal::testing
