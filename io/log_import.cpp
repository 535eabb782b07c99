#include "io/log_import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/samples.h"
#include "calib/units.h"
#include "io/number.h"

namespace gyrocal {

namespace {

// The signal the plateaus are found in, deg/s: the measured table rate, or
// the gyro output itself.
std::vector<double> StillSignal(const RawLog& log, double S0_arcsec_per_pulse) {
  std::vector<double> x;
  const double dt = log.sample_interval_s;
  for (const RawSample& s : log.samples)
    x.push_back(log.has_table_rate ? s.table_rate_deg_s
                                   : units::DegHToDegS(OutputToRate_deg_h(log.output_kind, s.output, dt,
                                                                          S0_arcsec_per_pulse)));
  return x;
}

bool PlanHasSetpoints(const Plan& plan) {
  for (const Station& st : plan.stations)
    if (st.temp_C != plan.stations.front().temp_C) return true;
  return false;
}

// Every plateau found, with the station it was taken for.
std::string PlateauList(const Plan& plan, const ImportResult& r) {
  std::string out;
  for (const auto& u : r.plateaus)
    out += "\n  " + r.logs[u.log].path + ": " + MessageNumber(u.plateau.t_begin_s) + " .. " + MessageNumber(u.plateau.t_end_s) +
           " s, mean " + MessageNumber(u.plateau.mean) + " deg/s" +
           (u.plateau.station >= 0 ? " (" + plan.stations[u.plateau.station].id + ")" : " (no station)");
  return out.empty() ? " none" : out;
}

// Whether the plateaus match more of the plan with every rate negated than
// as it is: the log's table (or gyro) counts the other way.
bool CountsTheOtherWay(const Plan& plan, const std::vector<Plateau>& found, const MatchOptions& o) {
  Plan flipped = plan;
  for (Station& st : flipped.stations) st.table_rate_deg_s *= -1;
  std::vector<Plateau> as_is = found, negated = found;
  for (Plateau& p : as_is) p.station = -1;
  for (Plateau& p : negated) p.station = -1;
  const int n = static_cast<int>(plan.stations.size());
  return MatchStations(flipped, 0, n, o, &negated) > MatchStations(plan, 0, n, o, &as_is);
}

std::string SignHint(bool other_way, bool of_table_rate) {
  if (!other_way) return "";
  return std::string("; the log's rates match the plan's with the other sign: a ") +
         (of_table_rate ? "table" : "gyro") + " counting the other way? use -NAME in --columns (sign)";
}

ImportedStation Span(const RawLog& log, size_t which, int station, int64_t begin, int64_t end) {
  ImportedStation s;
  s.station = station;
  s.log = which;
  s.begin = begin;
  s.end = end;
  s.t_start_s = log.samples[begin].time_s;
  s.t_end_s = log.samples[end - 1].time_s;
  s.samples = end - begin;
  double rate = 0, temp = 0;
  for (int64_t i = begin; i < end; ++i) {
    rate += log.samples[i].table_rate_deg_s;
    temp += log.samples[i].temp_C;
    if (i > begin) s.missing += MissingInStep(log.samples[i].time_s - log.samples[i - 1].time_s, log.sample_interval_s);
  }
  if (log.has_table_rate) s.table_rate_deg_s = rate / static_cast<double>(s.samples);
  if (log.has_temp) s.temp_C = temp / static_cast<double>(s.samples);
  return s;
}

// The stations of a log with a station column, by name, in plan order.
void StationsByColumn(const Plan& plan, const RawLog& log, size_t which, int* next, ImportResult* r) {
  size_t i = 0;
  while (i < log.samples.size()) {
    size_t j = i;
    while (j < log.samples.size() && log.stations[j] == log.stations[i]) ++j;
    const int si = plan.FindStation(log.stations[i]);
    if (si < 0)
      throw Error(log.path, static_cast<int>(log.samples[i].line),
                  "station '" + log.stations[i] + "' is not in the plan " + plan.path);
    r->stations.push_back(Span(log, which, si, static_cast<int64_t>(i), static_cast<int64_t>(j)));
    *next = std::max(*next, si + 1);
    i = j;
  }
}

void StationsByPlateaus(const Plan& plan, const RawLog& log, size_t which, int* next, ImportResult* r) {
  const double dt = log.sample_interval_s;
  const std::vector<double> x = StillSignal(log, plan.S0_arcsec_per_pulse.value_or(1.0));
  std::vector<double> t;
  for (const RawSample& s : log.samples) t.push_back(s.time_s);
  const int smooth = std::max(1, static_cast<int>(std::lround(0.25 / dt)));
  const double noise = DifferenceNoise(x) / std::sqrt(static_cast<double>(smooth));
  double shortest = INFINITY;
  for (const Station& st : plan.stations) shortest = std::min(shortest, st.duration_s);
  std::vector<Plateau> plateaus =
      FindPlateaus(t, x, std::max(1.0, 0.4 * shortest), std::max(log.has_table_rate ? 0.02 : 0.05, 6.0 * noise),
                   log.has_table_rate ? 1e-3 : 2e-3, smooth);
  for (Plateau& p : plateaus) {
    double temp = 0;
    for (int64_t i = p.begin; i < p.end; ++i) temp += log.samples[i].temp_C;
    p.temp_C = temp / static_cast<double>(p.end - p.begin);
  }
  MatchOptions o;
  o.of_table_rate = log.has_table_rate;
  o.match_temperature = log.has_temp && PlanHasSetpoints(plan);
  r->other_way = r->other_way || CountsTheOtherWay(plan, plateaus, o);
  r->of_table_rate = o.of_table_rate;
  const int matched = MatchStations(plan, *next, static_cast<int>(plan.stations.size()), o, &plateaus);
  for (const Plateau& p : plateaus) {
    r->plateaus.push_back({which, p});
    if (p.station >= 0)
      r->stations.push_back(Span(log, which, p.station, p.begin, p.end));
    else
      r->unmatched.push_back({which, p});
  }
  if (matched == 0 && *next < static_cast<int>(plan.stations.size())) {
    const Station& st = plan.stations[*next];
    throw Error(log.path, 0,
                "no plateau matches station '" + st.id + "' (" + MessageNumber(st.table_rate_deg_s) + " deg/s for " +
                    MessageNumber(st.duration_s) + " s)" + SignHint(CountsTheOtherWay(plan, plateaus, o), o.of_table_rate) +
                    "; plateaus found:" + PlateauList(plan, *r));
  }
  *next += matched;
}

}  // namespace

ImportResult ImportLogs(const Plan& plan, const std::vector<std::string>& paths,
                        const std::vector<ColumnMapping>& mapping, char delimiter) {
  ImportResult r;
  int next = 0;  // the first plan station not yet found
  double last_t = -INFINITY;
  for (size_t k = 0; k < paths.size(); ++k) {
    r.logs.push_back(ReadRawLog(paths[k], mapping, delimiter));
    const RawLog& log = r.logs.back();
    if (log.has_station)
      StationsByColumn(plan, log, k, &next, &r);
    else
      StationsByPlateaus(plan, log, k, &next, &r);
    // Times must increase through the canonical file: a log whose clock
    // starts again is moved on past the one before.
    const double first = log.samples.front().time_s;
    r.time_offset_s.push_back(first > last_t ? 0.0 : last_t + 1.0 - first);
    last_t = log.samples.back().time_s + r.time_offset_s.back();
  }
  std::vector<int> found(plan.stations.size(), 0);
  for (const auto& s : r.stations) ++found[s.station];
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    if (found[si] == 1) continue;
    const Station& st = plan.stations[si];
    throw Error(paths.back(), 0,
                "station '" + st.id + "' (" + MessageNumber(st.table_rate_deg_s) + " deg/s for " + MessageNumber(st.duration_s) +
                    " s) is " + (found[si] == 0 ? "not in the logs" : "found twice") +
                    SignHint(r.other_way, r.of_table_rate) +
                    "; plateaus found:" + PlateauList(plan, r));
  }
  return r;  // in the logs' order, which is the plan's
}

std::string CanonicalCsv(const Plan& plan, const ImportResult& r, const std::string& provenance_comment) {
  const bool temp = std::all_of(r.logs.begin(), r.logs.end(), [](const RawLog& l) { return l.has_temp; });
  const bool table = std::all_of(r.logs.begin(), r.logs.end(), [](const RawLog& l) { return l.has_table_rate; });
  const OutputKind kind = r.logs.front().output_kind;
  for (const RawLog& l : r.logs)
    if (l.output_kind != kind) throw Error(l.path, 0, "an output column of another kind than the first log's");
  std::string out;
  if (!provenance_comment.empty()) out += "# " + provenance_comment + "\n";
  out += std::string("time_s,station,") + InfoOf(kind).column + (temp ? ",temp_C" : "") +
         (table ? ",table_rate_deg_s" : "") + "\n";
  for (const ImportedStation& s : r.stations) {
    const RawLog& log = r.logs[s.log];
    for (int64_t i = s.begin; i < s.end; ++i) {
      const RawSample& x = log.samples[i];
      AppendDouble(&out, x.time_s + r.time_offset_s[s.log]);
      out += "," + plan.stations[s.station].id + ",";
      AppendDouble(&out, x.output);
      if (temp) {
        out += ',';
        AppendDouble(&out, x.temp_C);
      }
      if (table) {
        out += ',';
        AppendDouble(&out, x.table_rate_deg_s);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace gyrocal
