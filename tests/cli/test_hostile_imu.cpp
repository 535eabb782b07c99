// test_hostile_imu: the IMU paths (free rotation and Ferraris) fed the
// shipped sessions as the world spoils them: a plan key edited, columns
// swapped or negated, rates clipped, an offset added. Each is refused with
// exit 2, a message that names what is wrong, no glog line, and a previous
// --out left byte for byte as it was.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "gyrocal_runner.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::ReadText;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kFreePlan = kSource + "/testplans/imu_free_rotation.yaml";
const std::string kFreeData = kSource + "/data/imu/hand_session.csv";
const std::string kFerrarisPlan = kSource + "/testplans/imu_ferraris.yaml";
const std::string kFerrarisData = kSource + "/data/imu/ferraris_session.csv";
const std::string kPrevious = "previous spec: must survive a refused fit\n";

// A CSV in memory: its header's names and each row's fields.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;

  int Col(const std::string& name) const {
    for (size_t c = 0; c < names.size(); ++c)
      if (names[c] == name) return static_cast<int>(c);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  // Each row's field of `name` replaced by f(its value).
  void Map(const std::string& name, const std::function<double(double)>& f) {
    const int c = Col(name);
    for (auto& r : rows) {
      std::ostringstream o;
      o.precision(10);
      o << f(std::stod(r[c]));
      r[c] = o.str();
    }
  }
  // The two columns' data exchanged under an unchanged header.
  void Swap(const std::string& a, const std::string& b) {
    const int ca = Col(a), cb = Col(b);
    for (auto& r : rows) std::swap(r[ca], r[cb]);
  }
  // Each row of station `id` with the field of `name` replaced by f(value).
  void MapStation(const std::string& id, const std::string& name, const std::function<double(double)>& f) {
    const int c = Col(name), s = Col("station");
    for (auto& r : rows)
      if (r[s] == id) r[c] = std::to_string(f(std::stod(r[c])));
  }
  std::string Text() const {
    std::string out;
    auto line = [&](const std::vector<std::string>& f) {
      for (size_t c = 0; c < f.size(); ++c) out += (c ? "," : "") + f[c];
      out += "\n";
    };
    line(names);
    for (const auto& r : rows) line(r);
    return out;
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}

Csv ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  Csv csv;
  std::getline(in, line);
  csv.names = Split(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(Split(line));
  return csv;
}

// The shipped plan with `from` replaced by `to` (which must be there).
std::string EditedPlan(const TempDir& dir, const std::string& plan, const std::string& from, const std::string& to) {
  std::string text = ReadText(plan);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return dir.Write("plan.yaml", text);
}

// `fit` with a previous spec at --out: refused with exit 2, the message
// holding every fragment, no glog line, the previous spec unchanged.
void ExpectRefused(const TempDir& dir, const std::string& plan, const std::string& data,
                   const std::vector<std::string>& fragments) {
  const std::string out = dir.Write("spec.yaml", kPrevious);
  const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + out, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("gyrocal: ", 0), 0u) << r.err;
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "wanted: " << f << "\n" << r.err;
  EXPECT_FALSE(std::regex_search(r.err, std::regex("InitGoogleLogging|\\b[IWEF][0-9]{4} [0-9:.]+ |\\bnan\\b|json\\.exception",
                                                   std::regex::icase)))
      << r.err;
  EXPECT_EQ(ReadText(out), kPrevious);
  EXPECT_EQ(r.out, "");
}

// ---- 1: an initial still interval longer than the log's still start ----

TEST(HostileImu, AnInitialStaticIntervalLongerThanTheStillStartIsNamed) {
  // The plan's value as written, and as the message gives it.
  for (const auto& [seconds, shown] : {std::pair{"45", "45"}, std::pair{"60", "60"}}) {
    TempDir dir;
    const std::string plan =
        EditedPlan(dir, kFreePlan, "initial_static_s: 30", std::string("initial_static_s: ") + seconds);
    ExpectRefused(dir, plan, kFreeData,
                  {std::string("initial_static_s (") + shown + " s) is longer than the log's still start",
                   "the log is still for the first 4", "set initial_static_s to at most 4"});
  }
  // Past any real session it is refused as the plan is read, by its range.
  TempDir dir;
  const std::string plan = EditedPlan(dir, kFreePlan, "initial_static_s: 30", "initial_static_s: 1e9");
  ExpectRefused(dir, plan, kFreeData, {"'initial_static_s' must lie in (0, 1e+06] s, not '1e9'"});
}

// ---- 2: swapped gyro columns; nothing written from non-finite values ----

TEST(HostileImu, SwappedGyroColumnsAreNamedBeforeAnySpec) {
  TempDir dir;
  Csv csv = ReadCsv(kFreeData);
  csv.Swap("rate_x_counts", "rate_y_counts");
  ExpectRefused(dir, kFreePlan, dir.Write("swapped.csv", csv.Text()), {"gyro columns x and y look swapped"});
}

TEST(HostileImu, SwappedGyroColumnsAreNamedInTheFerrarisMethod) {
  TempDir dir;
  Csv csv = ReadCsv(kFerrarisData);
  csv.Swap("rate_x_counts", "rate_y_counts");
  ExpectRefused(dir, kFerrarisPlan, dir.Write("swapped.csv", csv.Text()), {"gyro columns x and y look swapped"});
}

// A Ferraris turn's sense comes from its gyro, so a negated gyro fitted a
// turn made "the other way" with a scale of +1 (and every rate it gives
// the wrong sign). The hand moves between the holds carry gravity the
// other way to the accelerometers: each negated gyro is named.
TEST(HostileImu, ANegatedGyroIsNamedInTheFerrarisMethod) {
  for (const char* gyro : {"x", "z"}) {
    TempDir dir;
    Csv csv = ReadCsv(kFerrarisData);
    csv.Map(std::string("rate_") + gyro + "_counts", [](double v) { return -v; });
    ExpectRefused(dir, kFerrarisPlan, dir.Write("negated.csv", csv.Text()),
                  {std::string("gyro ") + gyro + " reads the other way to the accelerometers: the hand moves"});
  }
}

// An IMU spec's gyro scale_factor is derived from eps_K (what is read):
// negated by hand, it was ignored and compensation ran on the unchanged
// eps_K. Refused by line, and the output left as it was; so is a unit line
// edited apart from the scales written in it.
TEST(HostileImu, AGyroScaleFactorEditedInTheSpecIsRefused) {
  TempDir dir;
  const std::string spec = dir.File("fitted.yaml");
  auto r = Gyrocal("fit --plan " + kFerrarisPlan + " --data " + kFerrarisData + " --out " + spec, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::string text = ReadText(spec);
  const std::smatch m = [&] {
    std::smatch found;
    std::regex_search(text, found, std::regex("\n    scale_factor:\n      value: ([0-9.]+)"));
    return found;
  }();
  ASSERT_FALSE(m.empty()) << text;
  const size_t at = static_cast<size_t>(m.position(1));
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  text.insert(at, "-");
  const std::string edited = dir.Write("edited.yaml", text), out = dir.Write("out.csv", kPrevious);
  r = Gyrocal("compensate --spec " + edited + " --data " + kFerrarisData + " --out " + out, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("edited.yaml:" + std::to_string(line) + ": 'axes.x.scale_factor' is -16.35"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("derived from gyro x's eps_K_ppm"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(out), kPrevious);
  // A unit line edited alone: the scales, fitted in counts, would read as
  // m/s^2 (or deg/s) per m/s^2: a Kalibr file 1670 times off.
  const std::string fitted = ReadText(spec);
  for (const auto& [from, to, want] :
       {std::tuple<std::string, std::string, std::string>{
            "\n  unit: counts\n", "\n  unit: m_s2\n",
            "accelerometer.axes.x.parameters.scale_factor.unit is 'counts per m/s^2' where 'accelerometer.unit' "
            "gives 'm/s^2 per m/s^2'"},
        {"\n  rate_unit: counts\n", "\n  rate_unit: deg_s\n",
         "axes.x.scale_factor.unit is 'counts per deg/s' where 'imu_session.rate_unit' gives 'deg/s per deg/s'"}}) {
    std::string unit_edited = fitted;
    ASSERT_NE(unit_edited.find(from), std::string::npos) << from;
    unit_edited.replace(unit_edited.find(from), from.size(), to);
    const std::string bad = dir.Write("unit.yaml", unit_edited), kalibr = dir.Write("imu.yaml", kPrevious);
    r = Gyrocal("export --spec " + bad + " --to kalibr --out " + kalibr, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(kalibr), kPrevious);
  }
  r = Gyrocal("compensate --spec " + spec + " --data " + kFerrarisData + " --out " + out, dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(HostileImu, AnAbsurdTurnAngleIsRefusedNotWrittenAsNan) {
  TempDir dir;
  const std::string plan =
      EditedPlan(dir, kFerrarisPlan, "{id: x_rot, rotation: {axis: X, angle_deg: 360}}",
                 "{id: x_rot, rotation: {axis: X, angle_deg: 1e300}}");
  ExpectRefused(dir, plan, kFerrarisData, {"x_rot"});
}

// A field of 1e300 in a rate or an accelerometer column: the free rotation
// fitted past it with exit 0, and compensate wrote 6e298 deg/s. Refused at
// its line, by fit and compensate alike.
TEST(HostileImu, ASampleNoImuGivesIsRefusedAtItsLine) {
  TempDir dir;
  Csv csv = ReadCsv(kFreeData);
  csv.rows[11760][csv.Col("rate_x_counts")] = "1e300";
  const std::string data = dir.Write("huge.csv", csv.Text());
  ExpectRefused(dir, kFreePlan, data, {"huge.csv:11762: rate_x 1e+300 counts: beyond any IMU's range"});
  Csv ferraris = ReadCsv(kFerrarisData);
  ferraris.rows[5000][ferraris.Col("acc_x_counts")] = "-1e300";
  ExpectRefused(dir, kFerrarisPlan, dir.Write("acc.csv", ferraris.Text()), {"acc.csv:5002: acc_x -1e+300 counts"});
  const auto fit = Gyrocal("fit --plan " + kFreePlan + " --data " + kFreeData + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(fit.code, 0) << fit.err;
  const auto r =
      Gyrocal("compensate --spec " + dir.File("s.yaml") + " --data " + data + " --out " + dir.File("c.csv"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("huge.csv:11762: rate_x 1e+300 counts"), std::string::npos) << r.err;
}

// The Ferraris method checks its accelerometers' scale against the nominal
// as the free rotation does: a column doubled gave a scale error of 1e6
// ppm, a column in g read as counts 1.6e10 ppm, both with exit 0.
TEST(HostileImu, AFerrarisAccelerometerAtTwiceItsNominalIsNamed) {
  TempDir dir;
  Csv csv = ReadCsv(kFerrarisData);
  csv.Map("acc_x_counts", [](double v) { return 2 * v; });
  ExpectRefused(dir, kFerrarisPlan, dir.Write("x2.csv", csv.Text()), {"accelerometer x reads 2.0", "times its nominal"});
}

// Raw counts under a header of units (a logger's default names): the
// accelerometers read 16 000 g at rest, the gyros 57 deg/s a count, and
// the still-start check blamed the plan's initial_static_s. The
// accelerometers' unit is named with the slip its ratio points to; the
// gyros' by their whole numbers (their noise looks like a turn).
TEST(HostileImu, CountsUnderAHeaderOfUnitsAreNamedAsTheUnitsSlip) {
  TempDir dir;
  Csv csv = ReadCsv(kFreeData);
  for (const char* axis : {"x", "y", "z"}) csv.names[csv.Col(std::string("acc_") + axis + "_counts")] =
      std::string("acc_") + axis + "_g";
  ExpectRefused(dir, kFreePlan, dir.Write("g.csv", csv.Text()),
                {"g.csv:2: the accelerometers read 1.6", "g over the log's first", "raw counts written as g or m_s2?"});
  Csv ms2 = ReadCsv(kFreeData);  // m/s^2 under a _g header: 9.8 g at rest
  for (const char* axis : {"x", "y", "z"}) {
    const std::string name = std::string("acc_") + axis + "_counts";
    ms2.Map(name, [](double v) { return v / 1670.7; });
    ms2.names[ms2.Col(name)] = std::string("acc_") + axis + "_g";
  }
  ExpectRefused(dir, kFreePlan, dir.Write("ms2.csv", ms2.Text()),
                {"ms2.csv:2: the accelerometers read 9.9", "(m/s^2 written as g?)"});
  Csv rad = ReadCsv(kFreeData);  // the gyros' counts under a _rad_s header
  for (const char* axis : {"x", "y", "z"}) rad.names[rad.Col(std::string("rate_") + axis + "_counts")] =
      std::string("rate_") + axis + "_rad_s";
  ExpectRefused(dir, kFreePlan, dir.Write("rad.csv", rad.Text()),
                {"departs by", "the gyros' columns hold whole numbers only, as raw counts do: counts under a _rad_s "
                 "header?"});
}

// A last sample's time of 1e300 made the last pose 1e300 s long.
TEST(HostileImu, ATimeNoClockGivesIsRefusedAtItsLine) {
  TempDir dir;
  Csv csv = ReadCsv(kFreeData);
  csv.rows.back()[csv.Col("time_s")] = "1e300";
  ExpectRefused(dir, kFreePlan, dir.Write("t.csv", csv.Text()), {"t.csv:", "time '1e300' (1e+300): beyond any"});
}

// ---- 3: a turn's planned angle against what the gyros integrate ----

TEST(HostileImu, AFerrarisTurnPlannedAtHalfItsAngleIsRefused) {
  TempDir dir;
  const std::string plan = EditedPlan(dir, kFerrarisPlan, "{id: x_rot, rotation: {axis: X, angle_deg: 360}}",
                                      "{id: x_rot, rotation: {axis: X, angle_deg: 180}}");
  ExpectRefused(dir, plan, kFerrarisData, {"turn x_rot", "the gyros integrate 359", "the plan's angle_deg is 180"});
}

// ---- 4: a hold whose gravity contradicts its mount ----

TEST(HostileImu, AFerrarisHoldAgainstItsMountIsNamed) {
  TempDir dir;
  const std::string plan =
      EditedPlan(dir, kFerrarisPlan, "{id: x_up, mount: {X: up}}", "{id: x_up, mount: {Y: up}}");
  ExpectRefused(dir, plan, kFerrarisData, {"hold x_up: its mount +Y up", "measure up along +X"});
}

// ---- 5: gyro rates clipped at +/-125 deg/s (2050 counts at 16.4 per deg/s) ----

Csv Clipped(const std::string& data) {
  Csv csv = ReadCsv(data);
  for (const char* c : {"rate_x_counts", "rate_y_counts", "rate_z_counts"})
    csv.Map(c, [](double v) { return std::clamp(v, -2050.0, 2050.0); });
  return csv;
}

// The hand session's turns mostly pass 125 deg/s: too few are left.
TEST(HostileImu, ClippedGyrosInAHandSessionAreNamedAndRefused) {
  TempDir dir;
  ExpectRefused(dir, kFreePlan, dir.Write("clipped.csv", Clipped(kFreeData).Text()),
                {"the gyros are clipped in ", "saturated at 2050 counts in rotation ", "the fit needs 8",
                 "turn more slowly"});
}

// Clipped at 3500 counts (213 deg/s) only the fastest few turns: they are
// named and left out, and the fit of the rest agrees with the clean one.
TEST(HostileImu, AFewClippedTurnsAreNamedAndLeftOut) {
  TempDir dir;
  Csv csv = ReadCsv(kFreeData);
  for (const char* c : {"rate_x_counts", "rate_y_counts", "rate_z_counts"})
    csv.Map(c, [](double v) { return std::clamp(v, -3500.0, 3500.0); });
  const std::string clipped = dir.Write("clipped.csv", csv.Text());
  const auto r = Gyrocal("fit --plan " + kFreePlan + " --data " + clipped + " --out " + dir.File("c.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("saturated at 3500 counts in rotation "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the turn was faster than the gyro's range; left out of the fit"), std::string::npos) << r.err;
  const auto c = Gyrocal("fit --plan " + kFreePlan + " --data " + kFreeData + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.err.find("saturated"), std::string::npos) << c.err;
  const YAML::Node a = YAML::LoadFile(dir.File("c.yaml")), b = YAML::LoadFile(dir.File("s.yaml"));
  for (const char* axis : {"x", "y", "z"}) {
    const YAML::Node ea = a["axes"][axis]["parameters"]["eps_K_ppm"], eb = b["axes"][axis]["parameters"]["eps_K_ppm"];
    EXPECT_LT(std::abs(ea["value"].as<double>() - eb["value"].as<double>()), 3.0 * ea["sigma"].as<double>()) << axis;
  }
}

TEST(HostileImu, AClippedFerrarisTurnIsNamedAndRefused) {
  TempDir dir;
  ExpectRefused(dir, kFerrarisPlan, dir.Write("clipped.csv", Clipped(kFerrarisData).Text()),
                {"saturated at ", " counts in station ", "_rot from ", "turn more slowly"});
}

// ---- 6: a spoilt accelerometer column is named, not blamed on a gyro ----

TEST(HostileImu, ANegatedAccelerometerIsNamed) {
  for (const std::string& data : {kFreeData, kFerrarisData}) {
    TempDir dir;
    Csv csv = ReadCsv(data);
    csv.Map("acc_x_counts", [](double v) { return -v; });
    ExpectRefused(dir, data == kFreeData ? kFreePlan : kFerrarisPlan, dir.Write("negated.csv", csv.Text()),
                  {"accelerometer x"});
  }
}

TEST(HostileImu, SwappedAccelerometerColumnsAreNamed) {
  for (const std::string& data : {kFreeData, kFerrarisData}) {
    TempDir dir;
    Csv csv = ReadCsv(data);
    csv.Swap("acc_x_counts", "acc_y_counts");
    ExpectRefused(dir, data == kFreeData ? kFreePlan : kFerrarisPlan, dir.Write("swapped.csv", csv.Text()),
                  {"accelerometer columns x and y look swapped"});
  }
}

// ---- 7: values no unit of the grade shows ----

// 5 deg/s (82 counts) added to gyro z: a bias of 18 000 deg/h, 1.8 times the
// largest a consumer gyro shows (10 000 deg/h).
TEST(HostileImu, AnImplausibleBiasIsRefusedWithAUnitOrSignHint) {
  for (const std::string& data : {kFreeData, kFerrarisData}) {
    TempDir dir;
    Csv csv = ReadCsv(data);
    csv.Map("rate_z_counts", [](double v) { return v + 82.0; });
    ExpectRefused(dir, data == kFreeData ? kFreePlan : kFerrarisPlan, dir.Write("offset.csv", csv.Text()),
                  {"gyro z", "bias_deg_h = 1", "outside its plausible range for a consumer gyro", "unit or sign"});
  }
}

// The plan's nominal 16.4 counts per deg/s written as 11: every rate reads
// 1.49 times too large, eps_K about +490 000 ppm (the limit is 100 000).
TEST(HostileImu, AnImplausibleScaleFactorIsRefusedWithAUnitOrSignHint) {
  TempDir dir;
  const std::string plan = EditedPlan(dir, kFreePlan, "rate_counts_per_deg_s: 16.4", "rate_counts_per_deg_s: 11");
  ExpectRefused(dir, plan, kFreeData, {"eps_K_ppm", "outside its plausible range", "unit or sign"});
}

// ---- the shipped sessions still fit ----

TEST(HostileImu, TheShippedSessionsStillFit) {
  TempDir dir;
  for (const auto& [plan, data] : {std::pair{kFreePlan, kFreeData}, std::pair{kFerrarisPlan, kFerrarisData}}) {
    const auto r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + dir.File("s.yaml"), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("InitGoogleLogging"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace gyrocal
