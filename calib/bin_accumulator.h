// bin_accumulator.h: samples of a plan's stations reduced to bin means, in
// memory (see observations.h for what a bin holds and why).
#pragma once

#include <cmath>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "calib/observations.h"
#include "calib/outliers.h"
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
  double sC = 0, stC = 0;  // the chamber's temperature (temp_chamber_C), as sT and stT
  int64_t n_chamber = 0;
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
    sC += o.sC;
    stC += o.stC;
    n_chamber += o.n_chamber;
  }
};

// A used sample waiting for its block's outlier scan.
struct PendingSample {
  double t_rel = 0, y = 0, T = 0;
  double table_rate_deg_s = 0;  // NaN: none
  double chamber_C = 0;         // temp_chamber_C; NaN: none
  bool after_gap = false;       // the first after a gap or an excluded span
  bool outlier = false;         // beyond the outlier threshold (clipped or not)
};

struct StationSums {
  bool seen = false, closed = false;
  double t_start = 0;         // data time of the station's first sample
  int64_t rows = 0;           // all rows, settle included
  double y_ref = 0, T_ref = 0, chamber_ref = 0;
  bool have_prev = false;
  double prev_y = 0;
  double table_rate_sum = 0;  // of the data's table_rate_deg_s column
  int64_t missing = 0;        // samples missing between its rows (bridged)
  int64_t first_line = 0;
  int64_t scanned = 0;        // used samples already scanned for outliers
  bool gap_pending = false;   // the next used sample follows a gap
  std::vector<PendingSample> pending;
  std::vector<std::array<double, 2>> exclude_s;  // spans to leave out, from its start
  bool exclude_all = false;
  StationFaults faults;
  std::vector<BinSums> bins;
};

// Where a sample went.
enum class SampleUse { kSettling, kExcluded, kUsed };

class BinAccumulator {
 public:
  // Throws Error when options.exclude names a station the plan lacks.
  BinAccumulator(const Plan& plan, const ObservationOptions& options);

  // One sample of station si at data time t (s), rate y (deg/h), temperature
  // T, the table's measured rate (deg/s; NaN when the data has none) and the
  // chamber's temperature beside the gyro's (NaN when none).
  // A used sample is binned once its block has been scanned for outliers.
  SampleUse Add(int si, double t, double y, double T, double table_rate_deg_s = kNoTableRate,
                double chamber_C = kNoChamber) {
    StationSums& s = stations_[si];
    if (!s.seen) {
      s.seen = true;
      s.t_start = t;
    }
    ++s.rows;
    const double t_rel = t - s.t_start;
    if (t_rel < plan_.stations[si].settle_s - 0.5 * dt_) return SampleUse::kSettling;
    if (Excluded(s, t_rel)) {
      s.gap_pending = true;
      return SampleUse::kExcluded;
    }
    s.pending.push_back({t_rel, y, T, table_rate_deg_s, chamber_C, s.gap_pending});
    s.gap_pending = false;
    if (FullBlockReady(s.pending.size())) Flush(si, kOutlierBlockSamples);
    return SampleUse::kUsed;
  }

  // A gap in station si's data from t_from to t_to (data time): named, and
  // no successive difference spans it.
  void AddGap(int si, double t_from, double t_to);

  static constexpr double kNoTableRate = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kNoChamber = std::numeric_limits<double>::quiet_NaN();

  StationSums& station(int si) { return stations_[si]; }
  const StationSums& station(int si) const { return stations_[si]; }

  // Scans what is pending, then gives the bins of every station met: one
  // bin for a station whose temperature line moves less than the tolerance,
  // else bins of bin_s (a short last one joined to the one before it).
  std::vector<Bin> Finish();
  // Per plan station, after Finish.
  std::vector<StationFaults> Faults() const;

 private:
  static double Slope(const BinSums& b);
  // The slope of the line through (t, x) from the sums over n samples.
  static double LineSlope(const BinSums& b, double s_x, double s_tx);
  static bool Excluded(const StationSums& s, double t_rel) {
    if (s.exclude_all) return true;
    for (const auto& span : s.exclude_s)
      if (t_rel >= span[0] && t_rel <= span[1]) return true;
    return false;
  }
  // Scans the first `count` pending samples of station si and bins them.
  void Flush(int si, size_t count);
  void Accumulate(StationSums& s, const PendingSample& p);

  const Plan& plan_;
  const ObservationOptions options_;
  const double dt_;
  std::vector<StationSums> stations_;
  std::vector<double> scratch_;
  std::vector<unsigned char> flags_;
};

}  // namespace gyrocal
