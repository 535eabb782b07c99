// allan.h: the fully overlapping Allan variance of a rate series
// (IEEE 952 Annex C; Stable32 conventions).
#pragma once

#include <cstdint>
#include <vector>

namespace gyrocal {

struct AvarPoint {
  double tau_s = 0;
  double avar = 0;       // (rate unit)^2
  int64_t clusters = 0;  // terms in the overlapping sum
};

// The phase x is built by a cumulative sum of (rate - mean) * tau0, which keeps
// precision under a large bias; then for tau = m tau0
//   avar = sum_i (x[i+2m] - 2 x[i+m] + x[i])^2 / (2 tau^2 (N + 1 - 2m)).
// Returns avar = 0 and clusters = 0 when m is too large for the series.
AvarPoint OverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m);

}  // namespace gyrocal
