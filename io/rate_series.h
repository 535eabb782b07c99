// rate_series.h: one evenly sampled rate series from a data file, for Allan
// analysis.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/samples.h"

namespace gyrocal {

class RateSeries {
 public:
  // The samples, in `unit`.
  SeriesView rate() const { return SeriesView(storage_.data() + begin_, size_); }
  size_t size() const { return size_; }
  // The samples, writable (until RatesToPhase), e.g. to clip outliers.
  double* mutable_rate() { return storage_.data() + begin_; }
  // Writes the phase of the series (calib/samples.h) over its rates and
  // returns it: size() + 1 points. The rates are gone.
  SeriesView RatesToPhase() {
    RateToPhaseInPlace(storage_.data() + begin_, size_, tau0_s);
    return SeriesView(storage_.data() + begin_, size_ + 1);
  }

  std::string unit;           // deg_h, deg_s or rad_s (increments become deg_s)
  double to_deg_h = 1.0;      // factor from `unit` to deg/h
  double tau0_s = 0;          // sample interval
  std::vector<std::string> stations;  // distinct station ids met, in order
  int64_t first_line = 0;
  // Missing samples filled in (linear interpolation between the samples
  // either side), for a station whose only unevenness is a few drops.
  int64_t bridged_samples = 0;

 private:
  friend RateSeries ReadRateSeries(const std::string&, const std::optional<std::string>&, std::optional<double>,
                                   int64_t, std::optional<double>, const std::string&);
  // size_ samples from storage_[begin_], and room for one more after them
  // (the phase's last point).
  Samples storage_;
  size_t begin_ = 0, size_ = 0;
};

// Reads the output column of path. With `station`, only that station's rows;
// without it, a file whose station column names several stations is refused
// with a message listing them. The chosen station's samples must be evenly
// spaced: a step over 1.5 or under 0.5 of its run's mean interval (first to
// last time over the steps; a run is one station's consecutive rows) is an
// error with its line, except for gaps of a whole number of intervals with
// up to 10 samples missing in a row, which are bridged by linear
// interpolation (counted in bridged_samples); other stations' steps are not
// checked. Bad rows anywhere are reported before uneven steps. Throws Error.
//
// A file of over piece_bytes / 2 of data rows is read by two threads, the
// first half in pieces of about piece_bytes (tests make them small).
//
// time_per_s: how many of the time column's units make a second, where the
// user says it (1: seconds, as the header says; 1000: it holds
// milliseconds). Not said, whole-number times rising by a whole 2 to 1000 a
// sample are refused as likely milliseconds (no plan gives the rate here).
//
// axis ("x", "y", "z"): one gyro of a triad's log, its rate_x_deg_s (or
// dtheta_x_deg, pulses_x, ...) column; "" the single gyro's.
inline constexpr int64_t kRatePieceBytes = int64_t{16} << 20;
RateSeries ReadRateSeries(const std::string& path, const std::optional<std::string>& station,
                          std::optional<double> S0_arcsec_per_pulse, int64_t piece_bytes = kRatePieceBytes,
                          std::optional<double> time_per_s = std::nullopt, const std::string& axis = "");

}  // namespace gyrocal
