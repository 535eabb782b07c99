#include "fleet/statistics.h"

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>

namespace gyrocal::fleet {

namespace {

constexpr double kDaysPerYear = 365.25;

// Whether a spread of values x is zero to their rounding: equal values' sd
// is a few units of their last bit (six values 0.003 give 4.8e-19), and
// a capability or a chart's limits over it would be 1e15.
bool ZeroToRounding(double spread, const std::vector<double>& x) {
  double scale = 0;
  for (double v : x) scale = std::max(scale, std::abs(v));
  return !(spread > 1e-12 * scale);
}

void MeanSd(const std::vector<double>& x, size_t skip, double* mean, double* sd) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (i != skip) s += x[i], ++n;
  *mean = s / n;
  double ss = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (i != skip) ss += (x[i] - *mean) * (x[i] - *mean);
  *sd = n > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  if (ZeroToRounding(*sd, x)) *sd = 0;
}

}  // namespace

Capability CapabilityOf(const std::vector<double>& x, double lo, double hi) {
  Capability c;
  c.n = static_cast<int>(x.size());
  if (c.n == 0) return c;
  MeanSd(x, x.size(), &c.mean, &c.sd);
  if (c.n < 2 || !(c.sd > 0)) return c;
  if (std::isfinite(lo) && std::isfinite(hi)) c.cp = (hi - lo) / (6 * c.sd);
  const double upper = std::isfinite(hi) ? (hi - c.mean) / (3 * c.sd) : INFINITY;
  const double lower = std::isfinite(lo) ? (c.mean - lo) / (3 * c.sd) : INFINITY;
  if (!std::isfinite(std::min(upper, lower))) return c;
  const double cpk = std::min(upper, lower);
  c.cpk = cpk;
  const double half = kZ95 * std::sqrt(1.0 / (9.0 * c.n) + cpk * cpk / (2.0 * (c.n - 1)));
  c.cpk_ci95 = std::array<double, 2>{cpk - half, cpk + half};
  return c;
}

std::vector<size_t> Outliers(const std::vector<double>& x, double k) {
  std::vector<size_t> out;
  if (x.size() < 4) return out;
  for (size_t i = 0; i < x.size(); ++i) {
    double mean = 0, sd = 0;
    MeanSd(x, i, &mean, &sd);
    if (sd > 0 && std::abs(x[i] - mean) > k * sd) out.push_back(i);
  }
  return out;
}

namespace {
double UpperQuantile(double p) { return boost::math::quantile(boost::math::complement(boost::math::normal(), p)); }
}  // namespace

std::optional<double> VariablesPlanK(int n, double aql, double producer_risk) {
  if (n < 3 || !(aql > 0 && aql < 0.5) || !(producer_risk > 0 && producer_risk < 0.5)) return std::nullopt;
  // (z_p - k)^2 = z_a^2 (1/n + k^2/(2n)) with k < z_p: the smaller root.
  const double zp = UpperQuantile(aql), za = UpperQuantile(producer_risk);
  const double a = 1 - za * za / (2.0 * n), b = -2 * zp, c = zp * zp - za * za / n;
  const double disc = b * b - 4 * a * c;
  if (!(a > 0) || disc < 0) return std::nullopt;
  return (-b - std::sqrt(disc)) / (2 * a);
}

double VariablesAcceptanceProbability(int n, double k, double p) {
  const double zp = UpperQuantile(p);
  return boost::math::cdf(boost::math::normal(), (zp - k) / std::sqrt(1.0 / n + k * k / (2.0 * n)));
}

namespace {

// The tabular CUSUM of the chart's center and sigma (ControlChart).
void AddCusum(const std::vector<double>& x, ControlChart* c) {
  const double k = c->cusum_k * c->sigma, h = c->cusum_h * c->sigma;
  double hi = 0, lo = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    hi = std::max(0.0, x[i] - (c->center + k) + hi);
    lo = std::max(0.0, (c->center - k) - x[i] + lo);
    c->cusum_hi.push_back(hi);
    c->cusum_lo.push_back(lo);
    if (hi > h || lo > h) c->cusum_outside.push_back(i);
  }
}

}  // namespace

std::optional<ControlChart> ChartOf(const std::vector<double>& x, double lambda, double L) {
  if (x.size() < 2) return std::nullopt;
  ControlChart c;
  c.lambda = lambda, c.L = L;
  double sum = 0, mr = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sum += x[i];
    if (i > 0) mr += std::abs(x[i] - x[i - 1]);
  }
  constexpr double kD2 = 1.128;  // E|x1 - x2| / sigma for two normal values
  c.center = sum / x.size();
  c.sigma = mr / (x.size() - 1) / kD2;
  // Equal values (to rounding): limits of zero width would flag each by its
  // last bit; no point is out of a process that does not move.
  c.constant = ZeroToRounding(c.sigma, x);
  double z = c.center, decay = 1;
  for (size_t i = 0; i < x.size(); ++i) {
    z = lambda * x[i] + (1 - lambda) * z;
    decay *= (1 - lambda) * (1 - lambda);
    const double half = L * c.sigma * std::sqrt(lambda / (2 - lambda) * (1 - decay));
    c.ewma.push_back(z);
    c.ewma_lo.push_back(c.center - half);
    c.ewma_hi.push_back(c.center + half);
    if (c.constant) continue;
    if (x[i] < c.ShewhartLo() || x[i] > c.ShewhartHi()) c.shewhart_outside.push_back(i);
    if (z < c.center - half || z > c.center + half) c.ewma_outside.push_back(i);
  }
  AddCusum(x, &c);
  if (c.constant) c.cusum_outside.clear();
  return c;
}

double Drift::Predicted(int64_t day) const {
  return value_at_last + rate_per_year * (day - last_day) / kDaysPerYear;
}

double Drift::PredictedSigma(int64_t day) const {
  const double t = (day - last_day) / kDaysPerYear;
  const double var = value_sigma_at_last * value_sigma_at_last + 2 * t * cov_value_rate +
                     t * t * rate_sigma_per_year * rate_sigma_per_year;
  return std::sqrt(std::max(var, 0.0));
}

std::optional<Drift> FitDrift(const std::vector<DriftPoint>& points) {
  if (points.size() < 2) return std::nullopt;
  Drift d;
  d.n = static_cast<int>(points.size());
  d.last_day = points.front().day;
  for (const auto& p : points) {
    if (!(p.sigma > 0)) return std::nullopt;
    d.last_day = std::max(d.last_day, p.day);
  }
  // Normal equations of v = a + b t, t in years from the last date.
  double sw = 0, st = 0, stt = 0, sv = 0, stv = 0;
  for (const auto& p : points) {
    const double w = 1 / (p.sigma * p.sigma), t = (p.day - d.last_day) / kDaysPerYear;
    sw += w, st += w * t, stt += w * t * t, sv += w * p.value, stv += w * t * p.value;
  }
  const double det = sw * stt - st * st;
  if (!(det > 1e-12 * sw * stt)) return std::nullopt;  // one date only
  d.value_at_last = (stt * sv - st * stv) / det;
  d.rate_per_year = (sw * stv - st * sv) / det;
  double var_a = stt / det, var_b = sw / det, cov = -st / det;
  for (const auto& p : points) {
    const double r = (p.value - d.Predicted(p.day)) / p.sigma;
    d.chi2 += r * r;
  }
  d.dof = d.n - 2;
  if (d.dof >= 1 && d.chi2 > d.dof) d.scale = std::sqrt(d.chi2 / d.dof);
  const double s2 = d.scale * d.scale;
  d.value_sigma_at_last = std::sqrt(var_a * s2);
  d.rate_sigma_per_year = std::sqrt(var_b * s2);
  d.cov_value_rate = cov * s2;
  return d;
}

std::optional<int64_t> RecalibrationDay(const Drift& d, double lo, double hi, double k, int64_t horizon_days) {
  const auto reaches = [&](int64_t day) {
    const double v = d.Predicted(day), s = k * d.PredictedSigma(day);
    return v + s >= hi || v - s <= lo;
  };
  for (int64_t day = d.last_day; day <= d.last_day + horizon_days; ++day)
    if (reaches(day)) return day;
  return std::nullopt;
}

}  // namespace gyrocal::fleet
