#include "calib/observations.h"

#include <cmath>
#include <unordered_map>

#include "calib/csv.h"
#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/number.h"
#include "calib/sha256.h"

namespace gyrocal {

bool ObservationOptions::IsValid(std::string* why) const {
  if (!(bin_s > 0)) {
    *why = "bin length must be positive";
    return false;
  }
  if (!(temp_constant_C >= 0)) {
    *why = "temperature tolerance must not be negative";
    return false;
  }
  return true;
}

namespace {

// Sums over the samples of one bin. Times are relative to the station's
// start, rates to the station's first used sample and temperatures to its
// first temperature, so the sums stay small and exact enough.
struct BinSums {
  int64_t n = 0;
  double t_first = 0;  // relative to station start
  double sy = 0;       // sum of (y - y_ref)
  double sdy2 = 0;     // sum of squared successive differences
  int64_t ndy = 0;
  double st = 0, stt = 0, sT = 0, stT = 0;
  void Merge(const BinSums& o) {
    if (n == 0) t_first = o.t_first;
    n += o.n;
    sy += o.sy;
    sdy2 += o.sdy2;
    ndy += o.ndy;
    st += o.st;
    stt += o.stt;
    sT += o.sT;
    stT += o.stT;
  }
};

struct StationSums {
  bool seen = false, closed = false;
  double t_start = 0;         // data time of the station's first sample
  int64_t rows = 0;           // all rows, settle included
  double y_ref = 0, T_ref = 0;
  bool have_prev = false;
  double prev_y = 0;
  double table_rate_sum = 0;  // of the data's table_rate_deg_s column
  int64_t first_line = 0;
  std::vector<BinSums> bins;
};

class Accumulator {
 public:
  Accumulator(const Plan& plan, const ObservationOptions& options)
      : plan_(plan), options_(options), dt_(1.0 / plan.sample_rate_hz), stations_(plan.stations.size()) {}

  // One sample of station si at data time t (s), rate y (deg/h), temperature T.
  void Add(int si, double t, double y, double T) {
    StationSums& s = stations_[si];
    if (!s.seen) {
      s.seen = true;
      s.t_start = t;
    }
    ++s.rows;
    const Station& st = plan_.stations[si];
    const double t_rel = t - s.t_start;
    last_used_ = false;
    if (t_rel < st.settle_s - 0.5 * dt_) return;  // settling
    last_used_ = true;
    if (s.bins.empty()) {
      s.y_ref = y;
      s.T_ref = T;
    }
    const double t_used = t_rel - (s.bins.empty() ? t_rel : s.bins.front().t_first);
    const size_t b = static_cast<size_t>(std::floor((t_used + 0.5 * dt_) / options_.bin_s));
    while (s.bins.size() <= b) {
      s.bins.emplace_back();
      s.bins.back().t_first = t_rel;
    }
    BinSums& bs = s.bins[b];
    const double yc = y - s.y_ref, Tc = T - s.T_ref;
    ++bs.n;
    bs.sy += yc;
    if (s.have_prev) {
      const double d = y - s.prev_y;
      bs.sdy2 += d * d;
      ++bs.ndy;
    }
    s.have_prev = true;
    s.prev_y = y;
    bs.st += t_rel;
    bs.stt += t_rel * t_rel;
    bs.sT += Tc;
    bs.stT += t_rel * Tc;
  }

  StationSums& station(int si) { return stations_[si]; }
  // Whether the sample just added was past the settle time.
  bool last_used() const { return last_used_; }

  std::vector<Bin> Finish() const {
    std::vector<Bin> out;
    for (size_t si = 0; si < stations_.size(); ++si) {
      const StationSums& s = stations_[si];
      const Station& st = plan_.stations[si];
      if (s.bins.empty()) continue;
      // One bin when the temperature line moves less than the tolerance over
      // the station; else bins of bin_s, a short last one joined to the one
      // before it.
      BinSums all;
      for (const auto& b : s.bins) all.Merge(b);
      std::vector<BinSums> bins;
      const double span_C = std::abs(Slope(all)) * all.n * dt_;
      if (st.temp_ramp_C_per_min == 0.0 && span_C < options_.temp_constant_C) {
        bins.push_back(all);
      } else {
        for (const auto& b : s.bins) {
          if (!bins.empty() && b.n * dt_ < 0.5 * options_.bin_s)
            bins.back().Merge(b);
          else
            bins.push_back(b);
        }
      }
      const StationKinematics kin(plan_, st);
      for (const auto& b : bins) {
        Bin o;
        o.station = static_cast<int>(si);
        o.samples = b.n;
        o.t_start_s = s.t_start + b.t_first;
        o.duration_s = b.n * dt_;
        o.omega_RA_deg_h = kin.MeanOmega_RA_deg_h(b.t_first, dt_, b.n);
        o.mean_output_deg_h = s.y_ref + b.sy / b.n;
        o.sample_var_deg_h2 = b.ndy > 0 ? b.sdy2 / (2.0 * b.ndy) : 0.0;
        const double t_mean = b.st / b.n;
        const double var_t = std::max(0.0, b.stt / b.n - t_mean * t_mean);
        const double slope = Slope(b);
        o.temp_mean_C = s.T_ref + b.sT / b.n;
        o.temp_spread_C = std::abs(slope) * std::sqrt(var_t);
        o.dTdt_C_per_min = 60.0 * slope;
        out.push_back(o);
      }
    }
    return out;
  }

 private:
  static double Slope(const BinSums& b) {
    if (b.n < 2) return 0.0;
    const double t_mean = b.st / b.n;
    const double var_t = b.stt / b.n - t_mean * t_mean;
    if (!(var_t > 0)) return 0.0;
    return (b.stT / b.n - t_mean * (b.sT / b.n)) / var_t;
  }
  const Plan& plan_;
  const ObservationOptions options_;
  const double dt_;
  std::vector<StationSums> stations_;
  bool last_used_ = false;
};

}  // namespace

Observations ReadObservations(const Plan& plan, const std::string& data_path, const ObservationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  Sha256 hash;
  DataReader data(data_path, [&](const char* p, size_t n) { hash.Update(p, n); });
  const DataColumns& cols = data.columns();
  const CsvReader& csv = data.csv();
  const bool increment = InfoOf(cols.output_kind).increment;
  if (cols.output_kind == OutputKind::kPulses && !plan.S0_arcsec_per_pulse)
    throw Error(plan.path, 0, "pulses data needs 'S0_arcsec_per_pulse' in the plan");
  const double S0 = plan.S0_arcsec_per_pulse.value_or(1.0);
  const double dt = 1.0 / plan.sample_rate_hz;

  Observations obs;
  obs.data_path = data_path;
  obs.had_temperature = cols.temp >= 0;
  Accumulator acc(plan, options);
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < plan.stations.size(); ++i) index[plan.stations[i].id] = static_cast<int>(i);

  std::vector<int> allan_slot(plan.stations.size(), -1);
  for (size_t i = 0; i < plan.stations.size(); ++i)
    if (plan.stations[i].allan) {
      allan_slot[i] = static_cast<int>(obs.allan.size());
      obs.allan.push_back({static_cast<int>(i), dt, {}});
    }
  DataRow row;
  int current = -1;
  std::string current_id;
  double prev_t = 0, t0 = 0;
  bool first = true;
  const auto line = [&] { return static_cast<int>(csv.line()); };
  while (data.Next(&row)) {
    ++obs.rows;
    const double t = row.time_s;
    if (first) t0 = t;
    // Station of the row.
    int si;
    if (cols.station >= 0) {
      if (current < 0 || row.station != current_id) {
        const auto it = index.find(std::string(row.station));
        if (it == index.end())
          throw Error(data_path, line(), "station '" + std::string(row.station) + "' is not in the plan " + plan.path);
        if (acc.station(it->second).seen)
          throw Error(data_path, line(),
                      "station '" + std::string(row.station) + "' appears again after other stations");
        if (current >= 0) acc.station(current).closed = true;
        current = it->second;
        current_id = std::string(row.station);
        acc.station(current).first_line = line();
      }
      si = current;
    } else {
      const int64_t g = std::llround((t - t0) * plan.sample_rate_hz);
      si = -1;
      for (int k = current < 0 ? 0 : current; k < static_cast<int>(plan.stations.size()); ++k) {
        const Station& st = plan.stations[k];
        if (g >= st.first_sample && g < st.first_sample + st.num_samples) {
          si = k;
          break;
        }
      }
      if (si < 0)
        throw Error(data_path, line(),
                    "time_s " + FormatDouble(t) + " is past the end of the plan's last station (the plan's timeline "
                    "starts at the first row, t = " + FormatDouble(t0) + " s)");
      if (si != current) acc.station(si).first_line = line();
      current = si;
    }
    // Sample interval: the plan's, without gaps.
    const bool same_station = !first && acc.station(si).seen;
    if (same_station) {
      const double step = t - prev_t;
      if (step > 1.5 * dt)
        throw Error(data_path, line(),
                    "station '" + plan.stations[si].id + "': gap of " + FormatDouble(step) + " s before time_s " +
                        FormatDouble(t) + " (plan sample interval " + FormatDouble(dt) + " s)");
      if (step < 0.5 * dt)
        throw Error(data_path, line(),
                    "sample interval " + FormatDouble(step) + " s does not match the plan's " +
                        FormatDouble(plan.sample_rate_hz) + " Hz");
    }
    const double step_s = first ? dt : t - prev_t;
    const double y = OutputToRate_deg_h(cols.output_kind, row.output, increment ? step_s : dt, S0);
    const Station& st = plan.stations[si];
    double T;
    if (cols.temp >= 0) {
      T = row.temp_C;
    } else {
      const double t_rel = acc.station(si).seen ? t - acc.station(si).t_start : 0.0;
      T = StationTemp_C(st, t_rel);
    }
    if (cols.table_rate >= 0) acc.station(si).table_rate_sum += row.table_rate_deg_s;
    acc.Add(si, t, y, T);
    if (allan_slot[si] >= 0 && acc.last_used()) obs.allan[allan_slot[si]].rate_deg_h.push_back(y);
    prev_t = t;
    first = false;
  }
  if (obs.rows == 0) throw Error(data_path, 0, "no data rows");
  obs.sha256 = hash.HexDigest();

  // Every station present, complete, and (with a table-rate column) at the
  // plan's rate.
  std::string missing;
  for (size_t i = 0; i < plan.stations.size(); ++i) {
    const Station& st = plan.stations[i];
    StationSums& s = acc.station(static_cast<int>(i));
    if (!s.seen) {
      missing += (missing.empty() ? "" : ", ") + st.id;
      continue;
    }
    if (s.rows < st.num_samples - 1)
      throw Error(data_path, static_cast<int>(s.first_line),
                  "station '" + st.id + "' has " + std::to_string(s.rows) + " samples; the plan's " +
                      FormatDouble(st.duration_s) + " s need " + std::to_string(st.num_samples));
    if (s.rows > st.num_samples + 1 && cols.station >= 0)
      throw Error(data_path, static_cast<int>(s.first_line),
                  "station '" + st.id + "' has " + std::to_string(s.rows) + " samples; the plan's " +
                      FormatDouble(st.duration_s) + " s give " + std::to_string(st.num_samples));
    if (cols.table_rate >= 0) {
      const double mean_rate = s.table_rate_sum / s.rows;
      if (std::abs(mean_rate - st.table_rate_deg_s) > std::max(0.01 * std::abs(st.table_rate_deg_s), 0.01))
        throw Error(data_path, static_cast<int>(s.first_line),
                    "station '" + st.id + "': the data's table_rate_deg_s averages " + FormatDouble(mean_rate) +
                        " deg/s, the plan says " + FormatDouble(st.table_rate_deg_s));
    }
  }
  if (!missing.empty()) throw Error(data_path, 0, "stations of the plan missing from the data: " + missing);
  obs.bins = acc.Finish();
  return obs;
}

std::vector<Bin> PredictedBins(const Plan& plan, const ObservationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  Accumulator acc(plan, options);
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const Station& st = plan.stations[si];
    for (int64_t j = 0; j < st.num_samples; ++j) {
      const double t = plan.SampleTime_s(st.first_sample + j);
      acc.Add(static_cast<int>(si), t, 0.0, StationTemp_C(st, j / plan.sample_rate_hz));
    }
  }
  return acc.Finish();
}

}  // namespace gyrocal
