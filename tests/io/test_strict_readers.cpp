// test_strict_readers: hostile input. Keys given twice, unknown sensors,
// numbers beyond what their meaning allows, limits no gyro can pass, unsafe
// station ids, plans too large to record, strings that must round-trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "calib/accept.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "calib/triad.h"
#include "io/calibration_io.h"
#include "io/csv.h"
#include "io/imu_io.h"
#include "io/limits_io.h"
#include "io/plan_io.h"
#include "io/rate_series.h"
#include "io/raw_log.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

// A plan of one station; `station_extra` lines go into the station (indented
// by four, from line 8), `top_extra` at the top level (line 4, moving the
// station down by its lines). The station starts at line 5.
std::string PlanText(const std::string& station_extra = "", const std::string& top_extra = "",
                     const std::string& rate = "100") {
  return "gyrocal_plan: 1\n"
         "site: {latitude_deg: 48}\n"
         "sample_rate_hz: " + rate + "\n" + top_extra +
         "stations:\n"
         "  - id: s1\n"
         "    mount: {IRA: up, IRX: east}\n"
         "    duration_s: 100\n" +
         station_extra;
}

// ---- 1. A key given twice ---------------------------------------------------

TEST(StrictReaders, PlanKeyGivenTwiceNamesBothLines) {
  TempDir dir;
  const std::string path = dir.Write("p.yaml", PlanText("", "sample_rate_hz: 200\n"));
  ExpectError([&] { ReadPlan(path); }, path, 4, "key 'sample_rate_hz' given twice (lines 3 and 4)");
}

TEST(StrictReaders, StationKeyGivenTwiceNamesBothLines) {
  TempDir dir;
  const std::string path = dir.Write("p.yaml", PlanText("    duration_s: 50\n"));
  ExpectError([&] { ReadPlan(path); }, path, 8, "key 'duration_s' given twice (lines 7 and 8)");
}

// A term fixed twice in a plan's fit.fix (the second value silently won),
// or fixed and freed: refused at the second naming, both places named.
TEST(StrictReaders, PlanTermGivenTwiceNamesBothLines) {
  TempDir dir;
  for (const std::string& fit : {std::string("fit: {fix: [theta_x_mrad=0.1,\n      theta_x_mrad=0.2]}\n"),
                                 std::string("fit: {fix: [theta_x_mrad=0.1],\n      free: [theta_x_mrad]}\n")}) {
    const std::string path = dir.Write("p.yaml", PlanText("", fit));
    try {
      ReadPlan(path);
      ADD_FAILURE() << fit;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(":5: 'fit."), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'theta_x_mrad' is given twice (" + path + ":4: 'fit.fix' and"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(StrictReaders, SpecParameterGivenTwiceNamesBothLines) {
  TempDir dir;
  const std::string path =
      dir.Write("s.yaml", "gyrocal_spec: 1\nparameters:\n  bias_deg_h: 1\n  eps_K_ppm: 3\n  bias_deg_h: 2\n");
  ExpectError([&] { ReadSpec(path); }, path, 5, "key 'bias_deg_h' given twice (lines 3 and 5)");
}

TEST(StrictReaders, JsonSpecKeyGivenTwiceIsRefused) {
  TempDir dir;
  const std::string path = dir.Write("s.json", "{\"gyrocal_spec\": 1,\n \"T_ref_C\": 25,\n \"T_ref_C\": 30}\n");
  ExpectError([&] { ReadSpec(path); }, path, 3, "key 'T_ref_C' given twice (lines 2 and 3)");
}

TEST(StrictReaders, LimitsAndTriadKeysGivenTwiceAreRefused) {
  TempDir dir;
  const std::string limits =
      dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 5}\n  bias_deg_h: {max_abs: 9}\n");
  ExpectError([&] { ReadLimits(limits); }, limits, 4, "key 'bias_deg_h' given twice (lines 3 and 4)");
  const std::string triad = dir.Write(
      "t.yaml",
      "gyrocal_spec: 1\nsensor: triad\naxes:\n  x: {parameters: {bias_deg_h: 1}}\n  y: {}\n  z: {}\n  x: {}\n");
  ExpectError([&] { ReadTriadSpec(triad); }, triad, 7, "key 'x' given twice (lines 4 and 7)");
}

TEST(StrictReaders, AnAliasIsNotAKeyGivenTwice) {
  TempDir dir;
  const std::string path = dir.Write(
      "s.yaml", "gyrocal_spec: 1\nparameters:\n  bias_deg_h: 1\nnotes_a: &n {who: lab, when: today}\nnotes_b: *n\n");
  EXPECT_EQ(ReadSpec(path).Param("bias_deg_h").value, 1.0);
}

// ---- 2. An unknown sensor ---------------------------------------------------

TEST(StrictReaders, SpecOfUnknownSensorIsNeverReadAsOneGyro) {
  TempDir dir;
  const std::string path = dir.Write(
      "q.yaml", "gyrocal_spec: 1\nsensor: quad\naxes:\n  x: {noise: {N_deg_rt_h: 0.1}}\n");
  const std::string want = "'sensor' is 'quad': not one of single, triad, imu";
  ExpectError([&] { ReadSpec(path); }, path, 2, want);
  ExpectError([&] { ReadCalibration(path); }, path, 2, want);
  ExpectError([&] { ReadTriadOrGyroSpec(path); }, path, 2, want);
  ExpectError([&] { ReadTriadSpec(path); }, path, 2, want);
}

TEST(StrictReaders, PlanOfUnknownSensorNamesIt) {
  TempDir dir;
  const std::string path = dir.Write("p.yaml", PlanText("", "sensor: quad\n"));
  ExpectError([&] { ReadPlan(path); }, path, 4, "'sensor' is 'quad': not one of single, triad, imu");
}

TEST(StrictReaders, SingleSpecRefusesAnImuSpec) {
  TempDir dir;
  const std::string path = dir.Write("i.yaml", "gyrocal_spec: 1\nsensor: imu\n");
  ExpectError([&] { ReadSpec(path); }, path, 2, "an IMU's spec (sensor: imu), where one gyro's spec is wanted");
}

// ---- 3. Numbers beyond what their meaning allows ---------------------------

TEST(StrictReaders, PlanNumbersOutsideTheirRangeNameKeyValueAndRange) {
  TempDir dir;
  struct Case {
    std::string station, top, rate;
    int line;
    std::string want;
  };
  const Case cases[] = {
      {"    table_rate_deg_s: 1e300\n", "", "100", 8,
       "station 's1' 'table_rate_deg_s' must lie in [-100000, 100000] deg/s, not '1e300'"},
      {"", "T_ref_C: 1e300\n", "100", 4, "'T_ref_C' must lie in [-273.15, 500] degC, not '1e300'"},
      {"", "", "1e9", 3, "'sample_rate_hz' must lie in (0, 1e+06] Hz, not '1e9'"},
      {"", "", "0", 3, "'sample_rate_hz' must be positive (in (0, 1e+06] Hz), not '0'"},
      {"    temp_C: -300\n", "", "100", 8, "station 's1' 'temp_C' must lie in [-273.15, 500] degC, not '-300'"},
      {"    settle_s: -1\n", "", "100", 8, "station 's1' 'settle_s' must not be negative (in [0, 1e+06] s), not '-1'"},
      {"    alpha0_deg: 1e9\n", "", "100", 8, "'alpha0_deg' must lie in [-100000, 100000] deg, not '1e9'"},
      {"    temp_ramp_C_per_min: 1e4\n", "", "100", 8, "'temp_ramp_C_per_min' must lie in [-200, 200] degC/min, not '1e4'"},
      {"    offset_from_table_axis_m: [0, 1e5, 0]\n", "", "100", 8, "'offset_from_table_axis_m' must lie in [-5, 5] m, not '1e5'"},
      // 100 mm written as m: 100 m off the axis at 300 deg/s is 280 g (it was taken).
      {"    offset_from_table_axis_m: [0, 100, 0]\n", "", "100", 8, "'offset_from_table_axis_m' must lie in [-5, 5] m, not '100'"},
      {"", "equipment: {tilt_mrad: 1e6}\n", "100", 4, "'equipment.tilt_mrad' must lie in [0, 100] mrad, not '1e6'"},
      {"", "equipment: {table_rate_ppm: -1}\n", "100", 4, "'equipment.table_rate_ppm' must not be negative (in [0, 100000] ppm), not '-1'"},
      {"", "S0_arcsec_per_pulse: -2\n", "100", 4, "'S0_arcsec_per_pulse' must be positive (in (0, 10000] arcsec), not '-2'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.want);
    const std::string path = dir.Write("p.yaml", PlanText(c.station, c.top, c.rate));
    ExpectError([&] { ReadPlan(path); }, path, c.line, c.want);
  }
  const std::string lat = dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 91}\nsample_rate_hz: 100\n"
                                              "stations:\n  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 10}\n");
  ExpectError([&] { ReadPlan(lat); }, lat, 2, "'site.latitude_deg' must lie in [-90, 90] deg, not '91'");
  EXPECT_NO_THROW(ReadPlan(dir.Write("p.yaml", PlanText())));
  const std::string big = dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 48}\nsample_rate_hz: 100\n"
                                              "stations:\n  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 1e12}\n");
  ExpectError([&] { ReadPlan(big); }, big, 0, "this plan holds 1e+14 samples, about 800 TB; more than --max-samples 2e+09");
  const std::string huge = dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 48}\nsample_rate_hz: 100\n"
                                               "stations:\n  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 1e300}\n");
  ExpectError([&] { ReadPlan(huge); }, huge, 5, "'duration_s' must lie in (0, 1e+15] s, not '1e300'");
}

TEST(StrictReaders, SpecNumbersOutsideTheirRangeAreRefused) {
  TempDir dir;
  struct Case {
    std::string body;
    int line;
    std::string want;
  };
  const Case cases[] = {
      {"T_ref_C: 1e300\n", 2, "'T_ref_C' must lie in [-273.15, 500] degC, not '1e300'"},
      {"parameters:\n  bias_deg_h: 1e300\n", 3, "'bias_deg_h' must lie in [-100000, 100000] deg/h, not '1e300'"},
      {"parameters:\n  theta_x_mrad: {value: 2000}\n", 3, "'theta_x_mrad.value' must lie in [-500, 500] mrad, not '2000'"},
      {"parameters:\n  eps_K_ppm: {value: 1, sigma: -1}\n", 3, "'eps_K_ppm.sigma' must not be negative (in [0, 5e+07] ppm), not '-1'"},
      {"noise:\n  N_deg_rt_h: -0.1\n", 3, "'N_deg_rt_h' must not be negative (in [0, 1000] deg/sqrt(h)), not '-0.1'"},
      {"noise:\n  B_deg_h: {value: 1, tau_range_s: [10, -1]}\n", 3, "'B_deg_h.tau_range_s' must not be negative (in [0, 1e+09] s), not '-1'"},
      {"full_scale_deg_s: 0\n", 2, "'full_scale_deg_s' must lie in [0.01, 100000] deg/s, not '0'"},
      {"parameters:\n  bias_deg_h: {undetermined: true, upper_bound: -3}\n", 3, "'bias_deg_h.upper_bound' must not be negative"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.want);
    const std::string path = dir.Write("s.yaml", "gyrocal_spec: 1\n" + c.body);
    ExpectError([&] { ReadSpec(path); }, path, c.line, c.want);
  }
}

TEST(StrictReaders, TriadMisalignmentOfTwoRadiansIsRefused) {
  TempDir dir;
  const std::string path = dir.Write(
      "t.yaml", "gyrocal_spec: 1\nsensor: triad\naxes:\n  x:\n    parameters:\n      ia_Y_mrad: 2000\n  y: {parameters: {}}\n  z: {parameters: {}}\n");
  ExpectError([&] { ReadTriadSpec(path); }, path, 6, "'ia_Y_mrad' must lie in [-500, 500] mrad, not '2000'");
  const std::string angle = dir.Write(
      "a.yaml", "gyrocal_spec: 1\nsensor: triad\naxes: {x: {}, y: {}, z: {}}\ninter_axis_angles_deg:\n  xy: 1e4\n");
  ExpectError([&] { ReadTriadSpec(angle); }, angle, 5, "'inter_axis_angles_deg.xy' must lie in [0, 180] deg, not '1e4'");
  const std::string tref = dir.Write("r.yaml", "gyrocal_spec: 1\nsensor: triad\nT_ref_C: 1e300\naxes: {x: {}, y: {}, z: {}}\n");
  ExpectError([&] { ReadTriadSpec(tref); }, tref, 3, "'T_ref_C' must lie in [-273.15, 500] degC, not '1e300'");
}

// A gyro's section damaged the ways a file is: its parameters lost beside
// the other gyros' (read as every term zero, then judged, exported and
// registered), a fourth gyro, and a number out of range inside one gyro
// (named by its own line and gyro: the reader once pointed at line 1).
TEST(StrictReaders, ATriadGyrosDamagedSectionIsNamedByGyroAndLine) {
  TempDir dir;
  const std::string head = "gyrocal_spec: 1\nsensor: triad\naxes:\n";
  const std::string lost = dir.Write("lost.yaml", head +
                                                      "  x:\n    full_scale_deg_s: 300\n"
                                                      "  y:\n    parameters: {bias_deg_h: 1}\n"
                                                      "  z:\n    parameters: {bias_deg_h: 2}\n");
  ExpectError([&] { ReadTriadSpec(lost); }, lost, 5, "gyro x has no 'parameters' while the other gyros have theirs");
  ExpectError([&] { ReadCalibration(lost); }, lost, 5, "the file is damaged or cut");
  const std::string fourth = dir.Write("w.yaml", head + "  x: {}\n  y: {}\n  z: {}\n  w: {}\n");
  ExpectError([&] { ReadTriadSpec(fourth); }, fourth, 7, "'axes' has an unknown gyro 'w'");
  const std::string scale = dir.Write("fs.yaml", head + "  x: {}\n  y: {}\n  z:\n    full_scale_deg_s: -300\n");
  ExpectError([&] { ReadTriadSpec(scale); }, scale, 7, "gyro z: 'full_scale_deg_s' must lie in");
  // The matrix is derived from the parameters: one edited by hand (a row
  // negated) was ignored; the derived one itself is read.
  const std::string axes = head + "  x: {}\n  y: {}\n  z: {}\nscale_misalignment_matrix:\n  - [1, 0, 0]\n";
  const std::string negated = dir.Write("m.yaml", axes + "  - [0, -1, 0]\n  - [0, 0, 1]\n");
  ExpectError([&] { ReadTriadSpec(negated); }, negated, 9,
              "'scale_misalignment_matrix' row y is not what gyro y's eps_K and ia angles give (-1 where they give 1)");
  EXPECT_NO_THROW(ReadTriadSpec(dir.Write("i.yaml", axes + "  - [0, 1, 0]\n  - [0, 0, 1]\n")));
  // A nominal of noise terms alone has no gyro's parameters: still read.
  const std::string noise = dir.Write("n.yaml", head + "  x: {noise: {N_deg_rt_h: 0.3}}\n  y: {}\n  z: {}\n");
  EXPECT_EQ(ReadTriadSpec(noise).axes[0].noise[kN_deg_rt_h].value, 0.3);
}

// An IMU plan's nominal scales are positive, as the IMU spec's are (one
// range): a negative one flipped the gyros, and the fit then blamed the
// log's still start.
TEST(StrictReaders, AnImuPlansNegativeNominalScaleIsRefused) {
  TempDir dir;
  const std::string head = "gyrocal_plan: 1\nsensor: imu\nprocedure: free_rotation\n"
                           "site: {latitude_deg: 48.1}\nsample_rate_hz: 100\n";
  const std::string rate = dir.Write("r.yaml", head + "nominal: {acc_counts_per_m_s2: 1670.7, rate_counts_per_deg_s: -16.4}\n");
  ExpectError([&] { ReadImuPlan(rate); }, rate, 6, "'nominal.rate_counts_per_deg_s' must be positive");
  const std::string acc = dir.Write("a.yaml", head + "nominal:\n  acc_counts_per_m_s2: 0\n");
  ExpectError([&] { ReadImuPlan(acc); }, acc, 7, "'nominal.acc_counts_per_m_s2' must be positive");
}

// The ranges hold every file the project ships (they are for slips, not
// for the edge of a real gyro's spread).
TEST(StrictReaders, ShippedPlansSpecsAndLimitsStillLoad) {
  namespace fs = std::filesystem;
  int plans = 0, specs = 0, limits = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/testplans")) {
    const std::string p = e.path().string();
    const std::string text = testing::ReadText(p);
    if (text.find("gyrocal_limits") != std::string::npos) {
      EXPECT_NO_THROW(ReadLimits(p)) << p;
      ++limits;
    } else if (text.find("sensor: imu") == std::string::npos) {
      EXPECT_NO_THROW(ReadPlan(p)) << p;
      ++plans;
    }
  }
  for (const auto& e : fs::directory_iterator(kSource + "/data/specs")) {
    EXPECT_NO_THROW(ReadTriadOrGyroSpec(e.path().string())) << e.path();
    ++specs;
  }
  EXPECT_GE(plans, 10);
  EXPECT_GE(specs, 3);
  EXPECT_GE(limits, 1);
}

// ---- 4. A limit no gyro can pass --------------------------------------------

TEST(StrictReaders, LimitThatCanNeverPassIsRefused) {
  TempDir dir;
  struct Case {
    std::string limit;
    std::string want;
  };
  const Case cases[] = {
      {"N_deg_rt_h: {max: 0}", "limit on 'N_deg_rt_h' (x <= 0): 'N_deg_rt_h' lies in [0, 1000] deg/sqrt(h), so no value can pass"},
      {"B_deg_h: {max: -0.6}", "limit on 'B_deg_h' (x <= -0.6): 'B_deg_h' lies in [0, 100000] deg/h"},
      {"nonlinearity_ppm: {max: 0}", "'nonlinearity_ppm' lies in [0, 1e+06] ppm, so no value can pass"},
      {"x.N_deg_rt_h: {max: 0}", "'x.N_deg_rt_h' lies in [0, 1000]"},
      {"bias_deg_h: {min: 5, max: 1}", "limit on 'bias_deg_h' (5 <= x <= 1): the interval is empty"},
      {"bias_deg_h: {max_abs: 0}", "limit on 'bias_deg_h' (|x| <= 0): the interval is empty"},
      {"bias_deg_h: {max_abs: -1}", "limit on 'bias_deg_h' (|x| <= -1): the interval is empty"},
      {"bias_deg_h: {range: [3, 3]}", "limit on 'bias_deg_h' (3 <= x <= 3): the interval is empty"},
      {"bias_deg_h: {max_abs: 1e300}", "limit on 'bias_deg_h' max_abs must lie in [-100000, 100000] deg/h, not '1e300'"},
      {"bias_deg_h: {max_abs: 1}\ndecision: {coverage_k: 1e6}", "'decision.coverage_k' must lie in (0, 10], not '1e6'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.limit);
    const std::string path = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  " + c.limit + "\n");
    const int line = c.limit.find("decision") != std::string::npos ? 4 : 3;
    ExpectError([&] { ReadLimits(path); }, path, line, c.want);
  }
  // Signed quantities may be bounded at or below zero; a noise term from 0 up.
  const std::string ok = dir.Write(
      "ok.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max: 0}\n  eps_K_ppm: {max: -5}\n  N_deg_rt_h: {min: -1, max: 0.1}\n");
  EXPECT_EQ(ReadLimits(ok).limits.size(), 3u);
}

// ---- 5. Plan stations -------------------------------------------------------

TEST(StrictReaders, MountNamingOneDirectionTwiceNamesTheStation) {
  TempDir dir;
  std::string text = PlanText();
  text.replace(text.find("{IRA: up, IRX: east}"), 20, "{IRA: up, IRX: up}");
  const std::string path = dir.Write("p.yaml", text);
  ExpectError([&] { ReadPlan(path); }, path, 6, "station 's1' mount");
  std::string twice = PlanText();
  twice.replace(twice.find("{IRA: up, IRX: east}"), 20, "{IRA: up, IRA: east}");
  const std::string path2 = dir.Write("p.yaml", twice);
  ExpectError([&] { ReadPlan(path2); }, path2, 6, "key 'IRA' given twice (lines 6 and 6)");
}

TEST(StrictReaders, StationIdOutsideTheSafeCharactersIsRefused) {
  TempDir dir;
  for (const std::string id : {"\"a,b\"", "\"x/y\"", "\"a b\"", "\"q\\\"\"", "\"t\\x01\"", "\"\""}) {
    SCOPED_TRACE(id);
    std::string text = PlanText();
    text.replace(text.find("id: s1"), 6, "id: " + id);
    const std::string path = dir.Write("p.yaml", text);
    ExpectError([&] { ReadPlan(path); }, path, 5, "an id may hold only letters, digits and _ - + . :");
  }
  std::string ok = PlanText();
  ok.replace(ok.find("id: s1"), 6, "id: \"Sf+1.a:b_c-D\"");
  EXPECT_EQ(ReadPlan(dir.Write("p.yaml", ok)).stations[0].id, "Sf+1.a:b_c-D");
  EXPECT_FALSE(IsSafeStationId(std::string(201, 'a')));
  EXPECT_TRUE(IsSafeStationId(std::string(200, 'a')));
}

// ---- 6. Data files ----------------------------------------------------------

TEST(StrictReaders, CsvWithByteOrderMarkIsRead) {
  TempDir dir;
  const std::string path = dir.Write("d.csv", "\xEF\xBB\xBFtime_s,rate_deg_s\n0,1.5\n0.01,2.5\n");
  DataReader r(path);
  EXPECT_EQ(r.columns().time, 0);
  DataRow row;
  ASSERT_TRUE(r.Next(&row));
  EXPECT_EQ(row.output, 1.5);
  ASSERT_TRUE(r.Next(&row));
  EXPECT_EQ(row.time_s, 0.01);
  // A BOM inside the file is data, not a mark: a header "\xEF\xBB\xBFtime_s"
  // on line 2 is not time_s.
  const std::string late = dir.Write("late.csv", "# c\n\xEF\xBB\xBFtime_s,rate_deg_s\n0,1\n");
  ExpectError([&] { DataReader bad(late); }, late, 0, "no 'time_s' column");
}

TEST(StrictReaders, RawLogWithByteOrderMarkIsRead) {
  TempDir dir;
  const std::string path = dir.Write("raw.csv", "\xEF\xBB\xBFtime_s,rate_deg_s\n0,1\n0.01,2\n0.02,3\n");
  const RawLog log = ScanRawLog(path, {}, LogSyntax());
  EXPECT_EQ(log.rows, 3);
}

// Without a plan (allan), whole-number times rising by 10 a sample are a
// 100 Hz gyro's milliseconds; a 1 Hz record with whole seconds is not.
TEST(StrictReaders, RateSeriesRefusesMillisecondsUnderTimeSeconds) {
  TempDir dir;
  std::string ms = "time_s,rate_deg_h\n", s1 = ms, fine = ms;
  for (int i = 0; i < 50; ++i) {
    ms += std::to_string(10 * i) + "," + std::to_string(i % 3) + "\n";
    s1 += std::to_string(i) + "," + std::to_string(i % 3) + "\n";
    fine += std::to_string(0.01 * i) + "," + std::to_string(i % 3) + "\n";
  }
  const std::string path = dir.Write("ms.csv", ms);
  ExpectError([&] { ReadRateSeries(path, std::nullopt, std::nullopt); }, path, 2,
              "time_s rises by 10 per sample, in whole numbers: milliseconds (a 100 Hz gyro) under a time_s header?");
  EXPECT_EQ(ReadRateSeries(dir.Write("s.csv", s1), std::nullopt, std::nullopt).tau0_s, 1.0);
  EXPECT_EQ(ReadRateSeries(dir.Write("f.csv", fine), std::nullopt, std::nullopt).tau0_s, 0.01);
}

// ---- 7. Plan size -----------------------------------------------------------

TEST(StrictReaders, PlanTooLargeToRecordNamesStationAndEstimate) {
  TempDir dir;
  const std::string path = dir.Write(
      "p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 48}\nsample_rate_hz: 1e6\nstations:\n"
                "  - {id: short, mount: {IRA: up, IRX: east}, duration_s: 10}\n"
                "  - {id: long, mount: {IRA: up, IRX: east}, duration_s: 1e7}\n");
  ExpectError([&] { ReadPlan(path); }, path, 0,
              "this plan holds 1e+13 samples, about 80 TB; more than --max-samples 2e+09 (the largest station, "
              "'long', holds 1e+13)");
  const Plan p = ReadPlan(path, 1e14);
  const PlanSize size = EstimatePlanSize(p);
  EXPECT_EQ(size.total_samples, 1e7 + 1e13);
  EXPECT_EQ(size.largest_station, "long");
  EXPECT_EQ(size.Bytes(), 8 * (1e7 + 1e13));
  EXPECT_NO_THROW(CheckPlanSize(p, 1.1e13));
  EXPECT_THROW(CheckPlanSize(p, 1e13), Error);
}

// ---- 8. Strings written and read back ---------------------------------------

// Every string a spec or plan carries (model, serial, notes, paths, the
// command line) reads back as written, in YAML and in JSON.
std::vector<std::string> HostileStrings() {
  return {std::string("a\nb\rc\"d'e%f;g#h: i\\j ") + '\0' + "k\t- [x] {y} &z *w !v |u >t @s `r",
          " lead", "trail ", "- x", "yes", "null", "~", "0x1F", "1e5", ".inf", "nan", "true", "",
          "\xC3\xA9t\xC3\xA9", "a #b", "key: value", "%YAML 1.2", "---", "..."};
}

Spec SpecWithStrings(const std::string& s) {
  Spec spec;
  spec.gyro_model = s;
  spec.gyro_serial = "S/N " + s;
  spec.parameters[0].value = 1.25;
  spec.parameters[0].note = s;
  ProvenanceSection p;
  p.plan = s;
  p.data.push_back({s + ".csv", "ab", 3, std::nullopt});
  p.command = "gyrocal fit --plan '" + s + "'";
  p.data_edits = {s};
  spec.provenance = p;
  return spec;
}

void ExpectSameStrings(const Spec& back, const std::string& s, const std::string& text) {
  EXPECT_EQ(back.gyro_model, s) << text.substr(0, 300);
  EXPECT_EQ(back.gyro_serial, "S/N " + s);
  EXPECT_EQ(back.parameters[0].note, s);
  EXPECT_EQ(back.parameters[0].value, 1.25);
  ASSERT_TRUE(back.provenance);
  EXPECT_EQ(back.provenance->plan, s);
  ASSERT_EQ(back.provenance->data.size(), 1u);
  EXPECT_EQ(back.provenance->data[0].file, s + ".csv");
  EXPECT_EQ(back.provenance->command, "gyrocal fit --plan '" + s + "'");
  EXPECT_EQ(back.provenance->data_edits, std::vector<std::string>{s});
}

TEST(StrictReaders, SpecStringsRoundTripExactly) {
  TempDir dir;
  for (const std::string& s : HostileStrings()) {
    SCOPED_TRACE(QuotedField(s));
    const Spec spec = SpecWithStrings(s);
    for (const SpecFormat f : {SpecFormat::kYaml, SpecFormat::kJson}) {
      const std::string path = dir.File(f == SpecFormat::kYaml ? "s.yaml" : "s.json");
      WriteSpec(spec, path, f);
      ExpectSameStrings(ReadSpec(path), s, testing::ReadText(path));
      const std::string tpath = dir.File(f == SpecFormat::kYaml ? "t.yaml" : "t.json");
      WriteTriadSpec(SameGyroTriad(spec), tpath, f);
      const TriadSpec t = ReadTriadSpec(tpath);
      EXPECT_EQ(t.gyro_model, s);
      ExpectSameStrings(t.axes[2], s, testing::ReadText(tpath));
    }
  }
}

TEST(StrictReaders, MegabyteNameRoundTrips) {
  TempDir dir;
  Spec spec;
  spec.gyro_model = std::string(1 << 20, 'n') + ": #x";
  for (const SpecFormat f : {SpecFormat::kYaml, SpecFormat::kJson}) {
    const std::string path = dir.File(f == SpecFormat::kYaml ? "s.yaml" : "s.json");
    WriteSpec(spec, path, f);
    EXPECT_EQ(ReadSpec(path).gyro_model, spec.gyro_model);
  }
}

TEST(StrictReaders, PlanNameAndIdsRoundTrip) {
  TempDir dir;
  for (const std::string& s : HostileStrings()) {
    SCOPED_TRACE(QuotedField(s));
    Plan plan = ReadPlan(dir.Write("p.yaml", PlanText()));
    plan.name = s;
    const std::string path = dir.File("w.yaml");
    WritePlan(plan, path);
    const Plan back = ReadPlan(path);
    EXPECT_EQ(back.name, s);
    EXPECT_EQ(back.stations[0].id, "s1");
  }
}

TEST(StrictReaders, SpecWithNanIsNeverWritten) {
  TempDir dir;
  Spec spec;
  spec.parameters[1].value = 2;
  spec.parameters[1].sigma = std::numeric_limits<double>::quiet_NaN();
  const std::string path = dir.File("s.yaml");
  ExpectError([&] { WriteSpec(spec, path, SpecFormat::kYaml); }, path, 0, "parameters.bias_deg_h.sigma is nan");
  EXPECT_FALSE(std::filesystem::exists(path));
  TriadSpec t = SameGyroTriad(spec);
  t.axes[2].noise[kN_deg_rt_h].value = INFINITY;
  const std::string tpath = dir.File("t.yaml");
  ExpectError([&] { WriteTriadSpec(t, tpath, SpecFormat::kJson); }, tpath, 0, "is nan");
  EXPECT_FALSE(std::filesystem::exists(tpath));
  EXPECT_THROW(SpecToText(spec, SpecFormat::kJson), Error);
}

}  // namespace
}  // namespace gyrocal
