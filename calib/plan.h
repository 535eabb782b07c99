// plan.h: the test plan (DESIGN §4) and its timeline.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/params.h"

namespace gyrocal {

inline constexpr int kPlanMajorVersion = 1;

struct Station {
  std::string id;
  int line = 0;                       // line of the station in the plan file
  std::string mount_text;             // e.g. "IRA up, IRX east"
  Eigen::Matrix3d C_L_RA0;            // case axes in L at table angle 0
  Eigen::Vector3d table_axis_L = Eigen::Vector3d::UnitZ();
  double table_rate_deg_s = 0.0;      // right-handed about table_axis
  double duration_s = 0.0;
  double settle_s = 0.0;              // dropped at the start by a fit
  double temp_C = 0.0;                // setpoint at the station's start
  double temp_ramp_C_per_min = 0.0;
  double alpha0_deg = 0.0;
  // Where the unit sits off the table axis, case axes (the plan's
  // offset_from_table_axis_m): a turning table then adds a centripetal force.
  Eigen::Vector3d offset_from_table_axis_RA_m = Eigen::Vector3d::Zero();
  bool allan = false;
  // An allan station's own log (the plan's `data:`), read for its samples
  // alone instead of the main log: as written, and resolved against the
  // plan file's folder; its line in the plan. Empty: the main log holds it.
  std::string data_text, data_path;
  int data_line = 0;
  bool HasOwnLog() const { return !data_path.empty(); }
  int64_t num_samples = 0;            // round(duration_s * sample_rate_hz)
  int64_t first_sample = 0;           // global index of the first sample
};

// A station, or a span of one, left out of a fit (`fit.exclude` in the
// plan, --exclude on the command line): "ID" or "ID:T0-T1", the span in
// seconds from the station's first sample. A span is a gap: the samples
// either side stay.
struct StationExclusion {
  std::string station;
  std::optional<std::array<double, 2>> span_s;  // none: the whole station
  std::string Text() const;
};
// Parses "ID" or "ID:T0-T1"; false (with why) when it is neither.
bool ParseStationExclusion(const std::string& text, StationExclusion* out, std::string* why);

struct Plan;
// The plan's fit.exclude, then each of texts ("ID" or "ID:T0-T1"). Throws
// Error, its message led by `what` (e.g. "--exclude"), for a text that is
// neither or names a station the plan lacks.
std::vector<StationExclusion> MergedExclusions(const Plan& plan, const std::vector<std::string>& texts,
                                               const std::string& what);

// The test equipment's own standard uncertainties (type B), the plan's
// `equipment`: each is propagated into every fitted sigma.
struct Equipment {
  std::optional<double> table_rate_ppm;           // the table's rate, relative
  std::optional<double> table_rate_offset_deg_s;  // an offset of the table's rate
  std::optional<double> tilt_mrad;                // the table's level, about each horizontal axis
  std::optional<double> temperature_C;            // the chamber's temperature
  bool Any() const { return table_rate_ppm || table_rate_offset_deg_s || tilt_mrad || temperature_C; }
};

// What the data's temp_C is (the plan's `temperature: {source: ...}`): the
// gyro's own sensor (the default), or the chamber's, which the gyro's
// temperature follows with a first-order lag (calib/thermal_lag.h).
enum class TemperatureSource { kSensor, kChamber };

// A single-axis gyro, a triad (calib/triad.h), or an IMU (calib/imu.h): the
// `sensor` of a plan or a spec. A plan of this type is never kImu (an IMU's
// plan is an ImuPlan); a spec may be any (calib/calibration.h).
enum class Sensor { kSingle, kTriad, kImu };
const char* SensorName(Sensor sensor);  // "single", "triad", "imu": the files' `sensor`

struct Plan {
  std::string path;
  // A triad plan's mounts name the unit's axes X, Y, Z, held in the
  // stations' C_L_RA0 (calib/triad.h's GyroPlan gives each gyro's plan).
  Sensor sensor = Sensor::kSingle;
  // GyroPlan's: which gyro of the triad this one-axis plan is (0 x, 1 y,
  // 2 z), so that messages name its parameters as the triad's spec does;
  // -1 for a single gyro's plan.
  int triad_axis = -1;
  std::string name;
  double latitude_deg = 0.0;
  double sample_rate_hz = 0.0;
  double T_ref_C = 25.0;
  double settle_s = 5.0;
  std::optional<double> S0_arcsec_per_pulse;
  std::vector<Station> stations;
  // The plan's `fit: {fix: [...], free: [...]}`: terms held or always
  // estimated (the command line's --fix and --free override them).
  TermSettings fit_terms = DefaultTermSettings();
  std::vector<StationExclusion> fit_exclude;  // the plan's `fit.exclude`
  // A triad's plan keeps its fit.fix and fit.free as written (they may
  // name one gyro: calib/triad.h TriadTermSettings); fit_terms is then the
  // base every gyro starts from.
  std::vector<std::string> triad_fix, triad_free;
  // The gyro's grade (`grade`): the plausible ranges of the fitted values.
  Grade grade = Grade::kTactical;
  // The g-terms the model has (`g_sensitivity`; default from the grade).
  GSensitivity g_sensitivity = GSensitivity::kNone;
  Equipment equipment;
  TemperatureSource temperature_source = TemperatureSource::kSensor;
  // Whether the plan says `temperature:` at all (a plan without it is
  // written back without it).
  bool temperature_source_given = false;
  // `temperature.log_chamber`: a simulated log also writes the chamber's
  // temperature, temp_chamber_C, beside the gyro's sensor in temp_C (the
  // fit then measures the lag between them).
  bool log_chamber = false;
  // `temperature.noise_C`: the white noise of the simulated temperature
  // sensors, degC per sample (1-sigma); simulation only, 0 none.
  double temperature_noise_C = 0.0;

  // Index of the station with this id, or -1.
  int FindStation(const std::string& id) const;
  // The stations' ids, in plan order (bins and messages name stations by them).
  std::vector<std::string> StationIds() const;
  int64_t TotalSamples() const;
  // Appends a station after the others: its num_samples from its duration at
  // the plan's sample rate, its first_sample where the last one ended.
  void Append(Station station);
  // Time of a global sample index: stations run back to back from t = 0.
  double SampleTime_s(int64_t global_index) const { return global_index / sample_rate_hz; }
};

// The plan of the stations the main log holds (those without their own
// log), back to back as that log holds them; and the plan of station si
// alone, as its own log holds it (from t = 0). Either keeps the plan's
// other settings.
Plan MainLogPlan(const Plan& plan);
Plan OwnLogPlan(const Plan& plan, int si);
bool HasOwnLogs(const Plan& plan);
// The plan of one log: the main log's (station_id empty) or station_id's
// alone. Throws Error naming the plan for an id it lacks.
Plan LogPlan(const Plan& plan, const std::string& station_id);

// Whether a station id is one of letters, digits and _ - + . : (ids name CSV
// columns and output files: no comma, quote, space, slash or control
// character), 1 to 200 characters.
bool IsSafeStationId(const std::string& id);

// What a plan asks to be recorded, before anything is read: the samples
// (duration_s * sample_rate_hz, in double: a plan's numbers may overflow an
// int64) per station, their sum, and the bytes they fill at 8 a sample
// (what the Allan station and a simulation keep per sample).
struct PlanSize {
  double total_samples = 0;
  double largest_samples = 0;
  std::string largest_station;
  double Bytes() const { return 8 * total_samples; }
};
PlanSize EstimatePlanSize(const Plan& plan);
// The samples a plan may hold unless told otherwise (--max-samples): 2e9
// (16 GB at 8 bytes a sample).
inline constexpr double kDefaultMaxSamples = 2e9;
// Throws Error, naming the plan, its largest station and the estimate
// ("this plan holds 1e+14 samples, about 800 TB; more than --max-samples
// 2e+09"), when the plan holds more than max_samples.
void CheckPlanSize(const Plan& plan, double max_samples);

// Name of a unit vector of L (up, down, east, west, north, south), or "".
std::string DirectionName(const Eigen::Vector3d& v_L);

}  // namespace gyrocal
