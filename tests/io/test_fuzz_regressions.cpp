// Replays every input the fuzzers once crashed on (tests/fuzz_regressions/)
// and the seed corpora (fuzz/corpus/) through the same reader harness: each
// must end in a result or a gyrocal::Error, nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "harness.h"  // fuzz/

namespace gyrocal {
namespace {

using Reader = void (*)(const uint8_t*, size_t);

int Replay(const std::string& kind, Reader read) {
  int n = 0;
  for (const std::string base : {"/tests/fuzz_regressions/", "/fuzz/corpus/"}) {
    const std::filesystem::path dir = std::string(GYROCAL_SOURCE_DIR) + base + kind;
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename() == ".gitkeep") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      SCOPED_TRACE(e.path().string());
      read(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegressions, Csv) { EXPECT_GT(Replay("csv", fuzz::ReadCsvBytes), 0); }
TEST(FuzzRegressions, Plan) { EXPECT_GT(Replay("plan", fuzz::ReadPlanBytes), 0); }
TEST(FuzzRegressions, Spec) { EXPECT_GT(Replay("spec", fuzz::ReadSpecBytes), 0); }
TEST(FuzzRegressions, Limits) { EXPECT_GT(Replay("limits", fuzz::ReadLimitsBytes), 0); }
TEST(FuzzRegressions, RawLog) { EXPECT_GT(Replay("raw_log", fuzz::ReadRawLogBytes), 0); }
TEST(FuzzRegressions, TriadLog) { EXPECT_GT(Replay("triad_log", fuzz::ReadTriadLogBytes), 0); }
TEST(FuzzRegressions, ImuLog) { EXPECT_GT(Replay("imu_log", fuzz::ReadImuLogBytes), 0); }
TEST(FuzzRegressions, Export) { EXPECT_GT(Replay("export", fuzz::ExportSpecBytes), 0); }

}  // namespace
}  // namespace gyrocal
