#include "io/plan_io.h"

#include <cmath>
#include <filesystem>
#include <set>
#include "io/atomic_file.h"
#include "calib/error.h"
#include "calib/spec.h"
#include "calib/frames.h"
#include "calib/triad.h"
#include "io/number.h"
#include "io/yaml_util.h"
#include "io/spec_io.h"

namespace gyrocal {

namespace {

Eigen::Vector3d ReadDirection(const YAML::Node& node, const std::string& what, const std::string& path) {
  const std::string name = ReadString(node, what, path);
  const auto dir = DirectionInL(name);
  if (!dir)
    throw Error(path, LineOf(node),
                what + ": unknown direction '" + name + "' (up, down, east, west, north, south)");
  return *dir;
}

// A triad's unit axes X, Y, Z stand where a single gyro's IRX, IRY, IRA do.
std::optional<CaseAxis> MountAxis(const std::string& name, Sensor sensor) {
  if (sensor == Sensor::kSingle) return CaseAxisFromName(name);
  if (name == "X") return CaseAxis::kIRX;
  if (name == "Y") return CaseAxis::kIRY;
  if (name == "Z") return CaseAxis::kIRA;
  return std::nullopt;
}

void ReadMount(const YAML::Node& node, const std::string& sid, const std::string& path, Sensor sensor,
               Station* st) {
  const std::string what = "station '" + sid + "' mount";
  const std::string names = sensor == Sensor::kSingle ? "IRX, IRY, IRA" : "X, Y, Z";
  RequireMap(node, what, path);
  if (node.size() != 2) throw Error(path, LineOf(node), what + " must name exactly two of " + names);
  CaseAxis axes[2];
  Eigen::Vector3d dirs[2];
  int k = 0;
  for (const auto& kv : node) {
    const std::string axis_name = kv.first.Scalar();
    const auto axis = MountAxis(axis_name, sensor);
    if (!axis) throw Error(path, LineOf(kv.first), what + ": unknown case axis '" + axis_name + "' (" + names + ")");
    axes[k] = *axis;
    dirs[k] = ReadDirection(kv.second, what + " " + axis_name, path);
    st->mount_text += (k ? ", " : "") + axis_name + " " + kv.second.Scalar();
    ++k;
  }
  std::string why;
  const auto C = MountRotation(axes[0], dirs[0], axes[1], dirs[1], &why);
  if (!C) throw Error(path, LineOf(node), what + ": " + why);
  st->C_L_RA0 = *C;
}

// offset_from_table_axis_m: [x, y, z]
Eigen::Vector3d ReadOffset(const YAML::Node& node, const std::string& what, const std::string& path) {
  if (!node.IsSequence() || node.size() != 3) throw Error(path, LineOf(node), what + " must be [x, y, z] in m");
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r(i) = ReadNumberIn(node[i], what, InputRange("offset_m"), path);
  return r;
}

// fit.exclude: [ID or ID:T0-T1, ...]
void ReadFitExclude(const YAML::Node& list, const std::string& path, std::vector<StationExclusion>* out) {
  if (!list.IsSequence()) throw Error(path, LineOf(list), "'fit.exclude' must be a list of ID or ID:T0-T1");
  for (const YAML::Node& item : list) {
    StationExclusion e;
    std::string why;
    if (!ParseStationExclusion(ReadString(item, "'fit.exclude'", path), &e, &why))
      throw Error(path, LineOf(item), "'fit.exclude': " + why);
    out->push_back(e);
  }
}

// fit: {fix: [NAME or NAME=VALUE, ...], free: [NAME, ...], exclude: [ID or ID:T0-T1, ...]}
void ReadFitTerms(const YAML::Node& fit, const std::string& path, Plan* plan) {
  TermSettings* terms = &plan->fit_terms;
  std::vector<StationExclusion>* exclude = &plan->fit_exclude;
  RequireMap(fit, "'fit'", path);
  CheckKeys(fit, {"fix", "free", "exclude"}, "'fit'", path);
  if (fit["exclude"]) ReadFitExclude(fit["exclude"], path, exclude);
  std::vector<GivenSetting> given;
  std::vector<bool> is_fix;
  for (const char* key : {"fix", "free"}) {
    const YAML::Node list = fit[key];
    if (!list) continue;
    if (!list.IsSequence()) throw Error(path, LineOf(list), std::string("'fit.") + key + "' must be a list of names");
    for (const YAML::Node& item : list) {
      given.push_back({ReadString(item, std::string("'fit.") + key + "'", path),
                       path + ":" + std::to_string(LineOf(item)) + ": 'fit." + key + "'"});
      is_fix.push_back(std::string(key) == "fix");
    }
  }
  RefuseRepeatedTerms(given);
  for (size_t i = 0; i < given.size(); ++i) {
    if (plan->sensor == Sensor::kTriad)  // checked when each gyro's settings are made
      (is_fix[i] ? plan->triad_fix : plan->triad_free).push_back(given[i].text);
    else if (is_fix[i])
      ApplyFixSetting(given[i].text, given[i].where, terms);
    else
      ApplyFreeSetting(given[i].text, given[i].where, terms);
  }
}

// equipment: {table_rate_ppm, table_rate_offset_deg_s, tilt_mrad,
// temperature_C}, standard uncertainties (not negative).
void ReadEquipment(const YAML::Node& e, const std::string& path, Equipment* out) {
  RequireMap(e, "'equipment'", path);
  CheckKeys(e, {"table_rate_ppm", "table_rate_offset_deg_s", "tilt_mrad", "temperature_C"}, "'equipment'", path);
  // Standard uncertainties: the ranges start at 0.
  const auto read = [&](const char* key, const char* range, std::optional<double>* v) {
    if (e[key]) *v = ReadNumberIn(e[key], std::string("'equipment.") + key + "'", InputRange(range), path);
  };
  read("table_rate_ppm", "table_rate_ppm", &out->table_rate_ppm);
  read("table_rate_offset_deg_s", "table_rate_offset_deg_s", &out->table_rate_offset_deg_s);
  read("tilt_mrad", "tilt_mrad", &out->tilt_mrad);
  read("temperature_C", "temperature_uncertainty_C", &out->temperature_C);
}

// temperature: {source: sensor|chamber, log_chamber, noise_C}: what the
// data's temp_C is, and what a simulation writes. The lag is a single
// gyro's for now: a triad's plan refuses the keys that ask for it.
void ReadTemperatureSource(const YAML::Node& t, const std::string& path, Plan* plan) {
  RequireMap(t, "'temperature'", path);
  CheckKeys(t, {"source", "log_chamber", "noise_C"}, "'temperature'", path);
  plan->temperature_source_given = true;
  if (t["log_chamber"]) plan->log_chamber = ReadBool(t["log_chamber"], "'temperature.log_chamber'", path);
  if (t["noise_C"])
    plan->temperature_noise_C =
        ReadNumberIn(t["noise_C"], "'temperature.noise_C'", InputRange("temperature_uncertainty_C"), path);
  if (t["source"]) {
    const std::string source = ReadString(t["source"], "'temperature.source'", path);
    if (source == "sensor")
      plan->temperature_source = TemperatureSource::kSensor;
    else if (source == "chamber")
      plan->temperature_source = TemperatureSource::kChamber;
    else
      throw Error(path, LineOf(t["source"]),
                  "'temperature.source' must be sensor (the gyro's own temperature) or chamber, not '" + source + "'");
  }
  const bool chamber = plan->temperature_source == TemperatureSource::kChamber;
  if (plan->sensor == Sensor::kTriad && (chamber || plan->log_chamber))
    throw Error(path, LineOf(t[chamber ? "source" : "log_chamber"]),
                std::string("'temperature.") + (chamber ? "source: chamber" : "log_chamber") +
                    "': the gyro's thermal lag behind the chamber is a single gyro's for now, not a triad's; fit the "
                    "triad on its gyros' own temperatures (source: sensor)");
  if (chamber && plan->log_chamber)
    throw Error(path, LineOf(t["log_chamber"]),
                "'temperature.log_chamber' with source: chamber: temp_C is then the chamber's already; with "
                "log_chamber temp_C is the gyro's sensor and temp_chamber_C the chamber's (source: sensor)");
}

}  // namespace

namespace {

// sensor, grade and g_sensitivity: what is tested, and the model it gets.
void ReadSensor(const YAML::Node& root, const std::string& path, Plan* plan) {
  const std::string sensor = ReadSensorKind(root, path);  // not imu: ReadPlan refused it
  plan->sensor = sensor == "triad" ? Sensor::kTriad : Sensor::kSingle;
  if (root["grade"] && !ParseGrade(ReadString(root["grade"], "'grade'", path), &plan->grade))
    throw Error(path, LineOf(root["grade"]), "'grade' must be navigation, tactical, industrial or consumer");
  // A triad is tested for its linear g-terms whatever its grade: the test
  // costs nothing where a term is absent (it comes out not significant,
  // with its bound), and a tactical MEMS triad's real g-sensitivity was
  // otherwise dropped unseen.
  plan->g_sensitivity = plan->sensor == Sensor::kTriad ? GSensitivity::kLinear : DefaultGSensitivity(plan->grade);
  if (root["g_sensitivity"] &&
      !ParseGSensitivity(ReadString(root["g_sensitivity"], "'g_sensitivity'", path), &plan->g_sensitivity))
    throw Error(path, LineOf(root["g_sensitivity"]), "'g_sensitivity' must be none, linear or quadratic");
  ApplyGSensitivity(plan->g_sensitivity, &plan->fit_terms);
}

// site, sample rate, reference temperature, settle time, pulse size.
void ReadSiteAndTiming(const YAML::Node& root, const std::string& path, Plan* plan) {
  const YAML::Node site = root["site"];
  if (!site) throw Error(path, 0, "missing 'site' (with latitude_deg)");
  RequireMap(site, "'site'", path);
  plan->latitude_deg = ReadNumberIn(site["latitude_deg"], "'site.latitude_deg'", InputRange("latitude_deg"), path);
  plan->sample_rate_hz =
      ReadNumberIn(root["sample_rate_hz"], "'sample_rate_hz'", InputRange("sample_rate_hz"), path);
  if (root["T_ref_C"]) plan->T_ref_C = ReadNumberIn(root["T_ref_C"], "'T_ref_C'", InputRange("temperature_C"), path);
  if (root["settle_s"]) plan->settle_s = ReadNumberIn(root["settle_s"], "'settle_s'", InputRange("settle_s"), path);
  if (root["S0_arcsec_per_pulse"])
    plan->S0_arcsec_per_pulse = ReadNumberIn(root["S0_arcsec_per_pulse"], "'S0_arcsec_per_pulse'",
                                             InputRange("S0_arcsec_per_pulse"), path);
}

// A station's optional number under key, in range, or fallback.
double StationNumber(const YAML::Node& sn, const char* key, const char* range, double fallback,
                     const std::string& sw, const std::string& path) {
  if (!sn[key]) return fallback;
  return ReadNumberIn(sn[key], sw + " '" + key + "'", InputRange(range), path);
}

// The station's timing, temperature and table numbers, each in its range.
void ReadStationNumbers(const YAML::Node& sn, const Plan& plan, const std::string& sw, const std::string& path,
                        Station* st) {
  st->table_rate_deg_s = StationNumber(sn, "table_rate_deg_s", "table_rate_deg_s", 0.0, sw, path);
  st->duration_s = ReadNumberIn(sn["duration_s"], sw + " 'duration_s'", InputRange("duration_s"), path);
  st->settle_s = StationNumber(sn, "settle_s", "settle_s", plan.settle_s, sw, path);
  st->temp_C = StationNumber(sn, "temp_C", "temperature_C", plan.T_ref_C, sw, path);
  st->temp_ramp_C_per_min = StationNumber(sn, "temp_ramp_C_per_min", "temp_ramp_C_per_min", 0.0, sw, path);
  st->alpha0_deg = StationNumber(sn, "alpha0_deg", "angle_deg", 0.0, sw, path);
  if (st->settle_s >= st->duration_s)
    throw Error(path, st->line, sw + ": settle time " + MessageNumber(st->settle_s) + " s leaves nothing of its " +
                                    MessageNumber(st->duration_s) + " s");
  if (st->duration_s * plan.sample_rate_hz < 0.5)
    throw Error(path, LineOf(sn["duration_s"]), sw + ": 'duration_s' is shorter than one sample");
}

// A station's own log (`data: FILE`, relative to the plan file's folder):
// an allan station's alone, since only its samples' noise is read from it.
void ReadOwnLog(const YAML::Node& node, const std::string& sw, const std::string& path, Station* st) {
  st->data_line = LineOf(node);
  st->data_text = ReadString(node, sw + " 'data'", path);
  if (st->data_text.empty()) throw Error(path, st->data_line, sw + " 'data': an empty file name");
  if (!st->allan)
    throw Error(path, st->data_line,
                sw + " 'data': only an allan station (allan: true) reads its own log; the other stations are "
                     "fitted from the main log (--data)");
  const std::filesystem::path p(st->data_text);
  st->data_path = p.is_absolute() ? p.string() : (std::filesystem::path(path).parent_path() / p).string();
}

// One station of the plan (offset_m: the plan's offset from the table axis).
Station ReadStation(const YAML::Node& sn, const Plan& plan, const Eigen::Vector3d& offset_m, const std::string& path) {
  RequireMap(sn, "station", path);
  Station st;
  st.line = LineOf(sn);
  st.id = ReadString(sn["id"], "station 'id' (line " + std::to_string(st.line) + ")", path);
  CheckStationId(st.id, path, LineOf(sn["id"]));
  const std::string sw = "station '" + st.id + "'";
  CheckKeys(sn, {"id", "mount", "table_rate_deg_s", "table_axis", "duration_s", "settle_s", "temp_C",
                 "temp_ramp_C_per_min", "alpha0_deg", "allan", "offset_from_table_axis_m", "note", "data"},
            sw, path);
  if (!sn["mount"]) throw Error(path, st.line, sw + ": missing 'mount'");
  ReadMount(sn["mount"], st.id, path, plan.sensor, &st);
  if (sn["table_axis"]) st.table_axis_L = ReadDirection(sn["table_axis"], sw + " table_axis", path);
  ReadStationNumbers(sn, plan, sw, path, &st);
  st.offset_from_table_axis_RA_m =
      sn["offset_from_table_axis_m"]
          ? ReadOffset(sn["offset_from_table_axis_m"], sw + " 'offset_from_table_axis_m'", path)
          : offset_m;
  if (sn["allan"]) st.allan = ReadBool(sn["allan"], sw + " 'allan'", path);
  if (sn["data"]) ReadOwnLog(sn["data"], sw, path, &st);
  return st;
}

}  // namespace

Plan ReadPlan(const std::string& path, double max_samples) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_plan", kPlanMajorVersion, path);
  if (root["allan_data"])
    throw Error(path, LineOf(root["allan_data"]),
                "'allan_data': name the Allan station's own log in that station, 'data: FILE' (docs/formats.md)");
  // An IMU's plan is named as such before its own keys read as unknown.
  if (ReadSensorKind(root, path) == "imu")
    throw Error(path, LineOf(root["sensor"]),
                "an IMU plan (sensor: imu) is for gyrocal fit and plan check (docs/imu.md), not here");
  CheckKeys(root, {"gyrocal_plan", "sensor", "name", "description", "determines", "site", "sample_rate_hz", "T_ref_C",
                   "settle_s", "S0_arcsec_per_pulse", "fit", "grade", "g_sensitivity", "offset_from_table_axis_m",
                   "equipment", "temperature", "stations"},
            "plan", path);
  Plan plan;
  plan.path = path;
  if (root["name"]) plan.name = ReadString(root["name"], "'name'", path);
  ReadSiteAndTiming(root, path, &plan);
  ReadSensor(root, path, &plan);
  if (root["equipment"]) ReadEquipment(root["equipment"], path, &plan.equipment);
  if (root["temperature"]) ReadTemperatureSource(root["temperature"], path, &plan);
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  if (root["offset_from_table_axis_m"])
    offset_m = ReadOffset(root["offset_from_table_axis_m"], "'offset_from_table_axis_m'", path);
  if (root["fit"]) ReadFitTerms(root["fit"], path, &plan);
  if (plan.sensor == Sensor::kTriad) TriadTermSettings(plan.fit_terms, plan.triad_fix, plan.triad_free, path + ": 'fit'");
  const YAML::Node stations = root["stations"];
  if (!stations || !stations.IsSequence() || stations.size() == 0)
    throw Error(path, LineOf(stations), "'stations' must be a non-empty list");
  std::set<std::string> ids;
  Plan sized = plan;  // its stations not yet counted in int64 samples, which could overflow
  for (const auto& sn : stations) {
    sized.stations.push_back(ReadStation(sn, plan, offset_m, path));
    const Station& st = sized.stations.back();
    if (!ids.insert(st.id).second) throw Error(path, st.line, "duplicate station id '" + st.id + "'");
  }
  CheckPlanSize(sized, max_samples);
  for (Station& st : sized.stations) plan.Append(std::move(st));
  return plan;
}

std::string PlanToYaml(const Plan& plan) {
  using J = nlohmann::ordered_json;
  J j = J::object();
  j["gyrocal_plan"] = kPlanMajorVersion;
  const bool triad = plan.sensor == Sensor::kTriad;
  if (triad) j["sensor"] = "triad";
  j["name"] = plan.name;
  j["site"] = J{{"latitude_deg", plan.latitude_deg}};
  j["sample_rate_hz"] = plan.sample_rate_hz;
  j["T_ref_C"] = plan.T_ref_C;
  j["settle_s"] = plan.settle_s;
  if (plan.S0_arcsec_per_pulse) j["S0_arcsec_per_pulse"] = *plan.S0_arcsec_per_pulse;
  j["grade"] = GradeName(plan.grade);
  j["g_sensitivity"] = GSensitivityName(plan.g_sensitivity);
  if (plan.temperature_source_given) {
    j["temperature"] = J{{"source", plan.temperature_source == TemperatureSource::kChamber ? "chamber" : "sensor"}};
    if (plan.log_chamber) j["temperature"]["log_chamber"] = true;
    if (plan.temperature_noise_C > 0) j["temperature"]["noise_C"] = plan.temperature_noise_C;
  }
  J stations = J::array();
  for (const Station& st : plan.stations) {
    J s = J::object();
    s["id"] = st.id;
    s["mount"] = J{{triad ? "Z" : "IRA", DirectionName(st.C_L_RA0.col(2))},
                   {triad ? "X" : "IRX", DirectionName(st.C_L_RA0.col(0))}};
    const Eigen::Vector3d& r = st.offset_from_table_axis_RA_m;
    if (r != Eigen::Vector3d::Zero()) s["offset_from_table_axis_m"] = J::array({r(0), r(1), r(2)});
    s["table_axis"] = DirectionName(st.table_axis_L);
    s["table_rate_deg_s"] = st.table_rate_deg_s;
    s["duration_s"] = st.duration_s;
    s["settle_s"] = st.settle_s;
    s["temp_C"] = st.temp_C;
    s["temp_ramp_C_per_min"] = st.temp_ramp_C_per_min;
    s["alpha0_deg"] = st.alpha0_deg;
    s["allan"] = st.allan;
    if (st.HasOwnLog()) s["data"] = st.data_text;
    stations.push_back(s);
  }
  j["stations"] = stations;
  return JsonToYaml(j);
}

void WritePlan(const Plan& plan, const std::string& path) { WriteFileAtomic(path, PlanToYaml(plan)); }

}  // namespace gyrocal
