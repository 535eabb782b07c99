// Tests of io/log_import and io/raw_log on logs made the way a rate-table
// controller or a DAQ writes them: its own delimiter, header names and time
// unit, a table counting the other way, a pre-roll, ramps between plateaus,
// stops, holds from 0.6 to 1.9 times the plan's, timestamp jitter, dropped
// samples, an encoder angle that wraps, one file per position.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <sstream>

#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/fit.h"
#include "io/log_import.h"
#include "io/number.h"
#include "io/observations_io.h"
#include "io/plan_io.h"
#include "io/raw_log.h"
#include "io/sha256.h"
#include "io/spec_io.h"
#include "fit_fixtures.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;

struct LogStyle {
  char delimiter = ';';
  double time_unit_s = 1e-3;  // ms
  bool table_negated = true;  // the controller counts the other way
  bool angle = false;         // an encoder angle (wrapping at 360) instead of a rate
  bool table_column = true;
  double jitter_s = 2e-4;
  double drop_probability = 3e-4;
};

// A controller's log of `plan` run with the given hold factors: 20 s of
// pre-roll at rest, a 2 s ramp into each plateau, a stop (5 s at rest)
// after every third station, 15 s of post-roll. The gyro's output during
// ramps and stops is the model's at that table rate; on plateaus it is the
// simulator's (noise on).
std::string ControllerLog(const Spec& gyro, const Plan& plan, const std::vector<double>& hold, const LogStyle& style,
                          int* rows_out = nullptr) {
  Plan actual = plan;
  actual.stations.clear();
  for (size_t i = 0; i < plan.stations.size(); ++i) {
    Station st = plan.stations[i];
    st.duration_s *= hold[i % hold.size()];
    actual.Append(st);
  }
  std::vector<std::vector<double>> plateau(actual.stations.size());
  SimulateOptions sim;
  sim.seed = 9;
  sim.output = OutputKind::kRateDegS;
  SimulateRun(gyro, actual, sim, [&](int64_t, size_t si, double, double value, double) { plateau[si].push_back(value); });
  const double d = style.delimiter;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-style.jitter_s, style.jitter_s), u(0, 1);
  std::normal_distribution<double> encoder(0, 0.002);
  std::ostringstream out;
  out.precision(12);
  const std::string sep(1, static_cast<char>(d));
  out << "# controller log, exported as it is\n";
  out << "Timestamp [ms]" << sep << "Gyro Z [deg/s]";
  if (style.table_column) out << sep << (style.angle ? "Table Angle [deg]" : "Table Rate [deg/s]");
  out << sep << "Temp [degC]\n";
  double t = 1000.0, angle = 0;
  const double dt = 1.0 / plan.sample_rate_hz;
  int rows = 0;
  auto emit = [&](double table_deg_s, double gyro_deg_s) {
    angle = std::fmod(angle + table_deg_s * dt + 360.0, 360.0);
    t += dt;
    if (u(rng) < style.drop_probability) return;  // the DAQ dropped it
    out << (t + jitter(rng)) / style.time_unit_s << sep << gyro_deg_s;
    const double sign = style.table_negated ? -1.0 : 1.0;
    if (style.table_column) out << sep << (style.angle ? sign * angle : sign * (table_deg_s + encoder(rng)));
    out << sep << 25.0 + 0.01 * std::sin(t) << "\n";
    ++rows;
  };
  // The model's output at a table rate (bias 6, eps_K 2000, Earth up),
  // with the gyro's white noise, off the plateaus.
  std::normal_distribution<double> white(0, units::WhiteSampleSigma_deg_h(gyro.Noise(kN_deg_rt_h), plan.sample_rate_hz));
  auto model = [&](double rate_deg_s) {
    return units::DegHToDegS((units::DegSToDegH(rate_deg_s) - 6.636 + 6.0) / 1.002 + white(rng));
  };
  for (int i = 0; i < 2000; ++i) emit(0.0, model(0.0));
  double prev = 0;
  for (size_t si = 0; si < actual.stations.size(); ++si) {
    const double rate = actual.stations[si].table_rate_deg_s;
    for (int i = 1; i <= 200; ++i) emit(prev + (rate - prev) * i / 200.0, model(prev + (rate - prev) * i / 200.0));
    for (double v : plateau[si]) emit(rate, v);
    prev = rate;
    if (si % 3 == 2) {
      for (int i = 1; i <= 200; ++i) emit(prev * (1 - i / 200.0), model(prev * (1 - i / 200.0)));
      for (int i = 0; i < 500; ++i) emit(0.0, model(0.0));
      prev = 0;
    }
  }
  for (int i = 0; i < 1500; ++i) emit(prev, model(prev));
  if (rows_out) *rows_out = rows;
  return out.str();
}

const char* kColumns =
    "time_ms=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],table_rate_deg_s=-Table Rate [deg/s],temp_C=Temp [degC]";

// The fitted eps_K of a canonical CSV over the plan. (The plan does not
// determine the misalignment: it is held at the nominal's.)
double FittedEpsK(const Plan& plan, const std::string& csv_path, const Spec& nominal) {
  const FitResult f = testing::FitFile(plan, csv_path, &nominal);
  EXPECT_TRUE(f.converged) << f.solver_report;
  return testing::FittedValue(f, "eps_K_ppm");
}

TEST(LogImport, ControllerLogWithRampsStopsDropsAndOtherHolds) {
  TempDir dir;
  Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  gyro.Param("theta_x_mrad").value = gyro.Param("theta_y_mrad").value = 0;  // eps_K about IA is about IRA
  const Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  const std::vector<double> holds = {1.5, 0.7, 1.0, 1.9, 0.6};
  const std::string log = dir.Write("controller.csv", ControllerLog(gyro, plan, holds, LogStyle{}));
  const ImportResult r = ImportLogs(plan, {log}, ParseColumnMap(kColumns), 0);
  ASSERT_EQ(r.stations.size(), plan.stations.size());
  EXPECT_EQ(r.logs[0].delimiter, ';');
  for (size_t k = 0; k < r.stations.size(); ++k) {
    const ImportedStation& s = r.stations[k];
    const Station& st = plan.stations[s.station];
    EXPECT_EQ(s.station, static_cast<int>(k));
    // The measured rate (sign taken off) is the station's, so no ramp or
    // stop sample is inside; the span is the station's own hold.
    EXPECT_NEAR(s.table_rate_deg_s, st.table_rate_deg_s, 2e-3) << st.id;
    const double held_s = s.t_end_s - s.t_start_s, planned_s = st.duration_s * holds[k % holds.size()];
    if (st.table_rate_deg_s != 0) {  // the last station at rest runs on into the post-roll
      EXPECT_NEAR(held_s, planned_s, 1.0) << st.id;
    }
    EXPECT_GE(s.t_start_s, 1020.0) << st.id;  // after the pre-roll
  }
  // The canonical file fits as the simulated stations would: eps_K true.
  const std::string text = CanonicalCsv(plan, r, "");
  const std::string canonical = dir.Write("canonical.csv", text);
  // Written in pieces of 1 kB on two threads, it is the same text.
  std::string in_pieces;
  WriteCanonicalCsv(plan, r, "", [&](std::string_view piece) { in_pieces += piece; }, 1024);
  EXPECT_TRUE(in_pieces == text);
  // A write that fails midway stops the formatting threads, and its error
  // comes out (no hang, no other error in its place).
  int pieces = 0;
  ExpectError(
      [&] {
        WriteCanonicalCsv(plan, r, "", [&](std::string_view) {
          if (++pieces == 7) throw Error("disk full");
        }, 1024);
      },
      "", 0, "disk full");
  EXPECT_EQ(pieces, 7);
  // The import record comes first: the log, its SHA-256 and rows, the map.
  const std::string record_line = text.substr(2, text.find('\n') - 2);
  const std::optional<ImportRecord> record = ImportRecordFromComment(record_line);
  ASSERT_TRUE(record) << record_line;
  ASSERT_EQ(record->raw.size(), 1u);
  EXPECT_EQ(record->raw[0].sha256, Sha256OfFile(log));
  EXPECT_EQ(record->raw[0].rows, r.logs[0].rows);
  EXPECT_EQ(record->columns, kColumns);
  EXPECT_FALSE(record->output_scale);
  EXPECT_EQ(record->syntax, "delimiter ';', decimal '.', header on line 2");
  EXPECT_EQ(text.substr(text.find('\n') + 1, 50), "time_s,station,rate_deg_s,temp_C,table_rate_deg_s\n");
  EXPECT_NEAR(FittedEpsK(plan, canonical, gyro), 2000.0, 4 * 3.7);
}

TEST(LogImport, EncoderAngleThatWrapsTabsAndMicroseconds) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  plan.stations.resize(6);  // +/-1, +/-10, +/-50 deg/s: the angle wraps many times
  LogStyle style;
  style.delimiter = '\t';
  style.time_unit_s = 1e-6;
  style.angle = true;
  style.table_negated = false;
  style.drop_probability = 0;
  std::string text = ControllerLog(gyro, plan, {1.0}, style);
  // The same log, its time column in microseconds under another name.
  const std::string log = dir.Write("encoder.tsv", text);
  const ImportResult r = ImportLogs(
      plan, {log},
      ParseColumnMap("time_us=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],table_angle_deg=Table Angle [deg],"
                     "temp_C=Temp [degC]"),
      0);
  EXPECT_EQ(r.logs[0].delimiter, '\t');
  ASSERT_EQ(r.stations.size(), 6u);
  for (const ImportedStation& s : r.stations)
    EXPECT_NEAR(s.table_rate_deg_s, plan.stations[s.station].table_rate_deg_s, 1e-6 + 1e-6 * std::abs(s.table_rate_deg_s))
        << plan.stations[s.station].id;
}

TEST(LogImport, OneFilePerPositionWithoutAnEncoder) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  Plan plan = ReadPlan(kSource + "/testplans/six_position.yaml");
  for (Station& st : plan.stations) st.duration_s = 60;
  Plan timed;
  timed = plan;
  timed.stations.clear();
  for (const Station& st : plan.stations) timed.Append(st);
  std::vector<std::string> files;
  LogStyle style;
  style.table_column = false;
  for (size_t si = 0; si < timed.stations.size(); ++si) {
    Plan one = timed;
    one.stations = {timed.stations[si]};
    one.stations[0].first_sample = 0;
    files.push_back(dir.Write("pos" + std::to_string(si) + ".csv", ControllerLog(gyro, one, {1.0}, style)));
  }
  const ImportResult r = ImportLogs(
      timed, files, ParseColumnMap("time_ms=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],temp_C=Temp [degC]"), 0);
  ASSERT_EQ(r.stations.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(r.stations[k].station, static_cast<int>(k));
    EXPECT_EQ(r.stations[k].log, k);
    EXPECT_GT(r.stations[k].t_end_s - r.stations[k].t_start_s, 55.0);
  }
  // Each log's clock starts at 1000 s again: the later ones are moved on.
  EXPECT_EQ(r.time_offset_s[0], 0.0);
  EXPECT_GT(r.time_offset_s[1], 0.0);
  const std::string canonical = dir.Write("six.csv", CanonicalCsv(timed, r, ""));
  EXPECT_NO_THROW(ReadObservations(timed, canonical, ObservationOptions{}));
}

TEST(LogImport, AMissingStationIsNamedWithThePlateausFound) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  Plan shorter = plan;
  shorter.stations.resize(4);  // the log stops after sf-10
  const std::string log = dir.Write("short.csv", ControllerLog(gyro, shorter, {1.0}, LogStyle{}));
  ExpectError([&] { ImportLogs(plan, {log}, ParseColumnMap(kColumns), 0); }, log, 0,
              "station 'sf+50' (50 deg/s for 60 s) is not in the logs; plateaus found:\n  " + log + ": ");
  try {
    ImportLogs(plan, {log}, ParseColumnMap(kColumns), 0);
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mean -10 deg/s (sf-10)"), std::string::npos) << what;  // each plateau, with its station
  }
}

// The controller counts the other way and --columns does not say so: the
// error names the sign.
TEST(LogImport, ATableCountingTheOtherWayIsNamed) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  plan.stations.resize(4);
  const std::string log = dir.Write("flipped.csv", ControllerLog(gyro, plan, {1.0}, LogStyle{}));
  ExpectError(
      [&] {
        ImportLogs(plan, {log},
                   ParseColumnMap("time_ms=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],table_rate_deg_s=Table Rate "
                                  "[deg/s],temp_C=Temp [degC]"),
                   0);
      },
      log, 0, "a table counting the other way? use -NAME in --columns (sign)");
}

// Two logs, the rates' with its table counting the other way and the drift
// station's at rest: the rates' log is named, with the sign hint.
TEST(LogImport, ATableCountingTheOtherWayIsBlamedOnItsOwnLog) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  Plan rates = plan, rest = plan;
  rates.stations.pop_back();  // sf+1 .. sf-400
  rest.stations = {plan.stations.back()};  // sf0
  rest.stations[0].first_sample = 0;
  const std::string rates_log = dir.Write("rates.csv", ControllerLog(gyro, rates, {1.0}, LogStyle{}));
  const std::string rest_log = dir.Write("drift.csv", ControllerLog(gyro, rest, {1.0}, LogStyle{}));
  ExpectError(
      [&] {
        ImportLogs(plan, {rates_log, rest_log},
                   ParseColumnMap("time_ms=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],table_rate_deg_s=Table Rate "
                                  "[deg/s],temp_C=Temp [degC]"),
                   0);
      },
      rates_log, 0, "a table counting the other way? use -NAME in --columns (sign)");
}

// Raw counts of a 16-bit ADC, zero at 32768 and 6258 counts per rad/s, read
// as rate_deg_s; a preamble before the header, found or skipped by count.
TEST(LogImport, CountsWithAZeroAreScaledToTheCanonicalUnit) {
  TempDir dir;
  const std::string log = dir.Write("adc.txt",
                                    "DAQ export v2\nchannel 3: gyro\n\nTime [s]\tGyro [counts]\tTemp\n"
                                    "0\t32768\t25\n0.01\t39026\t25\n0.02\t26510\t25\n");
  std::vector<ColumnMapping> mapping = ParseColumnMap("time_s=Time [s],rate_deg_s=Gyro [counts],temp_C=Temp");
  ApplyScales({"rate=6258:counts/(rad/s):32768"}, &mapping);
  EXPECT_TRUE(HasScale(mapping));
  for (int skip : {-1, 3}) {
    LogSyntax syntax;
    syntax.skip_lines = skip;
    RawLogReader reader(log, mapping, syntax);
    EXPECT_EQ(reader.header_line(), 4);
    RawSample x;
    const double expected_deg_s[] = {0.0, 180.0 / M_PI, -180.0 / M_PI};  // +-6258 counts: +-1 rad/s
    for (double e : expected_deg_s) {
      ASSERT_TRUE(reader.Next(&x));
      EXPECT_NEAR(x.output, e, 1e-12);
      EXPECT_EQ(x.temp_C, 25.0);
    }
    EXPECT_FALSE(reader.Next(&x));
  }
  // Skipping one line too few reads the preamble's last line as the header.
  LogSyntax short_skip;
  short_skip.skip_lines = 1;
  ExpectError([&] { RawLogReader(log, mapping, short_skip); }, log, 2, "no column 'Time [s]'");
  // A deg/h output column takes the same scale in its own unit.
  std::vector<ColumnMapping> in_deg_h = ParseColumnMap("time_s=Time [s],rate_deg_h=Gyro [counts]");
  ApplyScales({"rate=6258:counts/(rad/s):32768"}, &in_deg_h);
  RawLogReader reader(log, in_deg_h, LogSyntax{});
  RawSample x;
  ASSERT_TRUE(reader.Next(&x) && reader.Next(&x));
  EXPECT_NEAR(x.output, 3600 * 180.0 / M_PI, 1e-8);
}

TEST(LogImport, ColumnsTheHeaderLacksAreListedWithTheDelimiter) {
  TempDir dir;
  const std::string log = dir.Write("l.csv", "Time;Gyro;Temp\n0;1;25\n0.01;1;25\n");
  ExpectError([&] { RawLogReader(log, {}, 0); }, log, 1,
              "no time column (time_s, time_ms, time_us or time_ns) in the header; found 'Time', 'Gyro', 'Temp' "
              "with delimiter ';'");
  ExpectError([&] { RawLogReader(log, ParseColumnMap("time_s=Time,rate_deg_s=Gyro Z"), 0); }, log, 1,
              "no column 'Gyro Z' (mapped to rate_deg_s)");
  RawLogReader ok(log, ParseColumnMap("time_s=Time,rate_deg_h=-Gyro,temp_C=Temp"), 0);
  EXPECT_EQ(ok.output_kind(), OutputKind::kRateDegH);
  RawSample s;
  ASSERT_TRUE(ok.Next(&s));
  ASSERT_TRUE(ok.Next(&s));
  EXPECT_EQ(s.output, -1.0);  // negated
  EXPECT_EQ(s.time_s, 0.01);
  EXPECT_EQ(s.line, 3);
  EXPECT_FALSE(ok.Next(&s));
  ExpectError([&] { ParseColumnMap("temperature=Temp"); }, "", 0, "'temperature' is not a gyrocal column");
}

// A long log is scanned as two halves at once: the same rows, drops,
// sums and station names as one pass, and an error in the second half
// names its line in the whole file.
TEST(LogImport, ALogScannedInTwoHalvesIsTheLogScannedWhole) {
  TempDir dir;
  const Spec gyro = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  plan.stations.resize(4);
  std::string text = ControllerLog(gyro, plan, {1.0}, LogStyle{});
  const std::string log = dir.Write("log.csv", text);
  const auto mapping = ParseColumnMap(kColumns);
  const RawLog whole = ScanRawLog(log, mapping, 0), halves = ScanRawLog(log, mapping, 0, 0);
  ASSERT_EQ(whole.rows, halves.rows);
  const auto totals = [](const RawLog& l) {
    std::array<double, 4> t{};
    for (size_t i = 0; i < l.blocks.size(); ++i) {
      const LogBlock& b = l.blocks[i];
      t[0] += double(b.samples);
      t[1] += double(b.missing_inside + b.missing_before);
      t[2] += b.sum_output;
      t[3] += b.sum_table_rate_deg_s;
      if (i > 0) {
        EXPECT_EQ(b.first_row, l.blocks[i - 1].first_row + l.blocks[i - 1].samples);
      }
    }
    return t;
  };
  const auto a = totals(whole), b = totals(halves);
  EXPECT_EQ(a[0], double(whole.rows));
  EXPECT_EQ(a[0], b[0]);
  EXPECT_GT(a[1], 0.0);  // the log drops samples
  EXPECT_EQ(a[1], b[1]);
  EXPECT_NEAR(a[2], b[2], 1e-9 * std::abs(a[2]) + 1e-9);
  EXPECT_NEAR(a[3], b[3], 1e-9 * std::abs(a[3]) + 1e-9);
  EXPECT_EQ(whole.blocks.back().t_last_s, halves.blocks.back().t_last_s);
  // A bad field three quarters in: line 1 is the comment, 2 the header.
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  const size_t bad = lines.size() * 3 / 4;
  const size_t gyro_field = lines[bad].find(';') + 1;
  lines[bad] = lines[bad].substr(0, gyro_field) + "x" + lines[bad].substr(lines[bad].find(';', gyro_field));
  std::string broken;
  for (const auto& l : lines) broken += l + "\n";
  const std::string bad_log = dir.Write("bad.csv", broken);
  for (int64_t from : {int64_t{0}, int64_t{1} << 40})
    ExpectError([&] { ScanRawLog(bad_log, mapping, 0, from); }, bad_log, static_cast<int>(bad + 1),
                "column 'Gyro Z [deg/s]': 'x' is not a finite number");
}

// Rows of every shape a log holds, interleaved over more than the
// reader's 1 MiB buffer (so rows straddle its refills): plain, blanks and
// quotes around fields, a '+', an exponent, CRLF, an extra column, a
// comment or blank line before, a 21-digit field; a padding column of 0 to
// 89 bytes before the numbers moves them across the reader's 64-byte
// looks at a row. Each value must be
// strtod's of its text (time in ms divided by 1e3), each line its own, and
// the texts read back as written; with ';' and with tabs.
TEST(LogImport, EveryRowShapeReadsAsItsText) {
  TempDir dir;
  for (const char d : {';', '\t'}) {
    const std::string sep(1, d);
    std::string text = "Timestamp [ms]" + sep + "Pad" + sep + "Gyro" + sep + "Table" + sep + "Temp\n";
    struct Row {
      std::string time, gyro, table, temp;
      int64_t line;
    };
    std::vector<Row> rows;
    int64_t line = 1;
    char buf[64];
    for (int i = 0; i < 40000; ++i) {
      Row r;
      std::snprintf(buf, sizeof buf, "%d.%03d", 1000 + i, (i * 7) % 1000);
      r.time = buf;
      std::snprintf(buf, sizeof buf, "%.7f", std::sin(0.01 * i) * 3.0);
      r.gyro = buf;
      std::snprintf(buf, sizeof buf, "%.6f", -0.5 * i);
      r.table = buf;
      std::snprintf(buf, sizeof buf, "%.3f", 25.0 + 0.001 * (i % 97));
      r.temp = buf;
      std::string f[4] = {r.time, r.gyro, r.table, r.temp}, end = "\n", extra;
      switch (i % 10) {
        case 1: for (auto& x : f) x = "  " + x + " "; break;
        case 2: for (auto& x : f) x = "\"" + x + "\""; break;
        case 3: r.gyro = "+" + r.gyro.substr(r.gyro[0] == '-' ? 1 : 0); f[1] = r.gyro; break;
        case 4: std::snprintf(buf, sizeof buf, "%.6e", std::cos(0.01 * i)); f[1] = r.gyro = buf; break;
        case 5: end = "\r\n"; break;
        case 6: extra = sep + "extra"; break;
        case 7: text += "# a note from the operator\n", ++line; break;
        case 8: text += "\n", ++line; break;
        case 9: f[1] = r.gyro = "0.12345678901234567891"; break;
      }
      text += f[0] + sep + std::string((i * 37) % 90, 'x') + sep + f[1] + sep + f[2] + sep + f[3] + extra + end;
      r.line = ++line;
      rows.push_back(r);
    }
    const std::string log = dir.Write(d == ';' ? "semicolon.csv" : "tab.csv", text);
    const auto mapping = ParseColumnMap("time_ms=Timestamp [ms],rate_deg_s=Gyro,table_rate_deg_s=-Table,temp_C=Temp");
    RawLogReader values(log, mapping, 0), texts(log, mapping, 0, RawRead::kTexts);
    RawSample s, t;
    RawTexts f;
    for (const Row& r : rows) {
      ASSERT_TRUE(values.Next(&s));
      ASSERT_TRUE(texts.Next(&t, &f));
      ASSERT_EQ(s.line, r.line) << r.time;
      ASSERT_EQ(t.line, r.line);
      EXPECT_EQ(s.time_s, std::strtod(r.time.c_str(), nullptr) / 1e3) << r.line;
      EXPECT_EQ(s.output, std::strtod(r.gyro.c_str(), nullptr)) << r.line;
      EXPECT_EQ(s.table_rate_deg_s, -std::strtod(r.table.c_str(), nullptr)) << r.line;
      EXPECT_EQ(s.temp_C, std::strtod(r.temp.c_str(), nullptr)) << r.line;
      EXPECT_EQ(f.time.text, r.time);
      EXPECT_EQ(f.output.text, r.gyro);
      EXPECT_EQ(f.table_rate_deg_s.text, r.table);
      EXPECT_TRUE(f.table_rate_deg_s.negate);
      EXPECT_EQ(f.temp_C.text, r.temp);
    }
    EXPECT_FALSE(values.Next(&s));
    EXPECT_FALSE(texts.Next(&t, &f));
    // A time repeated far past the first rows is named at its line.
    const Row& a = rows[20000];
    size_t cut = 0;
    for (int64_t k = 0; k < a.line; ++k) cut = text.find('\n', cut) + 1;
    const std::string repeated = text.substr(0, cut) + a.time + sep + sep + "1" + sep + "0" + sep + "25\n";
    const std::string bad = dir.Write("repeated.csv", repeated);
    ExpectError(
        [&] {
          RawLogReader r(bad, mapping, 0);
          while (r.Next(&s)) {
          }
        },
        bad, static_cast<int>(a.line + 1), "time " + a.time + " is not after the previous row's");
  }
}

// A field is copied out as written, negated where the mapping says, at
// every length (the copy takes other ways for 4-7, 8-16 and the rest).
TEST(LogImport, FieldsAreCopiedAsWrittenAtEveryLength) {
  for (size_t n = 0; n <= 24; ++n) {
    const std::string digits = std::string("12345678901234567890123456").substr(0, n);
    for (const std::string& text : {digits, "-" + digits, "+" + digits}) {
      for (bool negate : {false, true}) {
        char out[64];
        std::fill(out, out + sizeof out, '#');
        const char* end = WriteField(FieldText{text, negate}, out);
        std::string want = text;
        if (negate) want = text[0] == '-' ? text.substr(1) : "-" + (text[0] == '+' ? text.substr(1) : text);
        EXPECT_EQ(std::string(out, static_cast<size_t>(end - out)), want) << text << (negate ? " negated" : "");
        EXPECT_EQ(*end, '#');  // nothing past it
      }
    }
  }
}

TEST(LogImport, DelimiterDetection) {
  EXPECT_EQ(DetectDelimiter("a,b,c"), ',');
  EXPECT_EQ(DetectDelimiter("a;b;c"), ';');
  EXPECT_EQ(DetectDelimiter("a\tb\tc"), '\t');
  EXPECT_EQ(DetectDelimiter("time   rate  temp"), ' ');
  EXPECT_EQ(DetectDelimiter("Timestamp [ms];Gyro, Z;Temp"), ';');
}

// A mapped time column comes before one under a canonical name:
// --columns time_ms=time_s reads a column named time_s as milliseconds (it
// was read as seconds, the mapping passed over unsaid: every row 1000x
// apart), and a mapped time column the header lacks is an error, not
// passed over for the time_s that is there.
TEST(LogImport, AMappedTimeColumnComesBeforeACanonicalOne) {
  TempDir dir;
  const std::string log = dir.Write("ms.csv", "time_s,rate_deg_s\n1000,1\n1020,1\n1040,1\n");
  RawLogReader reader(log, ParseColumnMap("time_ms=time_s"), LogSyntax());
  EXPECT_EQ(reader.time_per_s(), 1e3);
  EXPECT_EQ(reader.time_source(), "time_s");
  RawSample s;
  for (const double t : {1.0, 1.02, 1.04}) {
    ASSERT_TRUE(reader.Next(&s));
    EXPECT_EQ(s.time_s, t);
  }
  ExpectError([&] { RawLogReader r(log, ParseColumnMap("time_ms=Zeit [ms]"), LogSyntax()); }, log, 1,
              "no column 'Zeit [ms]' (mapped to time_ms) in the header; found 'time_s', 'rate_deg_s'");
}

// A triad's log through the same reader: its three rate columns found by
// the unit of gyro x's (here mapped, in rad/s), each with its own sign and
// --scale; a table column is not a triad's, and gyro z's column is refused
// by name when only x and y are there.
TEST(LogImport, ATriadsThreeRatesAreReadWithTheirSignsAndScales) {
  TempDir dir;
  const std::string log = dir.Write("imu.log", "# IMU 7\nt [ms];gx;gy;gz;T;table_rate_deg_s\n"
                                               "0;0,5;-0,25;1,5;25,5;oops\n20;0,75;-0,5;2,5;25,5;oops\n");
  std::vector<ColumnMapping> mapping =
      ParseColumnMap("time_ms=t [ms],rate_x_rad_s=gx,rate_y_rad_s=-gy,rate_z_rad_s=gz,temp_C=T");
  ApplyScales({"rate_z_rad_s=2:mV/(rad/s):0.5"}, &mapping);
  LogSyntax syntax;
  syntax.decimal = ',';
  RawLogReader reader(log, mapping, syntax, RawRead::kValues, LogGyros::kTriad);
  EXPECT_EQ(reader.output_kind(), OutputKind::kRateRadS);
  EXPECT_EQ(reader.header_line(), 2);
  EXPECT_FALSE(reader.has_table_rate());
  EXPECT_EQ(reader.output_source(0) + reader.output_source(1) + reader.output_source(2), "gxgygz");
  RawSample s;
  ASSERT_TRUE(reader.Next(&s));
  EXPECT_EQ(s.time_s, 0.0);
  EXPECT_EQ(s.output, 0.5);
  EXPECT_EQ(s.output_y, 0.25);
  EXPECT_EQ(s.output_z, 0.5);  // (1.5 - 0.5) / 2
  EXPECT_EQ(s.temp_C, 25.5);
  EXPECT_EQ(s.line, 3);
  ASSERT_TRUE(reader.Next(&s));
  EXPECT_EQ(s.time_s, 0.02);
  EXPECT_EQ(s.output_z, 1.0);
  EXPECT_FALSE(reader.Next(&s));
  const std::string xy = dir.Write("xy.csv", "time_s,rate_x_deg_s,rate_y_deg_s\n0,1,2\n");
  ExpectError([&] { RawLogReader r(xy, {}, LogSyntax(), RawRead::kValues, LogGyros::kTriad); }, xy, 1,
              "no 'rate_z_deg_s' column beside 'rate_x_deg_s' in the header; found 'time_s', 'rate_x_deg_s', "
              "'rate_y_deg_s' with delimiter ','");
}

}  // namespace
}  // namespace gyrocal
