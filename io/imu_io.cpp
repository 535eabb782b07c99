#include "io/imu_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/params.h"
#include "calib/units.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/sha256.h"
#include "io/spec_sections_json.h"
#include "io/triad_spec_io.h"
#include "io/yaml_util.h"

namespace gyrocal {

using J = nlohmann::ordered_json;

bool IsImuPlanFile(const std::string& path) {
  try {
    const YAML::Node root = LoadYamlFile(path);  // bounded: not a device read whole
    return root.IsMap() && root["sensor"] && root["sensor"].IsScalar() && root["sensor"].Scalar() == "imu";
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

void ReadImuSite(const YAML::Node& root, const std::string& path, ImuPlan* plan) {
  const YAML::Node site = root["site"];
  if (!site) throw Error(path, 0, "missing 'site' (with latitude_deg)");
  RequireMap(site, "'site'", path);
  CheckKeys(site, {"latitude_deg", "height_m", "gravity_m_s2", "name"}, "'site'", path);
  if (!site["latitude_deg"])
    throw Error(path, LineOf(site), "'site' lacks latitude_deg: the fit takes out the Earth rate the gyros see at "
                                    "each pose by it (needed with gravity_m_s2 too)");
  plan->latitude_deg = ReadNumberIn(site["latitude_deg"], "'site.latitude_deg'", InputRange("latitude_deg"), path);
  if (site["height_m"]) plan->height_m = ReadNumberIn(site["height_m"], "'site.height_m'", InputRange("height_m"), path);
  char text[160];
  if (site["gravity_m_s2"]) {
    plan->gravity_m_s2 = ReadNumber(site["gravity_m_s2"], "'site.gravity_m_s2'", path);
    if (!(plan->gravity_m_s2 > 9.7 && plan->gravity_m_s2 < 9.9))
      throw Error(path, LineOf(site["gravity_m_s2"]), "'site.gravity_m_s2' is " + MessageNumber(plan->gravity_m_s2) +
                                                          ": it must lie in (9.7, 9.9) m/s^2 (a value in g, or "
                                                          "in ft/s^2, is not one)");
    plan->gravity_source = "the plan's site.gravity_m_s2";
    return;
  }
  plan->gravity_m_s2 = NormalGravity_m_s2(plan->latitude_deg, plan->height_m);
  std::snprintf(text, sizeof text,
                "WGS 84 normal gravity at latitude %g deg, height %g m (Somigliana, NIMA TR8350.2 eq. 4-1, 4-3)",
                plan->latitude_deg, plan->height_m);
  plan->gravity_source = text;
}

void ReadImuDetector(const YAML::Node& root, const std::string& path, ImuPlan* plan) {
  if (root["initial_static_s"])
    plan->initial_static_s = ReadNumberIn(root["initial_static_s"], "'initial_static_s'", InputRange("pose_s"), path);
  if (!(plan->initial_static_s >= 5))
    throw Error(path, LineOf(root["initial_static_s"]), "'initial_static_s' must be at least 5 s");
  if (const YAML::Node st = root["static"]) {
    RequireMap(st, "'static'", path);
    CheckKeys(st, {"min_s", "window_s"}, "'static'", path);
    if (st["min_s"]) plan->static_min_s = ReadNumber(st["min_s"], "'static.min_s'", path);
    if (st["window_s"]) plan->static_window_s = ReadNumber(st["window_s"], "'static.window_s'", path);
    if (!(plan->static_min_s > 0) || !(plan->static_window_s > 0) || plan->static_window_s > plan->static_min_s)
      throw Error(path, LineOf(st), "'static' needs 0 < window_s <= min_s");
  }
  if (const YAML::Node n = root["nominal"]) {
    RequireMap(n, "'nominal'", path);
    CheckKeys(n, {"acc_counts_per_m_s2", "rate_counts_per_deg_s", "zero_counts"}, "'nominal'", path);
    if (n["acc_counts_per_m_s2"])
      plan->acc_counts_per_m_s2 = ReadNumberIn(n["acc_counts_per_m_s2"], "'nominal.acc_counts_per_m_s2'",
                                               InputRange("acc_per_m_s2"), path);
    if (n["rate_counts_per_deg_s"])
      plan->rate_counts_per_deg_s = ReadNumberIn(n["rate_counts_per_deg_s"], "'nominal.rate_counts_per_deg_s'",
                                                 InputRange("rate_per_deg_s"), path);
    if (n["zero_counts"]) plan->zero_counts = ReadNumber(n["zero_counts"], "'nominal.zero_counts'", path);
  }
  if (const YAML::Node s = root["session"]) {
    RequireMap(s, "'session'", path);
    CheckKeys(s, {"poses", "pose_s", "rotation_deg_s", "acc_noise_m_s2"}, "'session'", path);
    if (s["poses"]) {
      const double poses = ReadNumber(s["poses"], "'session.poses'", path);
      if (!(poses >= 2 && poses <= 1e5 && poses == std::floor(poses)))
        throw Error(path, LineOf(s["poses"]), "'session.poses' must be a whole number in [2, 1e5], not " + MessageNumber(poses));
      plan->session.poses = static_cast<int>(poses);
    }
    if (s["pose_s"]) plan->session.pose_s = ReadNumberIn(s["pose_s"], "'session.pose_s'", InputRange("pose_s"), path);
    if (s["rotation_deg_s"])
      plan->session.rotation_deg_s =
          ReadNumberIn(s["rotation_deg_s"], "'session.rotation_deg_s'", InputRange("rotation_deg_s"), path);
    if (s["acc_noise_m_s2"])
      plan->session.acc_noise_m_s2 =
          ReadNumberIn(s["acc_noise_m_s2"], "'session.acc_noise_m_s2'", InputRange("acc_noise_m_s2"), path);
    if (plan->session.poses < 2 || !(plan->session.pose_s > 0) || !(plan->session.rotation_deg_s > 0))
      throw Error(path, LineOf(s), "'session' needs poses >= 2, pose_s > 0 and rotation_deg_s > 0");
  }
}

}  // namespace

namespace {

Eigen::Vector3d CaseAxis(const std::string& name, const YAML::Node& node, const std::string& path) {
  const int i = name == "X" ? 0 : name == "Y" ? 1 : name == "Z" ? 2 : -1;
  if (i < 0) throw Error(path, LineOf(node), "'" + name + "' is not a case axis (X, Y or Z)");
  return Eigen::Vector3d::Unit(i);
}

// A turn, {axis: X, angle_deg: 360}: the angle's size; its sense is found
// from the data.
ImuStation ReadImuTurn(const YAML::Node& r, const std::string& path, ImuStation st) {
  RequireMap(r, "'" + st.id + ".rotation'", path);
  CheckKeys(r, {"axis", "angle_deg"}, "'" + st.id + ".rotation'", path);
  st.rotation = true;
  st.axis_case = CaseAxis(ReadString(r["axis"], "'" + st.id + ".rotation.axis'", path), r["axis"], path);
  const double angle_deg = ReadNumberIn(r["angle_deg"], "'" + st.id + ".rotation.angle_deg'", InputRange("angle_deg"), path);
  if (!(angle_deg > 0))
    throw Error(path, LineOf(r), "'" + st.id + "': a turn needs angle_deg > 0 (its size; the sense of the turn is "
                                 "found from the data)");
  st.angle_deg = angle_deg;
  return st;
}

// A hold's mount, one or two axes named: the one up or down gives the hold's
// up; a second must be horizontal (north, east, ...), never up or down too.
void ReadImuHold(const YAML::Node& m, const std::string& path, ImuStation* st) {
  std::string vertical;
  for (const auto& kv : m) {
    const std::string axis = kv.first.Scalar(), dir = kv.second.Scalar();
    if (dir != "up" && dir != "down") continue;
    if (!vertical.empty())
      throw Error(path, LineOf(kv.first),
                  "station '" + st->id + "': the mount names two axes vertical (" + vertical + " and " + axis + ": " +
                      dir + "): one axis is up or down; the other, if given, is horizontal. An axis named twice, "
                      "or two axes up, cannot both hold");
    vertical = axis + ": " + dir;
    st->up_case = (dir == "up" ? 1.0 : -1.0) * CaseAxis(axis, kv.first, path);
  }
  if (vertical.empty())
    throw Error(path, LineOf(m), "station '" + st->id + "': the mount must name the axis that is up or down");
}

// A separate static log (a gyro plan's allan station `data:`): an IMU
// session's noise comes from its own log's still intervals, so none is read.
void RefuseOwnLog(const YAML::Node& n, const std::string& key, const std::string& path) {
  if (!n) return;
  throw Error(path, LineOf(n),
              "'" + key + "': an IMU plan (sensor: imu) has no Allan station to read from a separate log; its gyros' "
              "noise comes from the session log's still intervals (initial_static_s); a gyro or triad plan's "
              "allan station takes 'data: FILE'");
}

// A hold, {id, mount: {X: up}}, or a turn, {id, rotation: {axis: X, angle_deg: 360}}.
ImuStation ReadImuStation(const YAML::Node& n, const std::string& path) {
  RequireMap(n, "a station", path);
  RefuseOwnLog(n["data"], "data", path);
  CheckKeys(n, {"id", "mount", "rotation", "description"}, "a station", path);
  ImuStation st;
  st.id = ReadString(n["id"], "a station's 'id'", path);
  st.line = LineOf(n);
  CheckStationId(st.id, path, st.line);
  if (n["rotation"] && n["mount"])
    throw Error(path, st.line, "station '" + st.id + "' has both a mount and a rotation: a hold has a mount, a turn a "
                               "rotation; give one");
  if (const YAML::Node r = n["rotation"]) return ReadImuTurn(r, path, st);
  const YAML::Node m = n["mount"];
  if (!m || !m.IsMap()) throw Error(path, st.line, "station '" + st.id + "' needs a mount ({X: up}) or a rotation");
  ReadImuHold(m, path, &st);
  return st;
}

}  // namespace

ImuPlan ReadImuPlan(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_plan", 1, path);
  RefuseOwnLog(root["allan_data"], "allan_data", path);
  RefuseOwnLog(root["data"], "data", path);
  if (root["temperature"])
    throw Error(path, LineOf(root["temperature"]),
                "'temperature' (the gyro's thermal lag behind the chamber) is a single gyro's for now, not an "
                "IMU's: a session without a table holds no temperature terms");
  CheckKeys(root, {"gyrocal_plan", "sensor", "procedure", "name", "description", "site", "sample_rate_hz",
                   "initial_static_s", "static", "nominal", "grade", "g_sensitivity", "session", "stations"},
            "plan", path);
  ImuPlan plan;
  plan.path = path;
  if (root["name"]) plan.name = ReadString(root["name"], "'name'", path);
  const std::string procedure = root["procedure"] ? ReadString(root["procedure"], "'procedure'", path) : "";
  if (procedure != "free_rotation" && procedure != "known_rotations")
    throw Error(path, LineOf(root["procedure"]), "an IMU plan needs 'procedure: free_rotation' or known_rotations");
  if (procedure == "known_rotations") {
    plan.procedure = ImuProcedure::kKnownRotations;
    const YAML::Node st = root["stations"];
    if (!st || !st.IsSequence()) throw Error(path, LineOf(st), "known_rotations needs 'stations' (holds and turns)");
    for (const auto& n : st) {
      plan.stations.push_back(ReadImuStation(n, path));
      for (size_t j = 0; j + 1 < plan.stations.size(); ++j)
        if (plan.stations[j].id == plan.stations.back().id)
          throw Error(path, plan.stations.back().line, "duplicate station id '" + plan.stations.back().id + "'");
    }
  }
  // A free rotation finds its poses in the data: a stations list would be
  // read by nobody, and looks obeyed.
  if (plan.procedure == ImuProcedure::kFreeRotation && root["stations"])
    throw Error(path, LineOf(root["stations"]),
                "'stations' is known_rotations' (holds and turns named by a station column): free_rotation finds "
                "its poses in the data; leave the list out, or set procedure: known_rotations");
  ReadImuSite(root, path, &plan);
  plan.sample_rate_hz = ReadNumberIn(root["sample_rate_hz"], "'sample_rate_hz'", InputRange("sample_rate_hz"), path);
  ReadImuDetector(root, path, &plan);
  if (root["grade"] && !ParseGrade(ReadString(root["grade"], "'grade'", path), &plan.grade))
    throw Error(path, LineOf(root["grade"]), "'grade' must be navigation, tactical, industrial or consumer");
  if (root["g_sensitivity"] &&
      !ParseGSensitivity(ReadString(root["g_sensitivity"], "'g_sensitivity'", path), &plan.g_sensitivity))
    throw Error(path, LineOf(root["g_sensitivity"]), "'g_sensitivity' must be none, linear or quadratic");
  return plan;
}

namespace {

const char* UnitSuffix(AccelUnit u) { return AccelUnitSuffix(u); }
const char* UnitSuffix(GyroUnit u) { return GyroUnitSuffix(u); }

// The first unit of `units` whose three columns prefix_x_<u> .. prefix_z_<u>
// (u its suffix) the header has, with the columns; none when it has none.
template <typename Unit, size_t N>
std::optional<Unit> FindTriple(const CsvReader& r, const std::string& prefix, const std::array<Unit, N>& units,
                               std::array<int, 3>* cols) {
  for (const Unit unit : units) {
    const std::string u = UnitSuffix(unit);
    const int x = r.Column(prefix + "_x_" + u);
    if (x < 0) continue;
    for (int i = 0; i < 3; ++i) {
      (*cols)[i] = r.Column(prefix + "_" + kTriadAxisNames[i] + "_" + u);
      if ((*cols)[i] < 0)
        throw Error(r.path(), 0, "the header has " + prefix + "_x_" + u + " but no " + prefix + "_" +
                                     kTriadAxisNames[i] + "_" + u);
    }
    return unit;
  }
  return std::nullopt;
}

// A sample no IMU gives (1e300 in a field): compensated, it came out
// 6e298 deg/s with exit 0. Beyond 1e15 deg/h, 1e6 g or a 32-bit count, in
// the log's own unit: far past a unit mix-up, which the fit names.
void RefuseImpossibleSample(const CsvReader& r, const ImuSamples& s) {
  constexpr double kCounts = 4294967296.0, kBeyondAnyAccel_m_s2 = 1e6 * kStandardGravity_m_s2;
  const std::optional<double> deg_h = DegHPerGyroUnit(s.rate_unit);
  const double rate_max = deg_h ? kBeyondAnyGyro_deg_h / *deg_h : kCounts;
  const double acc_max = s.acc_unit == AccelUnit::kMS2 ? kBeyondAnyAccel_m_s2
                         : s.acc_unit == AccelUnit::kG ? kBeyondAnyAccel_m_s2 / kStandardGravity_m_s2
                                                       : kCounts;
  for (int i = 0; i < 3; ++i) {
    const double w = s.rate[i].back(), a = s.acc[i].back();
    const char* what = !(std::abs(w) <= rate_max) ? "rate_" : !(std::abs(a) <= acc_max) ? "acc_" : nullptr;
    if (!what) continue;
    const bool rate = what[0] == 'r';
    throw Error(s.path, static_cast<int>(r.line()),
                std::string(what) + kTriadAxisNames[i] + " " + MessageNumber(rate ? w : a) + " " +
                    (rate ? GyroUnitText(s.rate_unit) : AccelUnitText(s.acc_unit)) +
                    ": beyond any IMU's range: a corrupt field");
  }
}

// A temp_C field, in the range a plan's temperature may take.
double ReadTemperature(const CsvReader& r, int column) {
  const double t = r.Number(column);
  const NumberRange& range = InputRange("temperature_C");
  if (!(t >= range.min && t <= range.max))
    throw Error(r.path(), static_cast<int>(r.line()),
                "temp_C " + MessageNumber(t) + " is not a temperature in degC (K, or degF?)");
  return t;
}

}  // namespace

ImuSamples ReadImuSamples(const std::string& path) {
  CsvReader r(path);
  ImuSamples s;
  s.path = path;
  const int t = r.Column("time_s");
  if (t < 0) throw Error(path, 0, "an IMU log needs a time_s column");
  std::array<int, 3> acc{}, rate{};
  const std::optional<AccelUnit> au = FindTriple(r, "acc", kAccelUnits, &acc);
  const std::optional<GyroUnit> ru = FindTriple(r, "rate", kGyroUnits, &rate);
  if (!au) throw Error(path, 0, "an IMU log needs acc_x_<u> .. acc_z_<u> columns, u = m_s2, g or counts");
  if (!ru) throw Error(path, 0, "an IMU log needs rate_x_<u> .. rate_z_<u> columns, u = deg_s, rad_s, deg_h or counts");
  s.acc_unit = *au;
  s.rate_unit = *ru;
  const int station = r.Column("station"), temp = r.Column("temp_C");
  std::map<std::string, int, std::less<>> names;
  while (r.Next()) {
    if (station >= 0) {
      const std::string_view id = r.Field(station);
      int index = -1;
      if (!id.empty()) {
        auto it = names.find(id);
        if (it == names.end()) {
          it = names.emplace(std::string(id), static_cast<int>(s.station_names.size())).first;
          s.station_names.emplace_back(id);
        }
        index = it->second;
      }
      s.station.push_back(index);
    }
    const double time = r.Number(t);
    RefuseTimeBeyondAnyClock(path, r.line(), time, r.Field(t));
    if (!s.t_s.empty() && !(time > s.t_s.back()))
      throw Error(path, static_cast<int>(r.line()), "time_s does not increase (" + std::to_string(time) + ")");
    s.t_s.push_back(time);
    s.line.push_back(r.line());
    for (int i = 0; i < 3; ++i) s.acc[i].push_back(r.Number(acc[i])), s.rate[i].push_back(r.Number(rate[i]));
    if (temp >= 0) s.temp_C.push_back(ReadTemperature(r, temp));
    RefuseImpossibleSample(r, s);
  }
  if (s.size() < 100) throw Error(path, 0, "an IMU log needs at least 100 rows, this one has " + std::to_string(s.size()));
  return s;
}

void WriteImuSamples(const ImuSamples& s, const std::string& path) {
  const bool stations = !s.station.empty();
  std::string out = stations ? "station,time_s" : "time_s";
  for (const char* prefix : {"acc", "rate"})
    for (int i = 0; i < 3; ++i)
      out += std::string(",") + prefix + "_" + kTriadAxisNames[i] + "_" +
             (prefix[0] == 'a' ? AccelUnitSuffix(s.acc_unit) : GyroUnitSuffix(s.rate_unit));
  out += "\n";
  char line[256];
  for (size_t k = 0; k < s.size(); ++k) {
    if (stations) out += (s.station[k] >= 0 ? s.station_names[s.station[k]] : std::string()) + ",";
    std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s[k], s.acc[0][k], s.acc[1][k],
                  s.acc[2][k], s.rate[0][k], s.rate[1][k], s.rate[2][k]);
    out += line;
  }
  WriteFileAtomic(path, out);
}

}  // namespace gyrocal
