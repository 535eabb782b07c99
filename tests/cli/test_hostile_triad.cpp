// A triad's data made hostile the ways lab data goes wrong: a gyro clipped
// at its range, milliseconds under a time_s header, time running backwards,
// two gyros' columns swapped, a spec whose axes cannot be inverted. Each is
// refused by name (file, line, what), exit 2, and a previous output stays
// byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "calib/triad.h"
#include "gyrocal_runner.h"
#include "io/compensate_csv.h"
#include "io/number.h"
#include "io/triad_spec_io.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::ReadText;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kNominal = kSource + "/data/specs/mems_gyro_nominal.yaml";
const std::string kPrevious = "a previous output\n";

// The shipped MEMS acceptance plan made small: 50 Hz, 6 s stations, a 60 s
// Allan station (420 s, 21 000 rows).
std::string SmallPlan(const TempDir& dir) {
  std::string text = ReadText(kSource + "/testplans/mems_imu_acceptance.yaml");
  text = std::regex_replace(text, std::regex("sample_rate_hz: 200"), "sample_rate_hz: 50");
  text = std::regex_replace(text, std::regex("duration_s: (30|60)\\}"), "duration_s: 6}");
  text = std::regex_replace(text, std::regex("duration_s: 1200,"), "duration_s: 60,");
  return dir.Write("plan.yaml", text);
}

// A CSV as its comment lines, header fields and rows of fields.
struct Csv {
  std::vector<std::string> comments, header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  std::string Text() const {
    std::string s;
    for (const auto& c : comments) s += c + "\n";
    for (const auto* r : {&header}) {
      for (size_t i = 0; i < r->size(); ++i) s += (i ? "," : "") + (*r)[i];
      s += "\n";
    }
    for (const auto& r : rows) {
      for (size_t i = 0; i < r.size(); ++i) s += (i ? "," : "") + r[i];
      s += "\n";
    }
    return s;
  }
};

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

Csv ReadCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') c.comments.push_back(line);
    else if (c.header.empty()) c.header = SplitComma(line);
    else c.rows.push_back(SplitComma(line));
  }
  return c;
}

std::string Number(double x) {
  std::string s;
  AppendDouble(&s, x);
  return s;
}

// The small campaign simulated once for the suite (deg/s, the nominal
// MEMS gyro on all three axes).
class HostileTriad : public ::testing::Test {
 protected:
  void SetUp() override {
    plan_ = SmallPlan(dir_);
    data_ = dir_.File("d.csv");
    const auto r = Gyrocal("simulate --spec " + kNominal + " --plan " + plan_ + " --out " + data_ +
                               " --output rate_deg_s --seed 11",
                           dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    csv_ = ReadCsv(data_);
    ASSERT_GE(csv_.Column("rate_x_deg_s"), 0);
  }
  // Writes `text` as a file, and a previous output under `out`.
  std::string Prepare(const std::string& name, const std::string& text, const std::string& out) {
    dir_.Write(out, kPrevious);
    return dir_.Write(name, text);
  }
  void ExpectRefused(const testing::Result& r, const std::string& part, const std::string& out) {
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(dir_.File(out)), kPrevious);
  }
  // A triad's spec with gyro x's given parameter line (no g-terms: no plan
  // needed to compensate).
  std::string TriadSpecFile(const std::string& x_params) {
    return dir_.Write("spec.yaml", "gyrocal_spec: 1\nsensor: triad\ngyro: {model: MEMS-IMU}\nT_ref_C: 25\naxes:\n"
                                   "  x:\n    parameters: {eps_K_ppm: 300, bias_deg_h: 288, " + x_params + "}\n"
                                   "  y:\n    parameters: {eps_K_ppm: -250, bias_deg_h: -150, ia_Z_mrad: 3.0}\n"
                                   "  z:\n    parameters: {eps_K_ppm: 400, bias_deg_h: 40, ia_X_mrad: -2.5}\n");
  }
  TempDir dir_;
  std::string plan_, data_;
  Csv csv_;
};

// Defect 1: gyro x clipped at +-299.5 deg/s on the +-300 stations fitted
// a significant eps_K_nl2 and moved eps_K by 10 sigma, silently. Now the
// clip is named with its station, times and count, and nothing written.
TEST_F(HostileTriad, ClippedGyroIsNamedNotFitted) {
  Csv clipped = csv_;
  const int x = clipped.Column("rate_x_deg_s"), st = clipped.Column("station");
  int n_p300 = 0;
  for (auto& row : clipped.rows) {
    const double v = std::stod(row[x]);
    if (std::abs(v) > 299.5) row[x] = Number(v > 0 ? 299.5 : -299.5);
    if (row[st] == "x-up-p300" && std::abs(v) > 299.5) ++n_p300;
  }
  ASSERT_EQ(n_p300, 300);  // the whole station, settling included
  const std::string d = Prepare("clipped.csv", clipped.Text(), "s.yaml");
  const auto r = Gyrocal("fit --plan " + plan_ + " --nominal " + kNominal + " --data " + d + " --out " + dir_.File("s.yaml"), dir_);
  // The fifth station: 24-30 s, its samples after the 2 s settle: 200 at 50 Hz.
  ExpectRefused(r, "clipped.csv:1203: rate_x_deg_s saturated at 299.5 deg/s in station x-up-p300 from 26.0 s to 30.0 s (200 samples); ", "s.yaml");
  EXPECT_NE(r.err.find("rate_x_deg_s saturated at -299.5 deg/s in station x-up-m300"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(--exclude x-up-p300 --exclude x-down-m300 --exclude x-up-m300 --exclude x-down-p300, or the "
                       "plan's fit.exclude)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("rate_y_deg_s"), std::string::npos) << r.err;  // y and z are not clipped
  // Left out as the message says, the rest fits, and the spec says so.
  const auto excluded = Gyrocal("fit --plan " + plan_ + " --nominal " + kNominal + " --data " + d +
                                    " --exclude x-up-p300 --exclude x-down-m300 --exclude x-up-m300 --exclude "
                                    "x-down-p300 --out " + dir_.File("s.yaml"),
                                dir_);
  EXPECT_EQ(excluded.code, 0) << excluded.err;
  EXPECT_NE(ReadText(dir_.File("s.yaml")).find("station x-up-p300: excluded from the fit"), std::string::npos);
  // The clean data fits (the check does not fire on it).
  const auto clean = Gyrocal("fit --plan " + plan_ + " --nominal " + kNominal + " --data " + data_ + " --out " +
                                 dir_.File("clean.yaml"),
                             dir_);
  EXPECT_EQ(clean.code, 0) << clean.err;
  EXPECT_EQ(clean.err.find("saturated"), std::string::npos) << clean.err;
}

// The single gyro's sibling: the shipped campaign with its output clipped
// at 359 000 deg/h (99.7 deg/s) on the +-100 deg/s stations.
TEST(HostileSingle, ClippedGyroIsNamedNotFitted) {
  TempDir dir;
  Csv c = ReadCsv(kSource + "/data/campaign/table1_campaign.csv");
  const int y = c.Column("rate_deg_h");
  ASSERT_GE(y, 0);
  for (auto& row : c.rows) {
    const double v = std::stod(row[y]);
    if (std::abs(v) > 359000) row[y] = Number(v > 0 ? 359000 : -359000);
  }
  const std::string d = dir.Write("clipped.csv", c.Text());
  dir.Write("s.yaml", kPrevious);
  const auto r = Gyrocal("fit --plan " + kSource + "/testplans/acceptance_campaign.yaml --data " + d + " --out " +
                             dir.File("s.yaml"),
                         dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rate_deg_h saturated at 359000 deg/h in station sf+100 from "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rate_deg_h saturated at -359000 deg/h in station sf-100 from "), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(dir.File("s.yaml")), kPrevious);
}

// deg/s logged under a deg/h header on a plan of static positions, where
// no table rate shows the unit: the triad's fit did not converge (exit 1,
// "NO_CONVERGENCE") or, for one gyro, wrote bias 0.5 +/- 8.5 deg/h with
// eps_K undetermined (exit 0). The output's gain on the Earth rate (1 for a
// sound log, here 1/3600) names the unit; the same log in its own unit fits.
TEST(HostileStatic, DegreesPerSecondUnderADegreesPerHourHeaderAreNamed) {
  TempDir dir;
  const struct {
    std::string plan, spec;
  } cases[] = {{kSource + "/testplans/triad_12_position.yaml", kNominal},
               {kSource + "/testplans/six_position.yaml", kSource + "/data/specs/table1_fog.yaml"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.plan);
    const std::string log = dir.File("d.csv");
    auto r = Gyrocal("simulate --spec " + c.spec + " --plan " + c.plan + " --out " + log +
                         " --output rate_deg_s --seed 5",
                     dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string text = ReadText(log);
    const size_t header = text.find("\ntime_s,") + 1;
    const size_t end = text.find('\n', header);
    const std::string relabelled = text.substr(0, header) +
                                   std::regex_replace(text.substr(header, end - header), std::regex("_deg_s"), "_deg_h") +
                                   text.substr(end);
    const std::string slipped = dir.Write("slipped.csv", relabelled);
    dir.Write("s.yaml", kPrevious);
    r = Gyrocal("fit --plan " + c.plan + " --data " + slipped + " --out " + dir.File("s.yaml"), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("the output follows the Earth rate with a gain of 0.000"), std::string::npos) << r.err;
    EXPECT_TRUE(r.err.find("deg/s under a deg/h header") != std::string::npos ||
                r.err.find("a rate_deg_h column holding deg/s? (unit)") != std::string::npos)
        << r.err;
    EXPECT_EQ(ReadText(dir.File("s.yaml")), kPrevious);
    r = Gyrocal("fit --plan " + c.plan + " --data " + log + " --out " + dir.File("s.yaml"), dir);
    EXPECT_EQ(r.code, 0) << r.err;
  }
}

// One gyro's column negated on a plan of static positions: refused naming
// that gyro, and not as a table counting the other way (there is no table).
TEST(HostileStatic, ANegatedGyroOfStaticPositionsIsNamed) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/triad_12_position.yaml", log = dir.File("d.csv");
  auto r = Gyrocal("simulate --spec " + kNominal + " --plan " + plan + " --out " + log + " --seed 5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  Csv c = ReadCsv(log);
  const int y = c.Column("rate_y_deg_h");
  ASSERT_GE(y, 0);
  for (auto& row : c.rows) row[y] = Number(-std::stod(row[y]));
  const std::string negated = dir.Write("negated.csv", c.Text());
  r = Gyrocal("fit --plan " + plan + " --data " + negated + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("negated.csv: gyro y: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("negate"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("plan's table_rate_deg_s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
}

// Two gyros' columns swapped on a plan of static positions, with a gyro
// whose noise lets the Earth rate show: the fit's input axis of gyro x lies a
// quarter turn off (ia_Y near 1571 mrad), and the refusal says what that
// means rather than only "implausible".
TEST(HostileStatic, SwappedGyroColumnsAreNamedAsSwapped) {
  TempDir dir;
  const std::string plan = kSource + "/testplans/triad_12_position.yaml", log = dir.File("d.csv");
  auto r = Gyrocal("simulate --spec " + kSource + "/data/specs/fog_acceptance_nominal.yaml --plan " + plan + " --out " +
                       log + " --seed 3",
                   dir);
  ASSERT_EQ(r.code, 0) << r.err;
  Csv c = ReadCsv(log);
  const int x = c.Column("rate_x_deg_h"), y = c.Column("rate_y_deg_h");
  ASSERT_GE(x, 0);
  ASSERT_GE(y, 0);
  for (auto& row : c.rows) std::swap(row[x], row[y]);
  const std::string swapped = dir.Write("swapped.csv", c.Text());
  r = Gyrocal("fit --plan " + plan + " --data " + swapped + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("swapped.csv: gyro x: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(90 deg: the column follows another axis: two gyros' columns swapped"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("s.yaml")));
  r = Gyrocal("fit --plan " + plan + " --data " + log + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

// Defect 2: milliseconds under a time_s header were taken as seconds (72
// of 54 000 rows kept, exit 0). Now the step is named with its likely unit,
// and the --columns map that reads it so works.
TEST_F(HostileTriad, MillisecondsUnderTimeSAreNamed) {
  Csv ms = csv_;
  const int t = ms.Column("time_s");
  for (auto& row : ms.rows) row[t] = Number(std::round(std::stod(row[t]) * 1e3 * 1e6) / 1e6);
  ms.comments.clear();
  const std::string log = Prepare("log.csv", ms.Text(), "out.csv");
  auto r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv"), dir_);
  // Header on line 1, rows from line 2: the 16th step ends on line 18.
  ExpectRefused(r, "log.csv:18: time_s rises by 20 per sample where the plan's 50 Hz gives 0.02 s: the column holds "
                   "milliseconds (ms), not seconds: read it so with --columns time_ms=time_s", "out.csv");
  r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv") + " --columns time_ms=time_s",
              dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadCsv(dir_.File("out.csv")).rows.size(), csv_.rows.size());
}

// A spreadsheet's UTF-8 byte order mark before the header: the triad's log
// reads as the same log without it (the single gyro's readers drop it too).
TEST_F(HostileTriad, AByteOrderMarkBeforeTheHeaderIsDropped) {
  Csv plain = csv_;
  plain.comments.clear();
  const std::string log = Prepare("bom.csv", "\xEF\xBB\xBF" + plain.Text(), "out.csv");
  const auto r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv"), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadCsv(dir_.File("out.csv")).rows.size(), csv_.rows.size());
}

// Defect 3: the triad's compensate took time running backwards, which the
// single gyro's refuses; now both refuse it, naming the line.
TEST_F(HostileTriad, CompensateRefusesTimeThatDoesNotIncrease) {
  Csv back = csv_;
  const int t = back.Column("time_s");
  std::swap(back.rows[100][t], back.rows[101][t]);
  const std::string d = Prepare("back.csv", back.Text(), "c.csv");
  const int line = static_cast<int>(back.comments.size()) + 1 + 102;  // the 102nd row
  const auto r = Gyrocal("compensate --spec " + TriadSpecFile("ia_Y_mrad: 1.0") + " --data " + d + " --out " +
                             dir_.File("c.csv"),
                         dir_);
  ExpectRefused(r, "back.csv:" + std::to_string(line) + ": time_s " + back.rows[101][t] +
                       " is not after the previous row's " + back.rows[100][t], "c.csv");
}

// A station the plan lacks, compensated for a spec's g-terms: 1 g up stood
// in for its specific force, silently (50 deg/h off for a MEMS gyro's).
// Refused at its line, as the single gyro's compensate refuses it.
TEST_F(HostileTriad, CompensateRefusesAStationThePlanLacksForTheGTerms) {
  Csv odd = csv_;
  const int s = odd.Column("station");
  for (size_t k = 200; k < odd.rows.size(); ++k) odd.rows[k][s] = "bogus";
  const std::string d = Prepare("odd.csv", odd.Text(), "c.csv");
  const int line = static_cast<int>(odd.comments.size()) + 1 + 201;  // the 201st row
  const auto r = Gyrocal("compensate --spec " + TriadSpecFile("g_X_deg_h_per_g: 40") + " --plan " + plan_ +
                             " --data " + d + " --out " + dir_.File("c.csv"),
                         dir_);
  ExpectRefused(r, "odd.csv:" + std::to_string(line) + ": station 'bogus' is not one of the plan's stations", "c.csv");
}

// Defect 5: ia_Y_mrad: 2000 (no angle has a sine of 2) compensated to NaN
// in every row. The spec's reader refuses it now; compensate itself never
// writes a NaN either: axes that are no angle or (nearly) parallel, and a
// model that gives no finite rate, are refused, nothing written.
TEST_F(HostileTriad, CompensateRefusesAxesThatAreNotAnAngle) {
  const std::string d = Prepare("d2.csv", ReadText(data_), "c.csv");
  auto r = Gyrocal("compensate --spec " + TriadSpecFile("ia_Y_mrad: 2000") + " --data " + d + " --out " +
                       dir_.File("c.csv"),
                   dir_);
  ExpectRefused(r, "ia_Y_mrad", "c.csv");
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  const std::string out = dir_.File("c.csv");
  const TriadSpec sound = ReadTriadSpec(TriadSpecFile("ia_Y_mrad: 2"));
  TriadSpec t = sound;
  t.path = "spec.yaml";
  t.axes[0].Param("theta_y_mrad").value = IaToTheta_mrad(Eigen::Vector2d(2000, 0))(1);  // gyro x's IRX is Y
  testing::ExpectError([&] { CompensateTriadCsv(t, d, out, {}, ""); }, "spec.yaml", 0,
                       "gyro x: ia_Y_mrad gives no input axis (an ia angle is 1000 x the sine of the axis' tilt: |ia| "
                       "must be under 1000 mrad); nothing written");
  t = sound;
  t.path = "spec.yaml";
  t.axes[0].Param("theta_y_mrad").value = 0;                      // gyro x's axis on X
  t.axes[1].Param("theta_x_mrad").value = -1e3 * std::acos(0.0);  // gyro y's turned onto its IRY, X
  testing::ExpectError([&] { CompensateTriadCsv(t, d, out, {}, ""); }, "spec.yaml", 0,
                       "the gyros' input axes are (nearly) parallel");
  t = sound;
  t.axes[2].Param("bias_deg_h").value = std::nan("");  // a spec made in memory (Python) may hold anything
  const Csv data = ReadCsv(d);
  testing::ExpectError([&] { CompensateTriadCsv(t, d, out, {}, ""); }, d, static_cast<int>(data.comments.size()) + 2,
                       "gyro z's model gives no finite rate for its output " + data.rows[0][data.Column("rate_z_deg_s")]);
  EXPECT_EQ(ReadText(out), kPrevious);
  // The sound spec compensates, with no NaN anywhere.
  r = Gyrocal("compensate --spec " + TriadSpecFile("ia_Y_mrad: 2") + " --data " + d + " --out " + out, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadText(out).find("nan"), std::string::npos);
}

// Defect 4: gyro x's and y's columns exchanged read as "gyro y counts the
// other way". Now the exchange is named, with the map that undoes it.
TEST_F(HostileTriad, SwappedColumnsAreNamed) {
  Csv swapped = csv_;
  std::swap(swapped.header[swapped.Column("rate_x_deg_s")], swapped.header[swapped.Column("rate_y_deg_s")]);
  swapped.comments.clear();
  const std::string log = Prepare("swapped.csv", swapped.Text(), "out.csv");
  auto r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv"), dir_);
  ExpectRefused(r, "swapped.csv: the log's gyro columns are in another order than the plan's gyros: column "
                   "'rate_x_deg_s' (read as gyro x) holds gyro y's rates, column 'rate_y_deg_s' (read as gyro y) "
                   "holds gyro x's rates", "out.csv");
  EXPECT_NE(r.err.find("--columns rate_y_<unit>=rate_x_deg_s,rate_x_<unit>=rate_y_deg_s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("counts the other way"), std::string::npos) << r.err;
  r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv") +
                  " --columns rate_y_deg_s=rate_x_deg_s,rate_x_deg_s=rate_y_deg_s",
              dir_);
  EXPECT_EQ(r.code, 0) << r.err;
}

// The log's data rows as the canonical file writes them: what follows its
// header (the provenance lines name the log and its hash).
std::string CanonicalRows(const std::string& path) {
  const std::string text = ReadText(path);
  return text.substr(text.find("\ntime_s"));
}

// Defect 6: the triad's own reader refused a CRLF log's blank line, a line
// of blanks and an indented comment ("field 1: '' is not a finite
// number"), which the single gyro's skips. The log is read by that reader
// now: a CRLF log without a station column (its stations found as
// plateaus) with such lines here and there reads as the plain log does,
// row for row.
TEST_F(HostileTriad, BlankLinesAndIndentedCommentsOfACrlfLogAreSkipped) {
  Csv plain = csv_;
  plain.comments.clear();
  const int station = plain.Column("station");
  plain.header.erase(plain.header.begin() + station);
  for (auto& row : plain.rows) row.erase(row.begin() + station);
  const std::string clean = Prepare("plain.csv", plain.Text(), "plain_out.csv");
  std::string crlf;
  const auto line = [&](const std::vector<std::string>& fields) {
    for (size_t i = 0; i < fields.size(); ++i) crlf += (i ? "," : "") + fields[i];
    crlf += "\r\n";
  };
  line(plain.header);
  for (size_t k = 0; k < plain.rows.size(); ++k) {
    line(plain.rows[k]);
    if (k % 5000 == 100) crlf += "\r\n";
    if (k % 5000 == 200) crlf += " \t\r\n";
    if (k % 5000 == 300) crlf += "  # the operator paused here\r\n";
  }
  const std::string log = Prepare("crlf.csv", crlf, "out.csv");
  auto r = Gyrocal("import --plan " + plan_ + " --in " + clean + " --out " + dir_.File("plain_out.csv"), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv"), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CanonicalRows(dir_.File("out.csv")), CanonicalRows(dir_.File("plain_out.csv")));
}

// Defect 7: a bad field was named by its number ("field 4: 'nan'"), and a
// 100 kB one quoted up to the message's cut. Now, as for the single gyro,
// by its column, quoted at most 80 characters long with its length: NaN,
// inf, an empty field, two points, a 100 kB field; exit 2, nothing
// written.
TEST_F(HostileTriad, ABadFieldIsNamedByItsColumnAndQuotedShort) {
  struct BadField {
    const char* column;
    std::string text, message;
  };
  const std::string huge = std::string(100000, '7') + "x";
  const std::vector<BadField> cases = {
      {"rate_y_deg_s", "nan", "column 'rate_y_deg_s': 'nan' is not a finite number"},
      {"rate_z_deg_s", "-inf", "column 'rate_z_deg_s': '-inf' is not a finite number"},
      {"temp_C", "", "column 'temp_C': '' is not a finite number"},
      {"rate_x_deg_s", "9.9.6", "column 'rate_x_deg_s': '9.9.6' is not a finite number"},
      {"rate_y_deg_s", huge, "column 'rate_y_deg_s': '" + huge.substr(0, 80) + "' (cut; 100001 characters) is not a finite number"},
  };
  for (const BadField& c : cases) {
    Csv bad = csv_;
    bad.comments.clear();
    bad.rows[4000][bad.Column(c.column)] = c.text;
    const std::string log = Prepare("bad.csv", bad.Text(), "out.csv");
    const auto r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv"), dir_);
    ExpectRefused(r, "bad.csv:4002: " + c.message, "out.csv");  // the header on line 1
    EXPECT_LT(r.err.size(), 500u) << c.column;
  }
}

// Defect 8: a row cut short was "field 5: '' is not a finite number", time
// running back "time does not increase" (without the time), a second log's
// header mid-file "field 1: 'time_s'", and a mapped column the header
// lacks was named without the columns that are there. Each is the single
// gyro's message now.
TEST_F(HostileTriad, ShortRowsTimeGoingBackAndMissingColumnsAreNamedAsForOneGyro) {
  Csv shape = csv_;
  shape.comments.clear();
  const auto refused = [&](const Csv& log_csv, const std::string& columns, const std::string& message) {
    const std::string log = Prepare("shape.csv", log_csv.Text(), "out.csv");
    const auto r = Gyrocal("import --plan " + plan_ + " --in " + log + " --out " + dir_.File("out.csv") + columns, dir_);
    ExpectRefused(r, message, "out.csv");
  };
  Csv short_row = shape;
  short_row.rows[700].resize(static_cast<size_t>(short_row.Column("rate_z_deg_s")));
  refused(short_row, "", "shape.csv:702: the row has no field for column 'rate_z_deg_s'");
  Csv back = shape;
  const int t = back.Column("time_s");
  std::swap(back.rows[900][t], back.rows[901][t]);
  refused(back, "", "shape.csv:903: time " + back.rows[901][t] + " is not after the previous row's");
  Csv joined = shape;
  joined.rows.insert(joined.rows.begin() + 10000, joined.header);
  refused(joined, "", "shape.csv:10002: column 'time_s': 'time_s' is not a finite number");
  refused(shape, " --columns rate_y_deg_s=gy",
          "shape.csv:1: no column 'gy' (mapped to rate_y_deg_s) in the header; found 'time_s', 'station', "
          "'rate_x_deg_s', 'rate_y_deg_s', 'rate_z_deg_s', 'temp_C' with delimiter ','");
}

}  // namespace
}  // namespace gyrocal
