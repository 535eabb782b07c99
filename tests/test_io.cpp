// File contracts: spec and plan round trips, the CSV reader, and every reader
// error with its file, line and message.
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

Spec FullSpec() {
  Spec s;
  s.gyro_model = "FOG-X";
  s.gyro_serial = "SN42";
  s.T_ref_C = 22.5;
  s.full_scale_deg_s = 450;
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    s.parameters[i].value = 0.1 * (i + 1) - 0.37 / 3.0;  // values that need all digits
    if (i % 2 == 0) s.parameters[i].sigma = 0.01 * (i + 1) / 7.0;
  }
  for (size_t i = 0; i < s.noise.size(); ++i) s.noise[i].value = 0.3 * (i + 1) / 3.0;
  s.provenance = ProvenanceSection{};
  s.provenance->plan = "p.yaml";
  s.provenance->data.push_back({"d.csv", "0011", 12});  // a hash that reads as a number
  s.extra["lab_notes"] = {{"operator", "A. N. Other"}, {"table", "0042"}};
  return s;
}

void ExpectSameSpec(const Spec& a, const Spec& b) {
  EXPECT_EQ(a.gyro_model, b.gyro_model);
  EXPECT_EQ(a.gyro_serial, b.gyro_serial);
  EXPECT_EQ(a.T_ref_C, b.T_ref_C);
  EXPECT_EQ(a.full_scale_deg_s, b.full_scale_deg_s);
  for (size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value) << kParams[i].key;  // bit-exact
    EXPECT_EQ(a.parameters[i].sigma, b.parameters[i].sigma) << kParams[i].key;
  }
  for (size_t i = 0; i < a.noise.size(); ++i) EXPECT_EQ(a.noise[i].value, b.noise[i].value) << kNoise[i].key;
  EXPECT_EQ(a.extra, b.extra);
  ASSERT_EQ(a.provenance.has_value(), b.provenance.has_value());
  if (a.provenance) {
    EXPECT_EQ(a.provenance->plan, b.provenance->plan);
    ASSERT_EQ(a.provenance->data.size(), b.provenance->data.size());
    EXPECT_EQ(a.provenance->data[0].sha256, b.provenance->data[0].sha256);
    EXPECT_EQ(a.provenance->data[0].rows, b.provenance->data[0].rows);
  }
}

TEST(Spec, YamlRoundTripIsExact) {
  TempDir dir;
  const Spec s = FullSpec();
  WriteSpec(s, dir.File("s.yaml"), SpecFormat::kYaml);
  ExpectSameSpec(s, ReadSpec(dir.File("s.yaml")));
}

TEST(Spec, JsonRoundTripIsExact) {
  TempDir dir;
  const Spec s = FullSpec();
  WriteSpec(s, dir.File("s.json"), SpecFormat::kJson);
  const std::string text = testing::ReadText(dir.File("s.json"));
  EXPECT_EQ(nlohmann::json::parse(text)["parameters"]["bias_deg_h"]["value"].get<double>(),
            s.Param("bias_deg_h").value);
  ExpectSameSpec(s, ReadSpec(dir.File("s.json")));
}

TEST(Spec, TableIFileReadsAsThePaperSays) {
  const Spec s = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  EXPECT_EQ(s.Param("eps_K_ppm").value, 2000.0);
  EXPECT_EQ(s.Param("bias_deg_h").value, 6.0);
  EXPECT_EQ(s.Param("theta_x_mrad").value, 5.0);
  EXPECT_EQ(s.Param("theta_y_mrad").value, -5.0);
  EXPECT_FALSE(s.Param("bias_deg_h").sigma);  // nominal, not estimated
  EXPECT_EQ(s.Noise(kN_deg_rt_h), 0.6);
  EXPECT_EQ(s.Noise(kMarkovTau_s), 1000.0);
  // Model units: mrad -> rad.
  EXPECT_DOUBLE_EQ(s.Blocks().mis[kThetaX_rad], 5e-3);
}

TEST(Plan, ShippedPlansReadAndRoundTrip) {
  TempDir dir;
  for (const char* name : {"rate_table_scale_factor", "misalignment", "six_position", "thermal_soak",
                           "thermal_ramp", "static_drift", "acceptance_campaign"}) {
    SCOPED_TRACE(name);
    const Plan p = ReadPlan(kSource + "/testplans/" + name + ".yaml");
    ASSERT_FALSE(p.stations.empty());
    WritePlan(p, dir.File("p.yaml"));
    const Plan q = ReadPlan(dir.File("p.yaml"));
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.latitude_deg, q.latitude_deg);
    EXPECT_EQ(p.sample_rate_hz, q.sample_rate_hz);
    ASSERT_EQ(p.stations.size(), q.stations.size());
    for (size_t i = 0; i < p.stations.size(); ++i) {
      const Station &a = p.stations[i], &b = q.stations[i];
      EXPECT_EQ(a.id, b.id);
      EXPECT_TRUE(a.C_L_RA0.isApprox(b.C_L_RA0));
      EXPECT_EQ(a.table_rate_deg_s, b.table_rate_deg_s);
      EXPECT_EQ(a.duration_s, b.duration_s);
      EXPECT_EQ(a.settle_s, b.settle_s);
      EXPECT_EQ(a.temp_C, b.temp_C);
      EXPECT_EQ(a.temp_ramp_C_per_min, b.temp_ramp_C_per_min);
      EXPECT_EQ(a.allan, b.allan);
      EXPECT_EQ(a.num_samples, b.num_samples);
    }
  }
}

TEST(Plan, DefaultsAndTimeline) {
  TempDir dir;
  const std::string path = dir.Write("p.yaml", R"(gyrocal_plan: 1
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 20
stations:
  - {id: a, mount: {IRA: up, IRX: east}, duration_s: 20}
  - {id: b, mount: {IRX: up, IRY: north}, table_rate_deg_s: -5, duration_s: 3.05, settle_s: 1, temp_C: 30}
)");
  const Plan p = ReadPlan(path);
  EXPECT_EQ(p.settle_s, 5.0);                       // plan default
  EXPECT_EQ(p.stations[0].settle_s, 5.0);            // inherited
  EXPECT_EQ(p.stations[1].settle_s, 1.0);            // its own
  EXPECT_EQ(p.stations[0].temp_C, 20.0);            // defaults to T_ref_C
  EXPECT_EQ(p.stations[0].table_rate_deg_s, 0.0);
  EXPECT_EQ(p.stations[0].num_samples, 200);
  EXPECT_EQ(p.stations[1].num_samples, 31);  // round(3.05 * 10) = round(30.5), half away from zero
  EXPECT_EQ(p.stations[1].first_sample, 200);
  EXPECT_DOUBLE_EQ(p.SampleTime_s(200), 20.0);
  EXPECT_EQ(p.stations[1].line, 7);
}

TEST(Csv, ColumnsByNameCommentsAndUnknownColumns) {
  TempDir dir;
  const std::string path = dir.Write("d.csv",
                                     "# made by hand\n"
                                     "station,extra,time_s,rate_deg_s,temp_C\n"
                                     "a,x,0.0,1.5,25\n"
                                     "# a comment between rows\n"
                                     "\n"
                                     "a,y,0.01,-2.5e-3,25.5\r\n"
                                     "b,z,0.02,+3,26");  // no final newline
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

TEST(Sha256, KnownDigests) {
  // FIPS 180-2 examples.
  Sha256 abc;
  abc.Update("abc", 3);
  EXPECT_EQ(abc.HexDigest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 empty;
  EXPECT_EQ(empty.HexDigest(), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Number, ShortestRoundTrip) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.0, 1e22, 0.05 * 3}) {
    double y;
    ASSERT_TRUE(ParseDouble(FormatDouble(x), &y));
    EXPECT_EQ(x, y);
  }
  EXPECT_EQ(FormatDouble(0.05), "0.05");
}

// ParsePlainDecimal against strtod (correctly rounded in glibc), bit for
// bit, on the forms data files hold and on the edges of its fast path.
double Strtod(const std::string& text) { return std::strtod(text.c_str(), nullptr); }
// Parses text as a field of a padded buffer (digits before and after it,
// which must not count); returns its length, or -1 when declined.
int Plain(const std::string& text, double* v) {
  std::vector<char> buf(kDecimalReadBehind + text.size() + kDecimalReadAhead, '7');
  char* field = buf.data() + kDecimalReadBehind;
  std::copy(text.begin(), text.end(), field);
  return ParsePlainDecimal(field, field + text.size(), v) ? static_cast<int>(text.size()) : -1;
}

TEST(Number, PlainDecimalMatchesStrtodBitForBit) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> mag(-12, 12);
  char text[64];
  int declined = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = std::pow(10.0, mag(gen)) * (gen() & 1 ? -1 : 1);
    // Shortest round trip, and fixed notation with 0..17 decimals.
    std::string forms[2] = {FormatDouble(x), ""};
    std::snprintf(text, sizeof text, "%.*f", static_cast<int>(gen() % 18), x);
    forms[1] = text;
    for (const std::string& t : forms) {
      double v = 0;
      const int used = Plain(t, &v);
      if (used < 0) {
        ++declined;
        continue;
      }
      ASSERT_EQ(used, static_cast<int>(t.size())) << t;
      const double want = Strtod(t);
      ASSERT_EQ(std::memcmp(&v, &want, 8), 0) << t << " -> " << FormatDouble(v) << " want " << FormatDouble(want);
    }
  }
  // Exponents and long digit strings go to fast_float; most data does not.
  EXPECT_LT(declined, 200000);
  // Edges of the fast path: 2^53 and its neighbours, 16/17/19 digits,
  // halfway cases, signs, no integer or no fraction digits.
  for (const char* t : {"9007199254740992", "9007199254740993", "9007199254740994", "9007199254740995",
                        "1234567890123456", "0.1234567890123456", "123.4567890123456", "1234567890.123456789",
                        "9999999999999999.5", "0.30000000000000004", "2.2250738585072014", "-0", "-0.0", "0",
                        ".5", "5.", "-.25", "00012.5000", "1.7976931348623157", "4.9406564584124654",
                        "12.978853377738375", "-212.98948403648436", "99999.99"}) {
    double v = 0;
    const int used = Plain(t, &v);
    if (used < 0) continue;
    EXPECT_EQ(used, static_cast<int>(std::strlen(t))) << t;
    const double want = Strtod(t);
    EXPECT_EQ(std::memcmp(&v, &want, 8), 0) << t;
  }
  double v;
  EXPECT_EQ(Plain("1e5", &v), -1);           // an exponent: fast_float's
  EXPECT_EQ(Plain("12345678901234567", &v), -1);  // 17 integer digits
  EXPECT_EQ(Plain("0.12345678901234567890", &v), -1);  // 20 digits
  EXPECT_EQ(Plain("+1", &v), -1);
  EXPECT_EQ(Plain("-", &v), -1);
  EXPECT_EQ(Plain("", &v), -1);
  EXPECT_EQ(Plain(".", &v), -1);
  EXPECT_EQ(Plain("inf", &v), -1);
  EXPECT_EQ(Plain("12,5", &v), -1);  // the whole field or nothing
  EXPECT_EQ(Plain("1.2.3", &v), -1);
  EXPECT_EQ(Plain("--5", &v), -1);
  EXPECT_EQ(Plain("1 ", &v), -1);
  EXPECT_EQ(Plain("123.4567890123456789", &v), 20);  // 19 digits in all
  EXPECT_EQ(v, 123.4567890123456789);
  // Nothing outside the field is used, whatever lies around it.
  const char padded[] = "9999999999999999-3.25999999999999999999999999999999999999999999999999999";
  ASSERT_TRUE(ParsePlainDecimal(padded + 16, padded + 21, &v));
  EXPECT_EQ(v, -3.25);
  ASSERT_TRUE(ParsePlainDecimal(padded + 17, padded + 18, &v));
  EXPECT_EQ(v, 3.0);
}

// The reader's fast path (delimiter index) and its general path give the
// same rows, lines and errors: a file of many buffers with comments, blank
// lines, CRLF rows, '+' signs, blanks and exponents scattered through it.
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
    rates.push_back(Strtod(rt));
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
  ExpectError([&] { ReadSpec(path); }, path, 3, "'bias_deg_h.sigma' is negative");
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
