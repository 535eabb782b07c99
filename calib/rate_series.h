// rate_series.h: one evenly sampled rate series from a data file, for Allan
// analysis.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gyrocal {

struct RateSeries {
  std::vector<double> rate;   // in `unit`
  std::string unit;           // deg_h, deg_s or rad_s (increments become deg_s)
  double to_deg_h = 1.0;      // factor from `unit` to deg/h
  double tau0_s = 0;          // sample interval
  std::vector<std::string> stations;  // distinct station ids met, in order
  int64_t first_line = 0;
};

// Reserves room for n doubles and asks for huge pages for it (first
// touches of fresh memory are slow on these machines).
void ReserveLarge(std::vector<double>* v, size_t n);

// Reads the output column of path. With `station`, only that station's rows;
// without it, a file whose station column names several stations is refused
// with a message listing them. The samples must be evenly spaced: a step over
// 1.5 or under 0.5 intervals is an error with its line. Throws Error.
RateSeries ReadRateSeries(const std::string& path, const std::optional<std::string>& station,
                          std::optional<double> S0_arcsec_per_pulse);

}  // namespace gyrocal
