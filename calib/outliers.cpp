#include "calib/outliers.h"

#include <algorithm>
#include <cmath>

namespace gyrocal {

namespace {

double Median(std::vector<double>* v) {
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<long>(mid), v->end());
  return (*v)[mid];
}

}  // namespace

OutlierScan FindOutliers(const double* x, size_t n, double k, size_t keep_first) {
  OutlierScan s;
  s.k = k;
  if (n == 0) return s;
  const size_t stride = std::max<size_t>(1, n / 1000000);
  std::vector<double> v;
  v.reserve(n / stride + 1);
  for (size_t i = 0; i < n; i += stride) v.push_back(x[i]);
  s.median = Median(&v);
  for (double& d : v) d = std::abs(d - s.median);
  s.robust_sigma = 1.4826 * Median(&v);
  if (!(s.robust_sigma > 0)) return s;  // a quantized or constant log: no scale to judge by
  const double limit = k * s.robust_sigma;
  for (size_t i = 0; i < n; ++i) {
    if (!(std::abs(x[i] - s.median) > limit)) continue;
    ++s.count;
    if (s.first.size() < keep_first) s.first.push_back(static_cast<int64_t>(i));
  }
  return s;
}

int64_t ClipOutliers(const OutlierScan& scan, double* x, size_t n) {
  if (!(scan.robust_sigma > 0)) return 0;
  const double lo = scan.median - scan.k * scan.robust_sigma, hi = scan.median + scan.k * scan.robust_sigma;
  int64_t clipped = 0;
  for (size_t i = 0; i < n; ++i) {
    if (x[i] >= lo && x[i] <= hi) continue;
    x[i] = std::clamp(x[i], lo, hi);
    ++clipped;
  }
  return clipped;
}

}  // namespace gyrocal
