#include "io/triad_import.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <map>

#include "calib/error.h"
#include "calib/plausibility.h"
#include "calib/saturation.h"
#include "calib/time_checks.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "io/csv.h"
#include "io/log_import.h"
#include "io/number.h"
#include "io/sha256.h"

namespace gyrocal {

namespace {

// The rows of the log, in canonical units.
struct TriadRows {
  std::vector<double> t_s, temp_C;
  std::array<std::vector<double>, kTriadAxes> rate_deg_s;
  std::vector<std::string> station;  // empty without a station column
  std::vector<int64_t> line;
  char delimiter = ',';  // as read (given or found)
  std::array<std::string, kTriadAxes> rate_source;  // the log's names of the three rate columns
};

// The log read by the single gyro's reader (io/raw_log.h), with its
// checks: the columns, the fields, the time, the syntax. The time column's
// unit is checked against the plan's sample rate besides.
TriadRows ReadRows(const std::string& path, const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax,
                   double sample_rate_hz, int64_t* header_line) {
  RawLogReader reader(path, mapping, syntax, RawRead::kValues, LogGyros::kTriad);
  *header_line = reader.header_line();
  TriadRows rows;
  rows.delimiter = reader.delimiter();
  for (int i = 0; i < kTriadAxes; ++i) rows.rate_source[i] = reader.output_source(i);
  const std::string time_source = reader.time_source();
  TimeUnitCheck time_unit(path, time_source, sample_rate_hz, reader.time_per_s(), [&](const std::string& unit) {
    return "read it so with --columns time_" + unit + "=" + time_source;
  });
  const OutputKind kind = reader.output_kind();
  const bool temp = reader.has_temp(), station = reader.has_station();
  RawSample s;
  RawTexts texts;
  while (reader.Next(&s, station ? &texts : nullptr)) {
    time_unit.Add(s.time_s, s.line);
    rows.t_s.push_back(s.time_s);
    const double output[kTriadAxes] = {s.output, s.output_y, s.output_z};
    for (int i = 0; i < kTriadAxes; ++i)
      rows.rate_deg_s[i].push_back(units::DegHToDegS(OutputToRate_deg_h(kind, output[i], 0.0, 1.0)));
    if (temp) rows.temp_C.push_back(s.temp_C);
    if (station) rows.station.emplace_back(texts.station);
    rows.line.push_back(s.line);
  }
  time_unit.Finish();
  return rows;
}

TriadImportedStation Span(const TriadRows& r, int station, int64_t begin, int64_t end) {
  TriadImportedStation s;
  s.station = station;
  s.begin = begin;
  s.end = end;
  s.t_start_s = r.t_s[begin];
  s.t_end_s = r.t_s[end - 1];
  for (int i = 0; i < kTriadAxes; ++i) {
    double sum = 0;
    for (int64_t k = begin; k < end; ++k) sum += r.rate_deg_s[i][k];
    s.mean_deg_s(i) = sum / static_cast<double>(end - begin);
  }
  return s;
}

void StationsByColumn(const Plan& plan, const TriadRows& r, const std::string& path, TriadImportResult* out) {
  out->by_station_column = true;
  for (size_t k = 0; k < r.station.size();) {
    size_t e = k;
    while (e < r.station.size() && r.station[e] == r.station[k]) ++e;
    const int si = plan.FindStation(r.station[k]);
    if (si < 0) throw Error(path, static_cast<int>(r.line[k]), "station '" + r.station[k] + "' is not in the plan");
    out->stations.push_back(Span(r, si, static_cast<int64_t>(k), static_cast<int64_t>(e)));
    k = e;
  }
}

std::string PlateauText(const std::vector<Plateau>& plateaus) {
  std::string s;
  for (size_t k = 0; k < plateaus.size() && k < 40; ++k)
    s += " [" + MessageNumber(plateaus[k].t_begin_s) + "-" + MessageNumber(plateaus[k].t_end_s) + " s: " +
         MessageNumber(plateaus[k].mean) + " deg/s]";
  return plateaus.size() > 40 ? s + " ..." : s;
}

// The signal plateaus are found in: the largest of the three rates, signed,
// and 0 below 1 deg/s (a unit at rest: its biases and noise are not a rate).
std::vector<double> DominantRate(const TriadRows& r, bool ignore_sign) {
  std::vector<double> x(r.t_s.size());
  for (size_t k = 0; k < x.size(); ++k) {
    int j = 0;
    for (int i = 1; i < kTriadAxes; ++i)
      if (std::abs(r.rate_deg_s[i][k]) > std::abs(r.rate_deg_s[j][k])) j = i;
    const double v = r.rate_deg_s[j][k];
    x[k] = std::abs(v) < 1.0 ? 0.0 : ignore_sign ? std::abs(v) : v;
  }
  return x;
}

// Plateaus of the dominant rate matched to the plan's stations; the number
// matched.
int MatchByPlateaus(const Plan& plan, const TriadRows& r, bool ignore_sign, std::vector<Plateau>* plateaus) {
  const std::vector<double> x = DominantRate(r, ignore_sign);
  const double dt = (r.t_s.back() - r.t_s.front()) / static_cast<double>(std::max<size_t>(1, x.size() - 1));
  const int smooth = std::max(1, static_cast<int>(std::lround(0.25 / std::max(dt, 1e-9))));
  const double noise = DifferenceNoise(x) / std::sqrt(static_cast<double>(smooth));
  double shortest = INFINITY;
  for (const Station& st : plan.stations) shortest = std::min(shortest, st.duration_s);
  *plateaus = FindPlateaus(r.t_s, x, std::max(1.0, 0.4 * shortest), std::max(0.05, 6.0 * noise), 2e-3, smooth);
  MatchOptions o;
  o.triad_dominant = true;
  o.ignore_sign = ignore_sign;
  return MatchStations(plan, 0, static_cast<int>(plan.stations.size()), o, plateaus);
}

void CheckSigns(const Plan& plan, const TriadImportResult& r);
void CheckColumnOrder(const Plan& plan, const TriadImportResult& r, const TriadRows& rows);

void StationsByPlateaus(const Plan& plan, const TriadRows& r, const std::string& path, TriadImportResult* out) {
  const int n = static_cast<int>(plan.stations.size());
  const int matched = MatchByPlateaus(plan, r, false, &out->plateaus);
  const auto take = [&](const std::vector<Plateau>& plateaus) {
    for (const Plateau& p : plateaus)
      if (p.station >= 0) out->stations.push_back(Span(r, p.station, p.begin, p.end));
  };
  if (matched == n) return take(out->plateaus);
  // Matched by size alone, a sign convention shows (and CheckSigns names it).
  std::vector<Plateau> by_size;
  if (MatchByPlateaus(plan, r, true, &by_size) == n) {
    TriadImportResult trial = *out;
    trial.path = path;
    for (const Plateau& p : by_size)
      if (p.station >= 0) trial.stations.push_back(Span(r, p.station, p.begin, p.end));
    CheckColumnOrder(plan, trial, r);
    CheckSigns(plan, trial);
  }
  const Station& st = plan.stations[matched];
  std::vector<double> means, planned;
  for (const Plateau& p : out->plateaus) means.push_back(p.mean);
  for (const Station& other : plan.stations) planned.push_back(DominantRate_deg_s(other));
  throw Error(path, 0, "no plateau matches station '" + st.id + "' (" + MessageNumber(DominantRate_deg_s(st)) +
                           " deg/s on its gyro for " + MessageNumber(st.duration_s) + " s)" +
                           UnitSlipClause(means, planned) +
                           "; plateaus of the largest gyro rate found:" + PlateauText(out->plateaus));
}

// The rate the plan puts on each gyro at a station, in unit axes (deg/s).
Eigen::Vector3d PlannedRates_deg_s(const Station& st) {
  return st.C_L_RA0.transpose() * st.table_axis_L.normalized() * st.table_rate_deg_s;
}

// How far the stations' mean rates are from the plan's, in size, with log
// column c holding gyro perm[c]'s rate (deg/s, summed over the rate
// stations).
double OrderMisfit(const Plan& plan, const TriadImportResult& r, const std::array<int, kTriadAxes>& perm) {
  double misfit = 0;
  for (const TriadImportedStation& s : r.stations) {
    const Station& st = plan.stations[s.station];
    if (std::abs(st.table_rate_deg_s) < 1.0) continue;
    const Eigen::Vector3d want = PlannedRates_deg_s(st);
    for (int c = 0; c < kTriadAxes; ++c) misfit += std::abs(std::abs(s.mean_deg_s(c)) - std::abs(want(perm[c])));
  }
  return misfit;
}

// Columns in another order than the gyros' (x and y exchanged read as "gyro
// y counts the other way"): another order of them fits the plan's rates in
// size far better than the log's own.
void CheckColumnOrder(const Plan& plan, const TriadImportResult& r, const TriadRows& rows) {
  std::array<int, kTriadAxes> perm{0, 1, 2}, best = perm;
  const double as_is = OrderMisfit(plan, r, perm);
  double best_misfit = as_is;
  while (std::next_permutation(perm.begin(), perm.end())) {
    const double m = OrderMisfit(plan, r, perm);
    if (m < best_misfit) best_misfit = m, best = perm;
  }
  if (best == std::array<int, kTriadAxes>{0, 1, 2} || !(best_misfit < 0.1 * as_is)) return;
  std::string held, fix;
  for (int c = 0; c < kTriadAxes; ++c) {
    if (best[c] == c) continue;
    held += std::string(held.empty() ? "" : ", ") + "column '" + rows.rate_source[c] + "' (read as gyro " +
            kTriadAxisNames[c] + ") holds gyro " + kTriadAxisNames[best[c]] + "'s rates";
    fix += std::string(fix.empty() ? "" : ",") + "rate_" + kTriadAxisNames[best[c]] + "_<unit>=" + rows.rate_source[c];
  }
  throw Error(r.path, 0,
              "the log's gyro columns are in another order than the plan's gyros: " + held +
                  " (their mean rates match the plan's only so, at every rate station): columns exchanged? map them "
                  "with --columns " + fix);
}

// Each gyro's sign against the rates the plan puts on it: a gyro reading
// the opposite of every one of them counts the other way.
void CheckSigns(const Plan& plan, const TriadImportResult& r) {
  std::array<int, kTriadAxes> agree{}, against{};
  std::array<std::string, kTriadAxes> example;
  for (const TriadImportedStation& s : r.stations) {
    const Station& st = plan.stations[s.station];
    if (std::abs(st.table_rate_deg_s) < 1.0) continue;
    const Eigen::Vector3d want = PlannedRates_deg_s(st);
    for (int i = 0; i < kTriadAxes; ++i) {
      if (std::abs(want(i)) < 0.5 * std::abs(st.table_rate_deg_s)) continue;
      const bool same = (s.mean_deg_s(i) > 0) == (want(i) > 0);
      ++(same ? agree : against)[i];
      if (!same && example[i].empty())
        example[i] = "station '" + st.id + "' reads " + MessageNumber(s.mean_deg_s(i)) + " deg/s where the plan puts " +
                     MessageNumber(want(i));
    }
  }
  std::string wrong, fix;
  int n_wrong = 0;
  for (int i = 0; i < kTriadAxes; ++i)
    if (against[i] > 0 && agree[i] == 0) {
      wrong += std::string(wrong.empty() ? "" : "; ") + "gyro " + kTriadAxisNames[i] + " (" + example[i] + ")";
      fix += std::string(fix.empty() ? "" : ", ") + "rate_" + kTriadAxisNames[i] + "_<unit>=-NAME";
      ++n_wrong;
    }
  if (wrong.empty()) return;
  throw Error(r.path, 0,
              "the log's sign is the opposite of the plan's for " + wrong + ": " +
                  (n_wrong == kTriadAxes ? "the table (or every gyro) counts the other way"
                                         : std::string(n_wrong > 1 ? "those gyros count" : "that gyro counts") +
                                               " the other way") +
                  "; negate with --columns " + fix + ", or check the plan's table_rate_deg_s signs");
}

// Each rate column's clipped samples over the stations found.
std::vector<SaturationRun> StationSaturation(const Plan& plan, const TriadImportResult& r, const TriadRows& rows) {
  std::vector<SaturationRun> out;
  for (int i = 0; i < kTriadAxes; ++i) {
    SaturationScan scan({std::string("rate_") + kTriadAxisNames[i] + "_deg_s"});
    for (const TriadImportedStation& st : r.stations)
      for (int64_t k = st.begin; k < st.end; ++k) scan.Add(rows.t_s[k], rows.rate_deg_s[i][k], plan.stations[st.station].id);
    for (SaturationRun& run : scan.Finish()) out.push_back(std::move(run));
  }
  return out;
}

}  // namespace

TriadImportResult ImportTriadLog(const Plan& plan, const std::string& path, const std::vector<ColumnMapping>& mapping,
                                 const LogSyntax& syntax) {
  if (plan.sensor != Sensor::kTriad) throw Error(plan.path, 0, "not a triad's plan (sensor: triad)");
  auto hash = std::async(std::launch::async, Sha256OfFile, path);  // beside the reading
  int64_t header_line = 0;
  const TriadRows rows = ReadRows(path, mapping, syntax, plan.sample_rate_hz, &header_line);
  TriadImportResult out;
  out.record = ImportRecordOfLogs({{path, hash.get(), static_cast<int64_t>(rows.t_s.size())}}, mapping, rows.delimiter,
                                  syntax.decimal, header_line);
  out.path = path;
  out.rows = static_cast<int64_t>(rows.t_s.size());
  // CheckSigns can throw from StationsByPlateaus, so the path is set first.
  if (!rows.station.empty())
    StationsByColumn(plan, rows, path, &out);
  else
    StationsByPlateaus(plan, rows, path, &out);
  CheckColumnOrder(plan, out, rows);
  CheckSigns(plan, out);
  out.saturation = StationSaturation(plan, out, rows);
  // The rows stay with the result for the canonical CSV.
  out.rows_t_s = rows.t_s;
  out.rows_temp_C = rows.temp_C;
  out.rows_rate_deg_s = rows.rate_deg_s;
  return out;
}

std::string TriadCanonicalCsv(const Plan& plan, const TriadImportResult& r, const std::string& provenance_comment) {
  std::string s;
  if (!provenance_comment.empty()) s += "# " + provenance_comment + "\n";
  s += "# " + ImportRecordComment(r.record) + "\n";
  s += "time_s,station,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s";
  const bool temp = !r.rows_temp_C.empty();
  s += temp ? ",temp_C\n" : "\n";
  for (const TriadImportedStation& st : r.stations)
    for (int64_t k = st.begin; k < st.end; ++k) {
      AppendDouble(&s, r.rows_t_s[k]);
      s += "," + plan.stations[st.station].id;
      for (int i = 0; i < kTriadAxes; ++i) {
        s += ',';
        AppendDouble(&s, r.rows_rate_deg_s[i][k]);
      }
      if (temp) {
        s += ',';
        AppendDouble(&s, r.rows_temp_C[k]);
      }
      s += '\n';
    }
  return s;
}

std::string TriadImportSummaryText(const Plan& plan, const TriadImportResult& r) {
  std::string s = r.path + ": " + std::to_string(r.rows) + " rows; stations " +
                  (r.by_station_column ? "from its station column" : "found as plateaus of the largest gyro rate (no encoder needed)") +
                  "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %10s %10s %9s %12s %12s %12s\n", "station", "t_start_s", "t_end_s", "rows",
                "x_deg_s", "y_deg_s", "z_deg_s");
  s += line;
  for (const TriadImportedStation& st : r.stations) {
    std::snprintf(line, sizeof line, "%-16s %10.3f %10.3f %9lld %12.5f %12.5f %12.5f\n",
                  plan.stations[st.station].id.c_str(), st.t_start_s, st.t_end_s,
                  static_cast<long long>(st.end - st.begin), st.mean_deg_s(0), st.mean_deg_s(1), st.mean_deg_s(2));
    s += line;
  }
  for (const SaturationRun& run : r.saturation)
    s += "WARNING: " + SaturationNote(run) + ": fit refuses the station unless it is left out (--exclude " + run.label +
         ")\n";
  return s;
}

}  // namespace gyrocal
