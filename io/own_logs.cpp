#include "io/own_logs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "calib/error.h"
#include "calib/params.h"
#include "io/number.h"
#include "io/observations_io.h"

namespace gyrocal {

namespace {

std::string FileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string PlanLine(const Plan& plan, const Station& st) {
  return plan.path + ":" + std::to_string(st.data_line);
}

// The own log must open: a missing night is named where the plan names it.
void CheckReadable(const Plan& plan, const Station& st) {
  std::ifstream in(st.data_path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(st.data_path, ec))
    throw Error(plan.path, st.data_line,
                "station '" + st.id + "' 'data': cannot read its own log " + st.data_path +
                    " (missing or unreadable; the path is relative to the plan's folder, or give it as --data)");
}

// Under kOwnLogMinShare of the planned duration: a clipped log.
void CheckDuration(const Plan& plan, const Station& st, const Observations& log, int si) {
  const int64_t held = log.rows + log.missing_samples[si];
  if (held >= kOwnLogMinShare * st.num_samples) return;
  throw Error(plan.path, st.data_line,
              "station '" + st.id + "': its own log " + st.data_path + " holds " + MessageNumber(held / plan.sample_rate_hz) +
                  " s, under " + MessageNumber(100 * kOwnLogMinShare) + "% of the plan's duration_s " +
                  MessageNumber(st.duration_s) + " s (a log cut short; shorten duration_s if the night was shorter)");
}

// How far a gyro at rest may read from the rate along its input axis: the
// grade's plausible bias, and its linear g-terms at 1 g where the model has
// them.
double RestTolerance_deg_h(const Plan& plan) {
  double tol = PlausibleAbs(ParamIndex("bias_deg_h"), plan.grade);
  if (plan.g_sensitivity == GSensitivity::kNone) return tol;
  for (const char* g : {"g_IRA_deg_h_per_g", "g_IRX_deg_h_per_g", "g_IRY_deg_h_per_g"})
    tol += PlausibleAbs(ParamIndex(g), plan.grade);
  return tol;
}

// Each minute's mean (at least 1/100 of the log) against the plan's rate
// along the input axis: a table that turned, for the night or a part of it,
// reads its rate there. The mean's own noise (from successive differences)
// is allowed at 6 sigma.
void CheckAtRest(const Plan& plan, const Station& st, const AllanSamples& a, double expected_deg_h) {
  const size_t n = a.rate_deg_h.size();
  if (n == 0) return;
  const size_t block = std::max<size_t>(std::llround(60 * plan.sample_rate_hz), n / 100 + 1);
  const double tol = RestTolerance_deg_h(plan);
  for (size_t b0 = 0; b0 < n; b0 += block) {
    const size_t b1 = std::min(n, b0 + block);
    double sum = 0, d2 = 0;
    for (size_t i = b0; i < b1; ++i) {
      sum += a.rate_deg_h[i];
      if (i > b0) d2 += (a.rate_deg_h[i] - a.rate_deg_h[i - 1]) * (a.rate_deg_h[i] - a.rate_deg_h[i - 1]);
    }
    const double m = static_cast<double>(b1 - b0), mean = sum / m;
    const double sd_mean = b1 - b0 > 1 ? std::sqrt(d2 / (2 * (m - 1)) / m) : 0.0;
    if (std::abs(mean - expected_deg_h) <= tol + 6 * sd_mean) continue;
    throw Error(plan.path, st.data_line,
                "station '" + st.id + "': its own log " + st.data_path + " is not the gyro at rest: from " +
                    MessageNumber((b0 + st.settle_s * plan.sample_rate_hz) / plan.sample_rate_hz) +
                    " s its rate averages " + MessageNumber(mean) + " deg/h where the plan's rate along the input axis is " +
                    MessageNumber(expected_deg_h) + " deg/h and a " + GradeName(plan.grade) +
                    " gyro's bias and g-terms stay within " + MessageNumber(tol) +
                    " deg/h (was the table turning?)");
  }
}

// Reads station si's own log and joins it to the first run.
void JoinOwnLog(const Plan& plan, int si, const ObservationOptions& options, Observations* first) {
  const Station& st = plan.stations[si];
  CheckReadable(plan, st);
  ObservationOptions own = options;
  own.own_log_station = st.id;
  Observations log = ReadObservations(plan, st.data_path, own);
  CheckDuration(plan, st, log, si);
  for (size_t k = 0; k < log.allan.size(); ++k) {
    if (log.allan[k].station != si) continue;
    AllanSamples& a = log.allan[k];
    CheckAtRest(plan, st, a, log.bins.empty() ? 0.0 : log.bins.front().omega_RA_deg_h(2));
    a.data_path = st.data_path, a.sha256 = log.sha256, a.rows = log.rows;
    first->allan[k] = std::move(a);
  }
  first->missing_samples[si] = log.missing_samples[si];
  first->faults[si] = log.faults[si];
}

// A station left out whole (fit.exclude, --exclude): its log is not read.
bool WhollyExcluded(const Station& st, const ObservationOptions& options) {
  for (const StationExclusion& e : options.exclude)
    if (e.station == st.id && !e.span_s) return true;
  return false;
}

}  // namespace

PlanLogs LocateOwnLogs(const Plan& plan, const std::vector<std::string>& data_paths) {
  PlanLogs out{plan, {}};
  std::vector<std::string> given(plan.stations.size());
  for (const std::string& d : data_paths) {
    int match = -1;
    for (size_t si = 0; si < plan.stations.size(); ++si)
      if (plan.stations[si].HasOwnLog() && FileName(plan.stations[si].data_text) == FileName(d))
        match = static_cast<int>(si);
    if (match < 0) {
      out.runs.push_back(d);
      continue;
    }
    const Station& st = plan.stations[match];
    if (!given[match].empty())
      throw Error("--data " + given[match] + " and --data " + d + " both name the own log of station '" + st.id +
                  "' (" + PlanLine(plan, st) + ", 'data: " + st.data_text + "'): give it once");
    given[match] = d;
    out.plan.stations[match].data_path = d;
  }
  if (out.runs.empty())
    throw Error("every --data names a station's own log (the plan " + plan.path +
                "'s 'data'): the fit needs the main log of the other stations too");
  return out;
}

std::vector<NamedPath> OwnLogInputs(const Plan& plan) {
  std::vector<NamedPath> inputs;
  for (const Station& st : plan.stations)
    if (st.HasOwnLog()) inputs.push_back({"the plan's data (station " + st.id + ")", st.data_path});
  return inputs;
}

std::vector<Observations> ReadPlanRuns(const Plan& plan, const std::vector<std::string>& runs,
                                       const ObservationOptions& options) {
  std::vector<Observations> out;
  for (const std::string& d : runs) out.push_back(ReadObservations(plan, d, options));
  if (out.empty()) return out;
  for (size_t si = 0; si < plan.stations.size(); ++si)
    if (plan.stations[si].HasOwnLog() && !WhollyExcluded(plan.stations[si], options)) JoinOwnLog(plan, static_cast<int>(si), options, &out.front());
  return out;
}

}  // namespace gyrocal
