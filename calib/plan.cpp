#include "calib/plan.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "calib/error.h"
#include "calib/spec.h"
#include "calib/frames.h"

namespace gyrocal {

const char* SensorName(Sensor sensor) {
  return sensor == Sensor::kSingle ? "single" : sensor == Sensor::kTriad ? "triad" : "imu";
}

int Plan::FindStation(const std::string& id) const {
  for (size_t i = 0; i < stations.size(); ++i)
    if (stations[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {

bool ParseSeconds(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*out);
}

std::string SecondsText(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", s);
  return b;
}

}  // namespace

std::string StationExclusion::Text() const {
  if (!span_s) return station;
  return station + ":" + SecondsText((*span_s)[0]) + "-" + SecondsText((*span_s)[1]);
}

bool ParseStationExclusion(const std::string& text, StationExclusion* out, std::string* why) {
  const size_t colon = text.rfind(':');
  out->station = text.substr(0, colon);
  out->span_s.reset();
  if (out->station.empty()) {
    *why = "'" + text + "' names no station (ID or ID:T0-T1)";
    return false;
  }
  if (colon == std::string::npos) return true;
  const std::string span = text.substr(colon + 1);
  const size_t dash = span.find('-', 1);
  double t0 = 0, t1 = 0;
  if (dash == std::string::npos || !ParseSeconds(span.substr(0, dash), &t0) ||
      !ParseSeconds(span.substr(dash + 1), &t1) || !(t0 >= 0) || !(t1 > t0)) {
    *why = "'" + text + "': the span must be T0-T1 in seconds from the station's start, 0 <= T0 < T1";
    return false;
  }
  out->span_s = std::array<double, 2>{t0, t1};
  return true;
}

std::vector<StationExclusion> MergedExclusions(const Plan& plan, const std::vector<std::string>& texts,
                                               const std::string& what) {
  std::vector<StationExclusion> out = plan.fit_exclude;
  for (const std::string& text : texts) {
    StationExclusion e;
    std::string why;
    if (!ParseStationExclusion(text, &e, &why)) throw Error(what + ": " + why);
    if (plan.FindStation(e.station) < 0)
      throw Error(what + ": the plan " + plan.path + " has no station '" + e.station + "'");
    out.push_back(e);
  }
  return out;
}

std::vector<std::string> Plan::StationIds() const {
  std::vector<std::string> ids;
  ids.reserve(stations.size());
  for (const Station& st : stations) ids.push_back(st.id);
  return ids;
}

int64_t Plan::TotalSamples() const {
  int64_t n = 0;
  for (const auto& s : stations) n += s.num_samples;
  return n;
}

void Plan::Append(Station station) {
  station.num_samples = static_cast<int64_t>(std::llround(station.duration_s * sample_rate_hz));
  station.first_sample = TotalSamples();
  stations.push_back(std::move(station));
}

namespace {

Plan WithStations(const Plan& plan, const std::vector<const Station*>& keep) {
  Plan out = plan;
  out.stations.clear();
  for (const Station* st : keep) out.Append(*st);
  return out;
}

}  // namespace

Plan MainLogPlan(const Plan& plan) {
  std::vector<const Station*> keep;
  for (const Station& st : plan.stations)
    if (!st.HasOwnLog()) keep.push_back(&st);
  return WithStations(plan, keep);
}

Plan OwnLogPlan(const Plan& plan, int si) { return WithStations(plan, {&plan.stations.at(si)}); }

Plan LogPlan(const Plan& plan, const std::string& station_id) {
  if (station_id.empty()) return MainLogPlan(plan);
  const int si = plan.FindStation(station_id);
  if (si < 0) throw Error(plan.path, 0, "the plan has no station '" + station_id + "'");
  return OwnLogPlan(plan, si);
}

bool HasOwnLogs(const Plan& plan) {
  for (const Station& st : plan.stations)
    if (st.HasOwnLog()) return true;
  return false;
}

bool IsSafeStationId(const std::string& id) {
  if (id.empty() || id.size() > 200) return false;
  for (const char c : id) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum && c != '_' && c != '-' && c != '+' && c != '.' && c != ':') return false;
  }
  return true;
}

PlanSize EstimatePlanSize(const Plan& plan) {
  PlanSize size;
  for (const Station& st : plan.stations) {
    const double n = st.duration_s * plan.sample_rate_hz;
    size.total_samples += n;
    if (n > size.largest_samples) {
      size.largest_samples = n;
      size.largest_station = st.id;
    }
  }
  return size;
}

namespace {

std::string BytesText(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) bytes /= 1000, ++u;
  char b[48];
  std::snprintf(b, sizeof b, "%.3g %s", bytes, units[u]);
  return b;
}

}  // namespace

void CheckPlanSize(const Plan& plan, double max_samples) {
  const PlanSize size = EstimatePlanSize(plan);
  if (!(size.total_samples > max_samples)) return;
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", size.largest_samples);
  throw Error(plan.path, 0,
              "this plan holds " + MessageNumber(size.total_samples) + " samples, about " + BytesText(size.Bytes()) +
                  "; more than --max-samples " + MessageNumber(max_samples) + " (the largest station, '" +
                  size.largest_station + "', holds " + b + ")");
}

std::string DirectionName(const Eigen::Vector3d& v) {
  for (const char* name : {"up", "down", "east", "west", "north", "south"})
    if ((*DirectionInL(name) - v).norm() < 1e-12) return name;
  return "";
}

}  // namespace gyrocal
