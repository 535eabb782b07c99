// outliers.h: samples of a static log far from the rest (a DAQ glitch, a
// shock), found robustly: a handful of them moves the Allan deviation at
// every tau, and nothing in the curve's shape shows it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrocal {

struct OutlierScan {
  double median = 0;        // of the rates
  double robust_sigma = 0;  // 1.4826 x the median absolute deviation from it
  double k = 0;             // the threshold, in robust sigmas
  int64_t count = 0;        // samples with |x - median| > k robust_sigma
  std::vector<int64_t> first;  // the indices of the first few
};

// The median and MAD come from at most 1e6 evenly strided samples (exact for
// shorter series); the count covers every sample.
OutlierScan FindOutliers(const double* x, size_t n, double k, size_t keep_first = 5);

// Clips every outlier of the scan to median +/- k robust_sigma; returns how
// many were clipped.
int64_t ClipOutliers(const OutlierScan& scan, double* x, size_t n);

}  // namespace gyrocal
