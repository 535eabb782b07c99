#include "estimators/allan.h"

namespace gyrocal {

AvarPoint OverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m) {
  AvarPoint p;
  p.tau_s = m * tau0_s;
  const int64_t n = static_cast<int64_t>(rate.size());
  if (m < 1 || n + 1 - 2 * m < 1) return p;
  double mean = 0;
  for (double y : rate) mean += y;
  mean /= n;
  std::vector<double> x(n + 1, 0.0);
  for (int64_t k = 0; k < n; ++k) x[k + 1] = x[k] + (rate[k] - mean) * tau0_s;
  double sum = 0;
  const int64_t terms = n + 1 - 2 * m;
  for (int64_t i = 0; i < terms; ++i) {
    const double d = x[i + 2 * m] - 2 * x[i + m] + x[i];
    sum += d * d;
  }
  p.avar = sum / (2.0 * p.tau_s * p.tau_s * terms);
  p.clusters = terms;
  return p;
}

}  // namespace gyrocal
