#include "calib/segmentation.h"

#include <algorithm>
#include <cmath>

namespace gyrocal {

namespace {

std::vector<double> MovingAverage(const std::vector<double>& x, int w) {
  const size_t n = x.size();
  std::vector<double> out(n);
  std::vector<double> prefix(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  const size_t half = static_cast<size_t>(w / 2);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(n, i + half + 1);
    out[i] = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
  }
  return out;
}

// The plateau's level and time span over [begin, end).
Plateau MakePlateau(const std::vector<double>& t_s, const std::vector<double>& x, int64_t begin, int64_t end) {
  Plateau p;
  p.begin = begin;
  p.end = end;
  p.t_begin_s = t_s[begin];
  p.t_end_s = t_s[end - 1];
  double s = 0;
  for (int64_t i = begin; i < end; ++i) s += x[i];
  p.mean = s / static_cast<double>(end - begin);
  return p;
}

}  // namespace

double DifferenceNoise(const std::vector<double>& x) {
  if (x.size() < 3) return 0.0;
  std::vector<double> d(x.size() - 1);
  for (size_t i = 0; i + 1 < x.size(); ++i) d[i] = std::abs(x[i + 1] - x[i]);
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
}

std::vector<Plateau> FindPlateaus(const std::vector<double>& t_s, const std::vector<double>& x_deg_s,
                                  double min_duration_s, double tol_abs_deg_s, double tol_rel, int smooth) {
  std::vector<Plateau> out;
  const int64_t n = static_cast<int64_t>(x_deg_s.size());
  if (n == 0) return out;
  const std::vector<double> xs = MovingAverage(x_deg_s, std::max(1, smooth));
  int64_t begin = 0;
  double sum = xs[0];
  auto close_run = [&](int64_t end) {
    const int64_t a = begin + smooth, b = end - smooth;  // no ramp sample inside
    if (b - a >= 2 && t_s[b - 1] - t_s[a] >= min_duration_s) out.push_back(MakePlateau(t_s, x_deg_s, a, b));
  };
  for (int64_t i = 1; i < n; ++i) {
    const double level = sum / static_cast<double>(i - begin);
    if (std::abs(xs[i] - level) <= tol_abs_deg_s + tol_rel * std::abs(level)) {
      sum += xs[i];
      continue;
    }
    close_run(i);
    begin = i;
    sum = xs[i];
  }
  close_run(n);
  return out;
}

double NominalIraRate_deg_s(const Station& st) {
  return st.table_rate_deg_s * st.C_L_RA0.col(2).dot(st.table_axis_L.normalized());
}

int MatchStations(const Plan& plan, int first, int last, const MatchOptions& o, std::vector<Plateau>* plateaus) {
  int matched = 0;
  size_t next = 0;
  for (int si = first; si < last; ++si) {
    const Station& st = plan.stations[si];
    const double want = o.of_table_rate ? st.table_rate_deg_s : NominalIraRate_deg_s(st);
    const double tol = o.of_table_rate ? std::max(0.05, 0.01 * std::abs(want)) : std::max(0.1, 0.02 * std::abs(want));
    bool found = false;
    for (size_t k = next; k < plateaus->size() && !found; ++k) {
      Plateau& p = (*plateaus)[k];
      const double held_s = p.t_end_s - p.t_begin_s;
      if (p.station >= 0 || std::abs(p.mean - want) > tol || held_s < 0.5 * st.duration_s) continue;
      if (o.match_temperature && std::abs(p.temp_C - st.temp_C) > o.temp_tolerance_C) continue;
      if (held_s > 2.0 * st.duration_s + st.settle_s) {
        // Longer than any hold of this station: it takes its planned share
        // and leaves the rest (a next station at the same rate).
        Plateau rest = p;
        const double cut_t = p.t_begin_s + st.duration_s;
        const double dt = held_s / static_cast<double>(p.end - p.begin - 1);
        const int64_t cut = p.begin + static_cast<int64_t>(std::llround(st.duration_s / dt));
        rest.begin = cut;
        rest.t_begin_s = cut_t;
        p.end = cut;
        p.t_end_s = cut_t - dt;
        plateaus->insert(plateaus->begin() + static_cast<long>(k) + 1, rest);
      }
      (*plateaus)[k].station = si;
      next = k + 1;
      found = true;
    }
    if (!found) break;
    ++matched;
  }
  return matched;
}

}  // namespace gyrocal
