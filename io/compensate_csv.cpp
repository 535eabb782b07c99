#include "io/compensate_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "calib/calibration.h"
#include "calib/kinematics.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/csv.h"
#include "calib/error.h"
#include "calib/compensate.h"
#include "calib/thermal_lag.h"
#include "calib/model.h"
#include "io/number.h"
#include "io/progress.h"
#include "calib/output_kind.h"

namespace gyrocal {

bool CompensateOptions::IsValid(std::string* why) const {
  if (!(dTdt_window_s > 0 && std::isfinite(dTdt_window_s))) {
    *why = "the dT/dt window must be a positive number of seconds (an infinite one is no window)";
    return false;
  }
  if (S0_arcsec_per_pulse && !(*S0_arcsec_per_pulse > 0 && std::isfinite(*S0_arcsec_per_pulse))) {
    *why = "S0_arcsec_per_pulse must be positive";
    return false;
  }
  return true;
}

namespace {

struct PendingRow {
  std::string text;          // the raw line
  size_t out_begin = 0, out_end = 0;  // the output field inside text
  std::vector<std::string> comments;  // comment lines just before it
  int64_t segment = 0;       // station run it belongs to
  std::string station;       // its id, when the data has a station column
  double t_s = 0, temp_C = 0, value = 0;
  double t_in_station_s = 0;  // since the first row of its station run
};

// Least-squares slope of temp over time for rows in a sliding window, with
// sums kept relative to a fixed time origin.
struct SlopeWindow {
  long double n = 0, st = 0, stt = 0, sy = 0, sty = 0;
  double t0 = 0;
  void Add(const PendingRow& r, int sign) {
    const long double t = r.t_s - t0;
    n += sign;
    st += sign * t;
    stt += sign * t * t;
    sy += sign * static_cast<long double>(r.temp_C);
    sty += sign * t * r.temp_C;
  }
  double Slope_C_per_s() const {
    const long double den = n * stt - st * st;
    if (n < 2 || den <= 0) return 0.0;
    return static_cast<double>((n * sty - st * sy) / den);
  }
};

// Streams the file through a sliding window: a row is emitted once the rows
// up to half a window after it are read, so dT/dt is the slope over the
// centred window, within its station run.
class CsvCompensator {
 public:
  CsvCompensator(const Spec& spec, const std::string& data_path, const std::string& out_path,
                 const CompensateOptions& options)
      : spec_(spec),
        compensator_(spec),
        path_(data_path),
        options_(options),
        data_(data_path),
        cols_(data_.columns()),
        out_(out_path),
        half_window_s_(0.5 * options.dTdt_window_s),
        lag_s_(options.temp_is_chamber && data_.columns().temp >= 0 ? spec.ThermalLag_s() : 0.0),
        lag_(lag_s_),
        progress_("compensate", FileBytes(data_path)) {
    if (cols_.output_kind == OutputKind::kPulses && !options.S0_arcsec_per_pulse)
      throw Error(data_path, 0, "pulses data needs the pulse size: give --plan or --S0-arcsec-per-pulse");
    summary_.had_temperature = cols_.temp >= 0;
    if (compensator_.GSensitive() && !options.specific_force_g)
      throw Error(data_path, 0,
                  "the spec has g-sensitivity terms: the specific force comes from the plan's stations, give --plan");
  }

  CompensateSummary Run(const std::string& provenance_comment) {
    WriteHeader(provenance_comment);
    for (;;) {
      ReadAheadOfWindow();
      if (emit_ >= End()) break;
      MoveWindow();
      EmitRow(At(emit_));
      ++emit_;
      DropBehindWindow();
    }
    if (summary_.rows == 0) throw Error(path_, 0, "no data rows");
    out_.Write(buf_);
    progress_.Finish();
    out_.Commit();
    return summary_;
  }

 private:
  int64_t End() const { return base_ + static_cast<int64_t>(rows_.size()); }
  PendingRow& At(int64_t g) { return rows_[static_cast<size_t>(g - base_)]; }

  void WriteHeader(const std::string& provenance_comment) {
    const CsvReader& reader = data_.csv();
    for (const auto& c : reader.leading_comments()) buf_ += c + "\n";
    if (!provenance_comment.empty()) buf_ += "# " + provenance_comment + "\n";
    for (size_t i = 0; i < reader.header().size(); ++i) buf_ += (i ? "," : "") + reader.header()[i];
    buf_ += "\n";
  }

  // The station of a row on the plan's timeline, from the first row.
  std::string_view TimelineStation(double t_s) {
    if (rows_seen_ == 0) t0_ = t_s;
    const int64_t g = std::llround((t_s - t0_) * options_.sample_rate_hz);
    for (const auto& st : options_.timeline)
      if (g >= st.first_sample && g < st.first_sample + st.num_samples) return st.id;
    return "(after the plan)";
  }

  // The station run of a row: a new one each time the station changes.
  void TrackStation(std::string_view s, bool check_known = true) {
    if (seen_station_ && s == last_station_) return;
    const auto& known = options_.known_stations;
    if (check_known && !known.empty() && std::find(known.begin(), known.end(), s) == known.end())
      throw Error(path_, static_cast<int>(data_.csv().line()), "station '" + std::string(s) + "' is not in the plan");
    if (seen_station_) ++segment_;
    segment_start_pending_ = true;
    seen_station_ = true;
    last_station_ = std::string(s);
  }

  bool ReadOne() {
    DataRow row;
    if (!data_.Next(&row)) return false;
    PendingRow r;
    r.t_s = row.time_s;
    r.value = row.output;
    r.temp_C = cols_.temp >= 0 ? row.temp_C : spec_.T_ref_C;
    if (cols_.station >= 0) {
      TrackStation(row.station);
      r.station = last_station_;
    } else if (!options_.timeline.empty()) {
      TrackStation(TimelineStation(row.time_s), false);
      r.station = last_station_;
    }
    ++rows_seen_;
    if (segment_start_pending_) segment_start_t_ = r.t_s;
    segment_start_pending_ = false;
    r.t_in_station_s = r.t_s - segment_start_t_;
    r.segment = segment_;
    r.text = std::string(data_.csv().Line());
    r.out_begin = row.output_offset;
    r.out_end = r.out_begin + row.output_text.size();
    r.comments = data_.csv().comments();
    rows_.push_back(std::move(r));
    return true;
  }

  // Reads until the window of `emit` is complete on the right.
  void ReadAheadOfWindow() {
    while (!eof_) {
      const int64_t last = End() - 1;
      if (last >= emit_ && (At(last).segment != At(emit_).segment || At(last).t_s > At(emit_).t_s + half_window_s_))
        break;
      if (!ReadOne()) eof_ = true;
    }
  }

  void Rebuild() {
    win_ = SlopeWindow{};
    win_.t0 = At(emit_).t_s;
    for (int64_t g = left_; g < right_; ++g) win_.Add(At(g), +1);
    removed_since_rebuild_ = 0;
  }

  // The window [left, right) about the row to emit, within its station run.
  void MoveWindow() {
    const PendingRow& e = At(emit_);
    const int64_t end = End();
    if (right_ < emit_) right_ = emit_;
    if (left_ < emit_ && At(left_).segment != e.segment) {  // new station: start afresh
      left_ = right_ = emit_;
      Rebuild();
    }
    while (right_ < end && At(right_).segment == e.segment && At(right_).t_s <= e.t_s + half_window_s_)
      win_.Add(At(right_++), +1);
    while (left_ < emit_ && (At(left_).segment != e.segment || At(left_).t_s < e.t_s - half_window_s_)) {
      win_.Add(At(left_++), -1);
      ++removed_since_rebuild_;
    }
    // The sums drift as rows come and go: start them again now and then.
    if (removed_since_rebuild_ > 4 * (right_ - left_) + 1024) Rebuild();
  }

  // Sample interval for increments: to the previous row, or to the next for
  // the first row.
  double IncrementInterval_s(const PendingRow& e) {
    if (!InfoOf(cols_.output_kind).increment) return 0;
    if (emit_ > 0) return e.t_s - prev_emitted_t_;
    if (emit_ + 1 < End()) return At(emit_ + 1).t_s - e.t_s;
    throw Error(path_, 0, "one row of increments: the sample interval cannot be known");
  }

  void EmitRow(const PendingRow& e) {
    const double dt_s = IncrementInterval_s(e);
    const double S0 = options_.S0_arcsec_per_pulse.value_or(1.0);
    double dTdt_C_per_min = cols_.temp >= 0 ? 60.0 * win_.Slope_C_per_s() : 0.0;
    double temp_C = e.temp_C;
    if (lag_s_ > 0) {  // the chamber's temperature: the gyro's is its lag
      temp_C = lag_.Next_C(e.t_s, e.temp_C);
      dTdt_C_per_min = 60.0 * (e.temp_C - temp_C) / lag_s_;
    }
    const double w_out_deg_h = OutputToRate_deg_h(cols_.output_kind, e.value, dt_s, S0);
    const Eigen::Vector3d f_g =
        options_.specific_force_g ? options_.specific_force_g(e.station, e.t_in_station_s) : Eigen::Vector3d::Zero();
    const double i_hat_deg_h = compensator_.Rate_deg_h(w_out_deg_h, temp_C, dTdt_C_per_min, f_g);
    AddToSummary(e, w_out_deg_h, i_hat_deg_h);
    for (const auto& c : e.comments) buf_ += c + "\n";
    buf_.append(e.text, 0, e.out_begin);
    AppendDouble(&buf_, RateToOutput(cols_.output_kind, i_hat_deg_h, dt_s, S0));
    buf_.append(e.text, e.out_end, std::string::npos);
    buf_ += '\n';
    if (buf_.size() > (1 << 20)) {
      out_.Write(buf_);
      buf_.clear();
      progress_.Update(data_.csv().bytes_read());
    }
    prev_emitted_t_ = e.t_s;
  }

  void AddToSummary(const PendingRow& e, double w_out_deg_h, double i_hat_deg_h) {
    if (summary_.stations.empty() || e.segment != last_summary_segment_) {
      summary_.stations.push_back({e.station, 0, 0, 0});
      last_summary_segment_ = e.segment;
    }
    auto& ss = summary_.stations.back();
    ++ss.rows;
    ss.sum_raw_deg_h += w_out_deg_h;
    ss.sum_compensated_deg_h += i_hat_deg_h;
    ++summary_.rows;
  }

  // Drops rows that are emitted and left of the window.
  void DropBehindWindow() {
    while (base_ < left_ && base_ < emit_) {
      rows_.pop_front();
      ++base_;
    }
  }

  const Spec& spec_;
  const Compensator compensator_;
  const std::string path_;
  const CompensateOptions& options_;
  DataReader data_;
  const DataColumns& cols_;
  AtomicOutput out_;
  const double half_window_s_;
  const double lag_s_;      // > 0: temp_C is the chamber's, the gyro lags it by this
  ThermalLagFilter lag_;
  Progress progress_;
  std::string buf_;
  std::deque<PendingRow> rows_;  // from the window's left edge to the last row read
  int64_t base_ = 0;             // global index of rows_.front()
  int64_t emit_ = 0, left_ = 0, right_ = 0;  // global indices: next to emit, window [left, right)
  SlopeWindow win_;
  int64_t removed_since_rebuild_ = 0;
  std::string last_station_;
  bool seen_station_ = false;
  int64_t rows_seen_ = 0;
  double t0_ = 0;  // the first row's time, the timeline's start
  double segment_start_t_ = 0;
  bool segment_start_pending_ = true;
  int64_t segment_ = 0;
  bool eof_ = false;
  double prev_emitted_t_ = 0;
  CompensateSummary summary_;
  int64_t last_summary_segment_ = -1;
};

}  // namespace

CompensateSummary CompensateCsv(const Spec& spec, const std::string& data_path, const std::string& out_path,
                                const CompensateOptions& options, const std::string& provenance_comment) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  return CsvCompensator(spec, data_path, out_path, options).Run(provenance_comment);
}

void SetPlanOptions(const Plan& plan, CompensateOptions* options) {
  for (const Station& st : plan.stations) {
    options->known_stations.push_back(st.id);
    options->timeline.push_back({st.id, st.first_sample, st.num_samples});
  }
  options->sample_rate_hz = plan.sample_rate_hz;
  options->temp_is_chamber = plan.temperature_source == TemperatureSource::kChamber;
  options->specific_force_g = PlanSpecificForce(plan);
  if (!options->S0_arcsec_per_pulse) options->S0_arcsec_per_pulse = plan.S0_arcsec_per_pulse;
}

std::optional<Plan> ReadCompensationPlan(const Calibration& c, const std::string& plan_path, double max_samples) {
  if (plan_path.empty()) return std::nullopt;
  if (c.sensor == Sensor::kImu)
    throw Error(plan_path, 0,
                "an IMU's compensation takes no plan (its accelerometers give the specific force); nothing written");
  Plan plan = ReadPlan(plan_path, max_samples);
  if (plan.sensor != c.sensor)
    throw Error(plan_path, 0,
                c.sensor == Sensor::kTriad ? "a triad's spec needs a triad's plan (sensor: triad); nothing written"
                                           : "one gyro's spec needs one gyro's plan, and this is a triad's (sensor: "
                                             "triad); nothing written");
  return plan;
}

namespace {

std::string NoTemperatureNote(const Spec& spec, const std::string& data_path) {
  char note[600];
  std::snprintf(note, sizeof note, "%s has no temp_C column: compensated at T_ref = %g C, dT/dt = 0",
                data_path.c_str(), spec.T_ref_C);
  return note;
}

bool HasRateOfTemperatureTerm(const TriadSpec& t) {
  for (const Spec& s : t.axes)
    if (s.Param("bias_Tdot_deg_h_per_C_min").value != 0.0) return true;
  return false;
}

}  // namespace

CompensateSummary CompensateCalibrationCsv(const Calibration& c, const std::string& data_path,
                                           const std::string& out_path, const Plan* plan, CompensateOptions options,
                                           const std::string& provenance_comment) {
  if (c.sensor == Sensor::kImu) {
    CompensateSummary summary;
    summary.rows = CompensateImuCsv(*c.imu, data_path, out_path);
    return summary;
  }
  if (plan) SetPlanOptions(*plan, &options);
  if (c.sensor == Sensor::kTriad) {
    CompensateSummary summary = CompensateTriadCsv(c.triad, data_path, out_path, options, provenance_comment);
    if (HasRateOfTemperatureTerm(c.triad))
      summary.notes.push_back("a triad is compensated at dT/dt = 0: the bias_Tdot term is not applied");
    return summary;
  }
  CompensateSummary summary = CompensateCsv(c.gyro, data_path, out_path, options, provenance_comment);
  if (!summary.had_temperature) summary.notes.push_back(NoTemperatureNote(c.gyro, data_path));
  return summary;
}

}  // namespace gyrocal
