// bin_accumulator.h: samples of a plan's stations reduced to bin means, in
// memory (see observations.h for what a bin holds and why).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"

namespace gyrocal {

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
  double s_table = 0;  // sum of the measured table rate, deg/s
  int64_t n_table = 0;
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
    s_table += o.s_table;
    n_table += o.n_table;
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
  int64_t missing = 0;        // samples missing between its rows (bridged)
  int64_t first_line = 0;
  std::vector<BinSums> bins;
};

class BinAccumulator {
 public:
  BinAccumulator(const Plan& plan, const ObservationOptions& options)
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
    last_bin_ = &bs;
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

  // The measured table rate of the sample just added (when it was used).
  void AddTableRate(double rate_deg_s) {
    if (!last_used_) return;
    last_bin_->s_table += rate_deg_s;
    ++last_bin_->n_table;
  }

  StationSums& station(int si) { return stations_[si]; }
  const StationSums& station(int si) const { return stations_[si]; }
  // Whether the sample just added was past the settle time.
  bool last_used() const { return last_used_; }

  // The bins of every station met: one bin for a station whose temperature
  // line moves less than the tolerance, else bins of bin_s (a short last one
  // joined to the one before it).
  std::vector<Bin> Finish() const;


 private:
  static double Slope(const BinSums& b);

  const Plan& plan_;
  const ObservationOptions options_;
  const double dt_;
  std::vector<StationSums> stations_;
  bool last_used_ = false;
  BinSums* last_bin_ = nullptr;  // the bin of the sample just added
};

}  // namespace gyrocal
