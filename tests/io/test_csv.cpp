// Tests of io/csv and io/rate_series: columns, output kinds, the fast paths
// against the general one, and the two-thread rate series.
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

TEST(Csv, ColumnsByNameCommentsAndUnknownColumns) {
  TempDir dir;
  const std::string path = dir.Write("d.csv",
                                     "# made by hand\n"
                                     "station,extra,time_s,rate_deg_s,temp_C\n"
                                     "a,x,0.0,1.5,25\n"
                                     "# a comment between rows\n"
                                     "\n"
                                     "a,y,0.01,-2.5e-3,25.5\r\n"
                                     "b,z,0.02,+3,26\n");
  DataReader r(path);
  EXPECT_EQ(r.columns().output_kind, OutputKind::kRateDegS);
  EXPECT_EQ(r.csv().leading_comments().size(), 1u);
  DataRow row;
  ASSERT_TRUE(r.Next(&row));
  EXPECT_EQ(row.time_s, 0.0);
  EXPECT_EQ(row.output, 1.5);
  EXPECT_EQ(row.station, "a");
  ASSERT_TRUE(r.Next(&row));
  EXPECT_EQ(row.output, -2.5e-3);
  EXPECT_EQ(row.temp_C, 25.5);
  EXPECT_EQ(r.csv().line(), 6);
  EXPECT_EQ(r.csv().comments().size(), 1u);
  ASSERT_TRUE(r.Next(&row));
  EXPECT_EQ(row.output, 3.0);
  EXPECT_EQ(row.station, "b");
  EXPECT_FALSE(r.Next(&row));
}

// A last row without its line end is what a cut copy leaves: "-10" of
// "-1042" read as a sample. Refused, naming its line; a comment or blank
// there, or a whole row with its newline, reads.
TEST(Csv, ALastRowWithoutItsLineEndIsRefusedAsCut) {
  TempDir dir;
  const std::string head = "time_s,rate_deg_s\n0.00,1042\n";
  const std::string cut = dir.Write("cut.csv", head + "0.01,-10");
  ExpectError(
      [&] {
        DataReader r(cut);
        DataRow row;
        while (r.Next(&row)) {
        }
      },
      cut, 3, "the last row has no line end");
  for (const char* end : {"0.01,-1042\n", "0.01,-1042\n# end", "0.01,-1042\n\r"}) {
    DataReader r(dir.Write("whole.csv", head + end));
    DataRow row;
    int rows = 0;
    while (r.Next(&row)) ++rows;
    EXPECT_EQ(rows, 2) << end;
    EXPECT_EQ(row.output, -1042.0);
  }
}

TEST(Csv, EveryOutputKindConvertsToDegPerHour) {
  const double dt = 0.01;
  EXPECT_DOUBLE_EQ(OutputToRate_deg_h(OutputKind::kRateDegS, 1.0, dt, 1), 3600.0);
  EXPECT_DOUBLE_EQ(OutputToRate_deg_h(OutputKind::kRateDegH, 7.0, dt, 1), 7.0);
  EXPECT_NEAR(OutputToRate_deg_h(OutputKind::kRateRadS, M_PI / 180.0, dt, 1), 3600.0, 1e-9);
  EXPECT_NEAR(OutputToRate_deg_h(OutputKind::kDthetaDeg, 0.01, dt, 1), 3600.0, 1e-9);  // 1 deg/s
  // 36 pulses of 1 arcsec in 0.01 s = 0.01 deg / 0.01 s = 1 deg/s.
  EXPECT_NEAR(OutputToRate_deg_h(OutputKind::kPulses, 36.0, dt, 1.0), 3600.0, 1e-9);
  for (auto k : {OutputKind::kRateDegS, OutputKind::kRateRadS, OutputKind::kDthetaDeg, OutputKind::kPulses})
    EXPECT_NEAR(OutputToRate_deg_h(k, RateToOutput(k, 1234.5, dt, 0.5), dt, 0.5), 1234.5, 1e-9);
}

TEST(Csv, FastAndGeneralPathsAgreeAcrossBuffers) {
  TempDir dir;
  std::mt19937_64 gen(3);
  std::normal_distribution<double> normal(0.0, 300.0);
  std::string text = "time_s,rate_deg_h,station,temp_C\n";
  std::vector<double> times, rates, temps;
  std::vector<std::string> stations;
  std::vector<int64_t> lines;
  int64_t line = 1;
  const int rows = 120000;  // about 5 MB: several 1 MiB buffers
  for (int i = 0; i < rows; ++i) {
    const int odd = static_cast<int>(gen() % 200);
    if (odd == 0) {
      text += "# note " + std::to_string(i) + "\n";
      ++line;
    }
    if (odd == 1) {
      text += "\n";
      ++line;
    }
    const double t = i * 0.01, r = normal(gen), c = 25.0 + i * 1e-5;
    std::string rt = FormatDouble(r), tt = FormatDouble(t);
    if (odd == 2 && r > 0) rt = "+" + rt;
    if (odd == 3) rt = " " + rt + " ";
    if (odd == 4) {
      char e[40];
      std::snprintf(e, sizeof e, "%.17e", r);
      rt = e;
    }
    const std::string st = i < rows / 2 ? "s1" : "s2";
    text += tt + "," + rt + "," + st + "," + FormatDouble(c) + (odd == 5 ? "\r\n" : "\n");
    ++line;
    times.push_back(t);
    rates.push_back(std::strtod(rt.c_str(), nullptr));  // what the reader must give, bit for bit
    temps.push_back(c);
    stations.push_back(st);
    lines.push_back(line);
  }
  const std::string path = dir.Write("d.csv", text);
  DataReader r(path);
  DataRow row;
  for (int i = 0; i < rows; ++i) {
    ASSERT_TRUE(r.Next(&row)) << i;
    ASSERT_EQ(row.time_s, times[i]) << i;
    ASSERT_EQ(row.output, rates[i]) << i;
    ASSERT_EQ(row.temp_C, temps[i]) << i;
    ASSERT_EQ(row.station, stations[i]) << i;
    ASSERT_EQ(r.csv().line(), lines[i]) << i;
  }
  EXPECT_FALSE(r.Next(&row));
  EXPECT_EQ(r.csv().bytes_read(), static_cast<int64_t>(text.size()));

  // The batch path with Next for what it leaves (each station's first row,
  // the odd rows, buffer ends): the same values on the same lines.
  {
    DataBatchReader rb(path);
    double bt[300], br[300];
    int i = 0, batched = 0;
    std::string station;
    while (i < rows) {
      const size_t k = rb.NextBatch(bt, br, station, 300);
      if (k == 0) {
        ASSERT_TRUE(rb.Next(&row)) << i;
        ASSERT_EQ(row.time_s, times[i]) << i;
        ASSERT_EQ(row.output, rates[i]) << i;
        ASSERT_EQ(rb.csv().line(), lines[i]) << i;
        station = std::string(row.station);
        ++i;
        continue;
      }
      ASSERT_LE(i + static_cast<int>(k), rows);
      batched += static_cast<int>(k);
      for (size_t j = 0; j < k; ++j, ++i) {
        ASSERT_EQ(bt[j], times[i]) << i;
        ASSERT_EQ(br[j], rates[i]) << i;
        ASSERT_EQ(stations[i], station) << i;
      }
      ASSERT_EQ(rb.csv().line(), lines[i - 1]) << i;
    }
    EXPECT_GT(batched, rows * 9 / 10);  // the batch path did the bulk
    EXPECT_EQ(rb.NextBatch(bt, br, station, 300), 0u);
    EXPECT_FALSE(rb.Next(&row));
    EXPECT_EQ(rb.csv().bytes_read(), static_cast<int64_t>(text.size()));
  }

  // A bad field deep in the file is reported on its own line.
  std::string bad = text;
  const size_t at = bad.find("\n" + FormatDouble(100000 * 0.01) + ",");
  ASSERT_NE(at, std::string::npos);
  bad.replace(bad.find(',', at + 1), 1, ",x");
  const std::string bad_path = dir.Write("bad.csv", bad);
  const int64_t bad_line = std::count(bad.begin(), bad.begin() + at + 1, '\n') + 1;
  testing::ExpectError(
      [&] {
        DataReader b(bad_path);
        DataRow x;
        while (b.Next(&x)) {
        }
      },
      bad_path, static_cast<int>(bad_line), "is not a number");
}

TEST(RateSeries, BothHalvesInOrderWithEachErrorOnItsLine) {
  // Two threads read the halves, the first in 1 MB pieces from its end
  // back (as big files are read in 16 MB ones): station a, then b across
  // the middle, with comments and blank lines about. The series of b must
  // be its rows in order, and errors deep in either half, or on the first
  // row of a piece, name their lines.
  const int64_t piece = int64_t{1} << 20;
  TempDir dir;
  std::mt19937_64 gen(5);
  std::normal_distribution<double> normal(0.0, 300.0);
  const int rows = 400000, a_rows = rows * 3 / 10;
  std::vector<std::string> lines_text = {"time_s,rate_deg_h,station"};
  std::vector<double> b_rates;
  int64_t b_first_line = 0;
  std::vector<int64_t> row_line(rows);
  for (int i = 0; i < rows; ++i) {
    const int odd = static_cast<int>(gen() % 5000);
    if (odd == 0) lines_text.push_back("# operator note");
    if (odd == 1) lines_text.push_back("");
    const double r = normal(gen);
    const bool in_b = i >= a_rows;
    lines_text.push_back(FormatDouble(i * 0.01) + "," + FormatDouble(r) + (in_b ? ",b" : ",a"));
    row_line[i] = static_cast<int64_t>(lines_text.size());
    if (in_b) b_rates.push_back(r);
    if (i == a_rows) b_first_line = row_line[i];
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string t;
    for (const auto& l : v) t += l + "\n";
    return t;
  };
  const std::string text = join(lines_text);
  const std::string path = dir.Write("d.csv", text);
  ASSERT_GT(std::filesystem::file_size(path), 10u << 20);
  const RateSeries s = ReadRateSeries(path, std::string("b"), std::nullopt, piece);
  ASSERT_EQ(s.rate().size(), b_rates.size());
  for (size_t i = 0; i < b_rates.size(); ++i) ASSERT_EQ(s.rate()[i], b_rates[i]) << i;
  EXPECT_EQ(s.first_line, b_first_line);
  EXPECT_EQ(s.tau0_s, 0.01);
  EXPECT_EQ(s.stations, (std::vector<std::string>{"a", "b"}));
  ExpectError([&] { ReadRateSeries(path, std::nullopt, std::nullopt, piece); }, path, 0,
              "the file holds 2 stations (a, b): choose one with --station");
  // The same series read in one piece by one thread.
  const RateSeries one = ReadRateSeries(path, std::string("b"), std::nullopt, int64_t{1} << 40);
  ASSERT_EQ(one.rate().size(), b_rates.size());
  EXPECT_TRUE(std::equal(one.rate().begin(), one.rate().end(), s.rate().begin()));
  EXPECT_EQ(one.first_line, b_first_line);

  // A step of 1.6 intervals deep in the second half, and a time that does
  // not advance deep in the first.
  const int late = rows * 9 / 10, early = rows / 5;
  std::vector<std::string> bad = lines_text;
  auto row_text = [&](int i) -> std::string& { return bad[row_line[i] - 1]; };
  row_text(late).replace(0, row_text(late).find(','), FormatDouble((late + 0.6) * 0.01));
  ExpectError([&] { ReadRateSeries(dir.Write("late.csv", join(bad)), std::string("b"), std::nullopt, piece); },
              dir.File("late.csv"), static_cast<int>(row_line[late]), "uneven sampling: step");
  bad = lines_text;
  row_text(early).replace(0, row_text(early).find(','), FormatDouble((early - 1) * 0.01));
  ExpectError([&] { ReadRateSeries(dir.Write("early.csv", join(bad)), std::string("a"), std::nullopt, piece); },
              dir.File("early.csv"), static_cast<int>(row_line[early]), "is not after the previous row's");
  // The first row of the first half's second piece (the first line start
  // 1 MB into the data): a time that does not advance, then an uneven step
  // there. Only the pieces' seam can see either.
  const size_t data_begin = text.find('\n') + 1;
  const size_t seam = text.find('\n', data_begin + piece - 1) + 1;
  const int64_t seam_line = std::count(text.begin(), text.begin() + seam, '\n') + 1;
  int seam_row = 0;
  while (row_line[seam_row] < seam_line) ++seam_row;
  ASSERT_EQ(row_line[seam_row], seam_line) << "no comment or blank line on the seam";
  bad = lines_text;
  row_text(seam_row).replace(0, row_text(seam_row).find(','), FormatDouble((seam_row - 1) * 0.01));
  ExpectError([&] { ReadRateSeries(dir.Write("seam.csv", join(bad)), std::string("a"), std::nullopt, piece); },
              dir.File("seam.csv"), static_cast<int>(seam_line), "is not after the previous row's");
  bad = lines_text;
  row_text(seam_row).replace(0, row_text(seam_row).find(','), FormatDouble((seam_row + 0.7) * 0.01));
  ExpectError([&] { ReadRateSeries(dir.Write("seam2.csv", join(bad)), std::string("a"), std::nullopt, piece); },
              dir.File("seam2.csv"), static_cast<int>(seam_line), "uneven sampling: step");
}

// One sample of station a off its clock (a step of 1.7 intervals, which no
// drop explains): station b of the same file still reads; station a is
// refused at the step, with its line.
TEST(RateSeries, AnUnevenStationNeverBlocksAnother) {
  TempDir dir;
  std::string csv = "time_s,station,rate_deg_h\n";
  int line = 1, gap_line = 0;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.01 * i + (i == 57 ? 0.007 : 0.0);  // the stray timestamp
    csv += FormatDouble(t) + ",a," + FormatDouble(1.0 + 0.001 * (i % 7)) + "\n";
    ++line;
    if (i == 57) gap_line = line;
  }
  for (int i = 0; i < 300; ++i) csv += FormatDouble(10.0 + 0.01 * i) + ",b," + FormatDouble(2.0 + 0.001 * (i % 5)) + "\n";
  const std::string path = dir.Write("drop.csv", csv);
  const RateSeries b = ReadRateSeries(path, std::string("b"), std::nullopt, int64_t{1} << 12);
  EXPECT_EQ(b.size(), 300u);
  EXPECT_DOUBLE_EQ(b.tau0_s, 0.01);
  ExpectError([&] { ReadRateSeries(path, std::string("a"), std::nullopt, int64_t{1} << 12); }, path, gap_line,
              "uneven sampling");
}

TEST(RateSeries, EveryNumberColumnIsChecked) {
  // The batches read the temperature too: a bad one deep in the file is the
  // same error as on its own.
  TempDir dir;
  std::string text = "time_s,rate_deg_h,temp_C\n";
  for (int i = 0; i < 5000; ++i)
    text += FormatDouble(i * 0.01) + ",1.5," + (i == 3000 ? std::string("25.x") : std::string("25.5")) + "\n";
  const std::string path = dir.Write("t.csv", text);
  ExpectError([&] { ReadRateSeries(path, std::nullopt, std::nullopt); }, path, 3002,
              "column 'temp_C': '25.x' is not a number");
}

}  // namespace
}  // namespace gyrocal
