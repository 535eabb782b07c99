#include "io/observations_io.h"

#include <cmath>
#include <unordered_map>

#include "calib/bin_accumulator.h"
#include "calib/error.h"
#include "calib/kinematics.h"
#include "io/csv.h"
#include "io/number.h"
#include "io/sha256.h"
#include "calib/output_kind.h"

namespace gyrocal {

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
  BinAccumulator acc(plan, options);
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < plan.stations.size(); ++i) index[plan.stations[i].id] = static_cast<int>(i);

  const std::vector<int> allan_slot = AddAllanStations(plan, &obs);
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

}  // namespace gyrocal
