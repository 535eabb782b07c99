// Every reader's errors: file, line and message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "io/decimal.h"
#include "io/number.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "io/sha256.h"
#include "calib/spec.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "calib/output_kind.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

// ---- Reader errors: file, line and message --------------------------------

class ReaderErrors : public ::testing::Test {
 protected:
  TempDir dir;
  std::string Data(const std::string& body) { return dir.Write("d.csv", body); }
  void DataError(const std::string& body, int line, const std::string& text) {
    const std::string path = Data(body);
    ExpectError(
        [&] {
          DataReader r(path);
          DataRow row;
          while (r.Next(&row)) {
          }
        },
        path, line, text);
  }
  std::string Yaml(const std::string& body) { return dir.Write("f.yaml", body); }
};

TEST_F(ReaderErrors, CsvNonNumericField) {
  DataError("time_s,rate_deg_h\n0,1\n0.1,abc\n", 3, "column 'rate_deg_h': 'abc' is not a number");
}
TEST_F(ReaderErrors, CsvEmptyNumberField) {
  // An empty last field after a trailing comma is a field like any other.
  DataError("time_s,pulses\n0,\n0.1,2\n", 2, "column 'pulses': '' is not a number");
  DataError("time_s,rate_deg_h,temp_C\n0,1,\n", 2, "column 'temp_C': '' is not a number");
  DataError("time_s,rate_deg_h\n0,1\n,2\n", 3, "column 'time_s': '' is not a number");
}
TEST_F(ReaderErrors, CsvNanAndInf) {
  DataError("time_s,rate_deg_h\n0,1\n0.1,nan\n", 3, "column 'rate_deg_h': 'nan' is not finite");
  DataError("time_s,rate_deg_h,temp_C\n0,1,inf\n", 2, "column 'temp_C': 'inf' is not finite");
  DataError("time_s,rate_deg_h\n-inf,1\n", 2, "column 'time_s': '-inf' is not finite");
}
TEST_F(ReaderErrors, CsvTimeNotIncreasing) {
  DataError("time_s,rate_deg_h\n0,1\n0.1,1\n0.1,1\n", 4, "time_s 0.1 is not after the previous row's 0.1");
  DataError("time_s,rate_deg_h\n0,1\n# c\n-1,1\n", 4, "is not after");
}
TEST_F(ReaderErrors, CsvMissingOutputColumn) {
  DataError("time_s,temp_C\n0,1\n", 0, "no output column");
  DataError("t,rate_deg_h\n0,1\n", 0, "no 'time_s' column");
  DataError("time_s,rate_deg_h,rate_deg_s\n0,1,2\n", 0, "more than one output column");
}
TEST_F(ReaderErrors, CsvShortAndLongRows) {
  DataError("time_s,rate_deg_h,temp_C\n0,1,25\n0.1,2\n", 3, "row has 2 fields, the header has 3");
  DataError("time_s,rate_deg_h\n0,1,25\n", 2, "row has 3 fields, the header has 2");
}
TEST_F(ReaderErrors, CsvEmptyFileAndMissingFile) {
  DataError("", 0, "file is empty");
  DataError("# only a comment\n\n", 0, "file is empty");
  ExpectError([&] { DataReader r(dir.File("nope.csv")); }, dir.File("nope.csv"), 0, "cannot open file");
}
TEST_F(ReaderErrors, UnknownStationIdInData) {
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const std::string path = Data("time_s,station,rate_deg_h\n0,a,1\n0.1,a,1\n0.2,zz,1\n");
  CompensateOptions opt;
  opt.known_stations = {"a", "b"};
  ExpectError([&] { CompensateCsv(spec, path, dir.File("out.csv"), opt, ""); }, path, 4,
              "station 'zz' is not in the plan");
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.csv")));
}

const char* kPlanHead = "gyrocal_plan: 1\nsite: {latitude_deg: 10}\nsample_rate_hz: 100\nstations:\n";

TEST_F(ReaderErrors, PlanUnknownDirection) {
  const auto path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: upp, IRX: east}, duration_s: 60}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "station 'a' mount IRA: unknown direction 'upp'");
}
TEST_F(ReaderErrors, PlanParallelMount) {
  const auto path = Yaml(std::string(kPlanHead) +
                         "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n"
                         "  - id: b\n    mount: {IRA: north, IRY: south}\n    duration_s: 60\n");
  ExpectError([&] { ReadPlan(path); }, path, 7, "station 'b' mount: mount directions of IRA and IRY are not perpendicular");
}
TEST_F(ReaderErrors, PlanUnknownCaseAxisAndDuplicateIds) {
  auto path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRZ: up, IRX: east}, duration_s: 60}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "unknown case axis 'IRZ'");
  path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n"
                                       "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60}\n");
  ExpectError([&] { ReadPlan(path); }, path, 6, "duplicate station id 'a'");
}
TEST_F(ReaderErrors, PlanBadNumbers) {
  auto path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: .nan}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "'duration_s': '.nan' is not a number");
  path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: nan}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "is not finite");
  path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 0}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "'duration_s' must be positive");
  path = Yaml(std::string(kPlanHead) + "  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 60, rate: 3}\n");
  ExpectError([&] { ReadPlan(path); }, path, 5, "unknown key 'rate' in station 'a'");
}
TEST_F(ReaderErrors, NewerMajorVersion) {
  auto path = Yaml("gyrocal_spec: 2.0\nparameters: {}\n");
  ExpectError([&] { ReadSpec(path); }, path, 1, "gyrocal_spec version 2.0 is newer than this gyrocal reads");
  path = Yaml(std::string("gyrocal_plan: 3\n") + (kPlanHead + 16));
  ExpectError([&] { ReadPlan(path); }, path, 1, "gyrocal_plan version 3 is newer");
  path = Yaml("gyrocal_spec: 1.4\nparameters: {bias_deg_h: {value: 2}}\n");  // newer minor: read
  EXPECT_EQ(ReadSpec(path).Param("bias_deg_h").value, 2.0);
  path = Yaml("parameters: {}\n");
  ExpectError([&] { ReadSpec(path); }, path, 1, "missing 'gyrocal_spec'");
}
TEST_F(ReaderErrors, MalformedYaml) {
  const auto path = Yaml("gyrocal_spec: 1\nparameters:\n  bias_deg_h: {value: 6\n  eps_K_ppm: [\n");
  ExpectError([&] { ReadSpec(path); }, path, 4, "malformed YAML");
}
TEST_F(ReaderErrors, SpecUnknownKeyAndBadSigma) {
  auto path = Yaml("gyrocal_spec: 1\nparameters:\n  eps_K_ppm: {value: 1}\n  bias_deg_s: {value: 6}\n");
  ExpectError([&] { ReadSpec(path); }, path, 4, "unknown parameter 'bias_deg_s'");
  path = Yaml("gyrocal_spec: 1\nparameters:\n  bias_deg_h: {value: 6, sigma: -1}\n");
  ExpectError([&] { ReadSpec(path); }, path, 3, "'bias_deg_h.sigma' must not be negative");
  path = Yaml("gyrocal_spec: 1\nnoise:\n  N_deg_rt_h: {value: inf}\n");
  ExpectError([&] { ReadSpec(path); }, path, 3, "is not finite");
  path = Yaml("gyrocal_spec: 1\nparameters:\n  eps_K_nl2_ppm: {value: 3}\n");
  ExpectError([&] { ReadSpec(path); }, path, 3, "need 'full_scale_deg_s'");
}
TEST_F(ReaderErrors, InvalidUtf8InAString) {
  // Found by fuzzing: a spec is also written as JSON, which must be UTF-8.
  auto path = Yaml("gyrocal_spec: 1\ngyro: {model: \"a\xa3" "b\"}\n");
  ExpectError([&] { ReadSpec(path); }, path, 2, "'gyro.model' is not valid UTF-8");
  path = Yaml("gyrocal_spec: 1\nprovenance: {plan: \"\xc3\x28\"}\n");
  ExpectError([&] { ReadSpec(path); }, path, 2, "a value is not valid UTF-8");
  path = Yaml("gyrocal_spec: 1\ngyro: {model: \"caf\xc3\xa9 \xe2\x82\xac\"}\n");  // well-formed: kept
  EXPECT_EQ(ReadSpec(path).gyro_model, "caf\xc3\xa9 \xe2\x82\xac");
}

TEST_F(ReaderErrors, MissingAndEmptyYaml) {
  ExpectError([&] { ReadSpec(dir.File("none.yaml")); }, dir.File("none.yaml"), 0, "cannot open file");
  const auto path = Yaml("");
  ExpectError([&] { ReadPlan(path); }, path, 0, "file is empty");
}

}  // namespace
}  // namespace gyrocal
