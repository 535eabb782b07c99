#include "io/observations_io.h"

#include <cmath>
#include <future>
#include <optional>
#include <unordered_map>

#include "calib/bin_accumulator.h"
#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/saturation.h"
#include "calib/time_checks.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "calib/samples.h"
#include "io/csv.h"
#include "io/log_import.h"
#include "io/number.h"
#include "io/own_logs.h"
#include "io/progress.h"
#include "io/sha256.h"
#include "calib/output_kind.h"

namespace gyrocal {

namespace {

// Missing samples a fit bridges in a row (a DAQ's dropped samples); a longer
// gap is an error.
constexpr int64_t kMaxMissingInARow = 10;

// The output column as the saturation check sees it: its values as written,
// in their unit.
SaturationColumn ScannedColumn(const std::string& name, OutputKind kind, double dt_s, double S0_arcsec_per_pulse) {
  const double deg_s_per_unit = units::DegHToDegS(OutputToRate_deg_h(kind, 1.0, dt_s, S0_arcsec_per_pulse));
  switch (kind) {
    case OutputKind::kRateDegS: return {name, "deg/s", deg_s_per_unit};
    case OutputKind::kRateDegH: return {name, "deg/h", deg_s_per_unit};
    case OutputKind::kRateRadS: return {name, "rad/s", deg_s_per_unit};
    case OutputKind::kDthetaDeg: return {name, "deg", deg_s_per_unit};
    case OutputKind::kPulses: return {name, "pulses", deg_s_per_unit};
  }
  return {name, "", deg_s_per_unit};
}

// One pass over a data file: each row's station (by its column, or by the
// plan's timeline from the first row), its sample interval checked, its
// output as a rate into the bin accumulator.
class ObservationReader {
 public:
  ObservationReader(const Plan& plan, const std::string& data_path, const ObservationOptions& options)
      : plan_(plan),
        path_(data_path),
        data_(data_path, [this](const char* p, size_t n) { hash_.Update(p, n); }, options.axis),
        cols_(data_.columns()),
        acc_(plan, options),
        dt_(1.0 / plan.sample_rate_hz),
        time_unit_(data_path, data_.csv().header()[cols_.time], plan.sample_rate_hz, 1.0,
                   [](const std::string& unit) {
                     return "convert the log with gyrocal import --plan PLAN --in LOG --columns time_" + unit +
                            "=time_s --out LOG.csv, which reads the column as " + unit;
                   }),
        saturation_(ScannedColumn(data_.csv().header()[cols_.output], cols_.output_kind, dt_,
                                  plan.S0_arcsec_per_pulse.value_or(1.0))),
        progress_(options.report_progress ? std::make_optional<Progress>("reading " + data_path, FileBytes(data_path))
                                          : std::nullopt) {
    if (cols_.output_kind == OutputKind::kPulses && !plan.S0_arcsec_per_pulse)
      throw Error(plan.path, 0, "pulses data needs 'S0_arcsec_per_pulse' in the plan");
    for (size_t i = 0; i < plan.stations.size(); ++i) index_[plan.stations[i].id] = static_cast<int>(i);
    SetStationsRead(options.own_log_station);
    obs_.data_path = data_path;
    for (const std::string& c : data_.csv().leading_comments())
      if (auto record = ImportRecordFromComment(c)) obs_.imported = std::move(record);
    obs_.had_temperature = cols_.temp >= 0;
    obs_.had_table_rate = cols_.table_rate >= 0;
    obs_.had_chamber_temperature = cols_.temp_chamber >= 0;
    obs_.header_line = data_.csv().line();
    if (obs_.had_chamber_temperature) CheckChamberColumn(options);
    allan_slot_ = AddAllanStations(plan, &obs_);
    obs_.missing_samples.assign(plan.stations.size(), 0);
  }

  Observations Read() {
    DataRow row;
    while (data_.Next(&row)) {
      ++obs_.rows;
      if (first_) t0_ = row.time_s;
      time_unit_.Add(row.time_s, Line());
      const int si = cols_.station >= 0 ? StationByColumn(row.station) : StationByTimeline(row.time_s);
      AddRow(si, row);
      prev_t_ = row.time_s;
      first_ = false;
      if (progress_) progress_->Update(data_.csv().bytes_read());
    }
    if (progress_) progress_->Finish();
    if (obs_.rows == 0) throw Error(path_, 0, "no data rows");
    time_unit_.Finish();
    obs_.first_time_s = t0_;
    obs_.sha256 = hash_.HexDigest();
    CheckStations();
    RefuseSaturated();
    obs_.bins = acc_.Finish();
    obs_.faults = acc_.Faults();
    obs_.repeats = repeats_.Finish();
    return std::move(obs_);
  }

 private:
  int Line() const { return static_cast<int>(data_.csv().line()); }

  // Which stations this file holds: the main log every one but those with
  // their own log (`data:`), an own log its station alone; and where each
  // starts on this file's timeline, the others left out of it.
  void SetStationsRead(const std::string& own_log_station) {
    own_log_station_ = own_log_station;
    if (!own_log_station.empty() && plan_.FindStation(own_log_station) < 0)
      throw Error(plan_.path, 0, "the plan has no station '" + own_log_station + "'");
    int64_t first = 0;
    for (const Station& st : plan_.stations) {
      const bool read = own_log_station.empty() ? !st.HasOwnLog() : st.id == own_log_station;
      reads_.push_back(read);
      local_first_.push_back(first);
      if (read) first += st.num_samples;
    }
  }

  // A row of a station this file does not hold: the plan says where it is.
  [[noreturn]] void RefuseStationOfOtherLog(const Station& st) {
    if (own_log_station_.empty())
      throw Error(path_, Line(),
                  "station '" + st.id + "' is read from its own log " + st.data_path + " (the plan " + plan_.path +
                      ", line " + std::to_string(st.data_line) + ", 'data'), not from this file");
    throw Error(path_, Line(),
                "station '" + st.id + "' in the own log of station '" + own_log_station_ +
                    "' (the plan's 'data'), which holds that station alone");
  }

  // temp_chamber_C beside temp_C: temp_C is then the gyro's own sensor, and
  // the lag between the two is measured (estimators/thermal_lag_fit.h). A
  // plan that calls temp_C the chamber's contradicts it, and the
  // measurement is a single gyro's for now.
  void CheckChamberColumn(const ObservationOptions& options) const {
    const int line = static_cast<int>(obs_.header_line);
    if (!options.axis.empty())
      throw Error(path_, line,
                  "temp_chamber_C: the gyro's thermal lag behind the chamber is measured for a single gyro only for "
                  "now, not for a triad's gyros; leave the column out (rename it) to fit the triad on temp_C");
    if (cols_.temp < 0)
      throw Error(path_, line,
                  "temp_chamber_C without temp_C: the chamber's temperature is measured against the gyro's own "
                  "sensor in temp_C; with the chamber's alone, name it temp_C and set temperature: {source: "
                  "chamber} in the plan");
    if (plan_.temperature_source == TemperatureSource::kChamber)
      throw Error(path_, line,
                  "the data has temp_C and temp_chamber_C, and the plan " + plan_.path +
                      " says temp_C is the chamber's (temperature: {source: chamber}): with both columns temp_C is "
                      "the gyro's own sensor and the lag is measured between them; set temperature: {source: "
                      "sensor} (or leave it out)");
  }

  int StationByColumn(std::string_view id) {
    if (current_ >= 0 && id == current_id_) return current_;
    const auto it = index_.find(std::string(id));
    if (it == index_.end())
      throw Error(path_, Line(), "station '" + std::string(id) + "' is not in the plan " + plan_.path);
    if (!reads_[it->second]) RefuseStationOfOtherLog(plan_.stations[it->second]);
    if (acc_.station(it->second).seen)
      throw Error(path_, Line(), "station '" + std::string(id) + "' appears again after other stations");
    if (current_ >= 0) acc_.station(current_).closed = true;
    current_ = it->second;
    current_id_ = std::string(id);
    acc_.station(current_).first_line = Line();
    return current_;
  }

  int StationByTimeline(double t) {
    const int64_t g = std::llround((t - t0_) * plan_.sample_rate_hz);
    int si = -1;
    for (int k = current_ < 0 ? 0 : current_; k < static_cast<int>(plan_.stations.size()); ++k) {
      const Station& st = plan_.stations[k];
      if (reads_[k] && g >= local_first_[k] && g < local_first_[k] + st.num_samples) {
        si = k;
        break;
      }
    }
    if (si < 0)
      throw Error(path_, Line(),
                  "time_s " + MessageNumber(t) + " is past the end of the plan's last station (the plan's timeline "
                  "starts at the first row, t = " + MessageNumber(t0_) + " s)");
    if (si != current_) acc_.station(si).first_line = Line();
    current_ = si;
    return si;
  }

  // Sample interval within a station: the plan's, with up to
  // kMaxMissingInARow samples missing (counted; the bins use the samples
  // present). A longer gap is named as the station's fault, and the bins use
  // what remains either side.
  void CheckStep(int si, double t) {
    StationSums& sums = acc_.station(si);
    if (first_ || !sums.seen) return;
    const double step = t - prev_t_;
    if (step < 0.5 * dt_)
      throw Error(path_, Line(),
                  "sample interval " + MessageNumber(step) + " s does not match the plan's " +
                      MessageNumber(plan_.sample_rate_hz) + " Hz");
    const int64_t missing = MissingInStep(step, dt_);
    if (missing == 0) return;
    if (missing > kMaxMissingInARow)
      acc_.AddGap(si, prev_t_, t);
    else
      sums.missing += missing;
  }

  // A sample no gyro gives (1e300 in a field) would reach the fit as an
  // infinite cost and end in the solver's report: refused at its line.
  void RefuseImpossible(double rate_deg_h, const DataRow& row) const {
    if (!(std::abs(rate_deg_h) <= kBeyondAnyGyro_deg_h))
      throw Error(path_, Line(),
                  "a rate of " + MessageNumber(rate_deg_h) + " deg/h (" + MessageNumber(row.output) +
                      " as read): beyond any gyro's range (1e15 deg/h): a corrupt field");
    if (cols_.temp >= 0 && !(row.temp_C >= -273.15 && row.temp_C <= 1000))
      throw Error(path_, Line(), "temp_C " + MessageNumber(row.temp_C) + ": no temperature a gyro is tested at");
  }

  void AddRow(int si, const DataRow& row) {
    const double t = row.time_s;
    CheckStep(si, t);
    const double step_s = first_ ? dt_ : t - prev_t_;
    const bool increment = InfoOf(cols_.output_kind).increment;
    const double y = OutputToRate_deg_h(cols_.output_kind, row.output, increment ? step_s : dt_,
                                        plan_.S0_arcsec_per_pulse.value_or(1.0));
    RefuseImpossible(y, row);
    StationSums& sums = acc_.station(si);
    // Without a temp_C column, the plan's setpoint (and ramp) stand in.
    const double T =
        cols_.temp >= 0 ? row.temp_C : StationTemp_C(plan_.stations[si], sums.seen ? t - sums.t_start : 0.0);
    const double table = cols_.table_rate >= 0 ? row.table_rate_deg_s : BinAccumulator::kNoTableRate;
    if (cols_.table_rate >= 0) sums.table_rate_sum += row.table_rate_deg_s;
    const double chamber = cols_.temp_chamber >= 0 ? row.temp_chamber_C : BinAccumulator::kNoChamber;
    const SampleUse use = acc_.Add(si, t, y, T, table, chamber);
    if (use != SampleUse::kUsed) return;
    saturation_.Add(t, row.output, plan_.stations[si].id);
    repeats_.Add(si, t - sums.t_start, row.output);  // times from the station's start, as gaps_s
    if (allan_slot_[si] >= 0) AddAllanSample(obs_.allan[allan_slot_[si]], sums, y);
  }

  // A clipped output reads the range limit, not the rate: no fit rests on
  // it. The stations are named, and how to leave them out.
  void RefuseSaturated() {
    const std::vector<SaturationRun> runs = saturation_.Finish();
    if (runs.empty()) return;
    std::string what, exclude;
    for (const SaturationRun& r : runs) {
      what += (what.empty() ? "" : "; ") + SaturationNote(r);
      const std::string option = "--exclude " + r.label;
      if ((exclude + ",").find(option + ",") == std::string::npos) exclude += (exclude.empty() ? "" : " ") + option;
    }
    const int si = plan_.FindStation(runs.front().label);
    throw Error(path_, si >= 0 ? static_cast<int>(acc_.station(si).first_line) : 0,
                what + ": the gyro was at the end of its range there, so those samples are not its rate; leave the "
                "station(s) out (" + exclude + ", or the plan's fit.exclude), or keep the plan's rates "
                "within the gyro's range (saturation)");
  }

  // The Allan station's samples, raw (its analysis scans them itself), a
  // new run after a gap.
  static void AddAllanSample(AllanSamples& allan, const StationSums& sums, double y) {
    if (sums.pending.back().after_gap && !allan.rate_deg_h.empty())
      allan.run_starts.push_back(static_cast<int64_t>(allan.rate_deg_h.size()));
    allan.rate_deg_h.push_back(y);
  }

  // Every station present, complete, and (with a table-rate column) at the
  // plan's rate.
  void CheckStations() {
    std::string missing;
    for (size_t i = 0; i < plan_.stations.size(); ++i) {
      const Station& st = plan_.stations[i];
      const StationSums& s = acc_.station(static_cast<int>(i));
      if (s.exclude_all || !reads_[i]) continue;  // left out, or in another log: absent here
      if (!s.seen) {
        missing += (missing.empty() ? "" : ", ") + st.id;
        continue;
      }
      const int line = static_cast<int>(s.first_line);
      // The plan's duration is nominal: a station holds what the data holds,
      // but not under half of it.
      const int64_t held = s.rows + s.missing;
      if (2 * held < st.num_samples)
        throw Error(path_, line,
                    "station '" + st.id + "' holds " + std::to_string(held) + " samples (" +
                        MessageNumber(held * dt_) + " s), under half of the plan's " + MessageNumber(st.duration_s) +
                        " s (" + std::to_string(st.num_samples) + " samples)");
      obs_.missing_samples[i] = s.missing;
      if (cols_.table_rate >= 0) {
        const double mean_rate = s.table_rate_sum / s.rows;
        if (std::abs(mean_rate - st.table_rate_deg_s) > std::max(0.01 * std::abs(st.table_rate_deg_s), 0.01))
          throw Error(path_, line,
                      "station '" + st.id + "': the data's table_rate_deg_s averages " + MessageNumber(mean_rate) +
                          " deg/s, the plan says " + MessageNumber(st.table_rate_deg_s));
      }
    }
    if (!missing.empty()) throw Error(path_, 0, "stations of the plan missing from the data: " + missing);
  }

  const Plan& plan_;
  const std::string path_;
  Sha256 hash_;
  DataReader data_;
  const DataColumns& cols_;
  BinAccumulator acc_;
  const double dt_;
  TimeUnitCheck time_unit_;  // ms under a time_s header, named
  SaturationScan saturation_;  // of the used samples' output, as written
  RepeatScan repeats_;         // of the same
  std::optional<Progress> progress_;
  std::unordered_map<std::string, int> index_;
  Observations obs_;
  std::vector<int> allan_slot_;
  std::string own_log_station_;
  std::vector<bool> reads_;             // per plan station: whether this file holds it
  std::vector<int64_t> local_first_;    // its first sample on this file's timeline
  int current_ = -1;
  std::string current_id_;
  double prev_t_ = 0, t0_ = 0;
  bool first_ = true;
};

}  // namespace

Observations ReadObservations(const Plan& plan, const std::string& data_path, const ObservationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  return ObservationReader(plan, data_path, options).Read();
}

namespace {

// A triad's frozen stream: where every gyro column's runs of repeats meet
// (calib/frozen.h), in each gyro's faults.
void PutFrozenSpans(const std::array<Observations*, 3>& gyros, double dt_s) {
  const std::vector<RepeatSpan> spans = FrozenSpans({gyros[0]->repeats, gyros[1]->repeats, gyros[2]->repeats}, dt_s);
  for (const RepeatSpan& f : spans)
    for (Observations* obs : gyros)
      if (static_cast<size_t>(f.station) < obs->faults.size())
        obs->faults[f.station].frozen_s.push_back({f.t0_s, f.t1_s});
}

}  // namespace

std::array<std::vector<Observations>, 3> ReadTriadObservations(const Plan& triad_plan,
                                                               const std::vector<std::string>& data_paths,
                                                               const ObservationOptions& options) {
  // Each gyro's column is read by the single gyro's reader, with its checks;
  // y and z beside x, which is read on this thread and shows the progress.
  // An error comes out as the passes in turn would give it: x's, then y's.
  auto read_axis = [&](int i) {
    ObservationOptions axis = options;
    axis.axis = kTriadAxisNames[i];
    axis.report_progress = options.report_progress && i == 0;
    const Plan gyro_plan = GyroPlan(triad_plan, i);
    return ReadPlanRuns(gyro_plan, data_paths, axis);
  };
  auto y = std::async(std::launch::async, read_axis, 1);
  auto z = std::async(std::launch::async, read_axis, 2);
  std::array<std::vector<Observations>, 3> runs;
  runs[0] = read_axis(0);  // should it throw, the futures wait for their passes first
  runs[1] = y.get();
  runs[2] = z.get();
  for (size_t r = 0; r < runs[0].size(); ++r)
    PutFrozenSpans({&runs[0][r], &runs[1][r], &runs[2][r]}, 1.0 / triad_plan.sample_rate_hz);
  return runs;
}

}  // namespace gyrocal
