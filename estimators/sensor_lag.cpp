#include "estimators/sensor_lag.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "calib/params.h"
#include "calib/thermal_lag.h"
#include "estimators/term_selection.h"

namespace gyrocal {

namespace {

// The response's bin means against the driver's lines, in the bins' time
// order, each weighed by its samples.
struct ColumnSeries {
  std::vector<TempLine> driver;
  std::vector<double> y, w;
};

ColumnSeries SeriesOf(const std::vector<Bin>& bins, bool chamber_drives) {
  std::vector<const Bin*> use;
  for (const Bin& b : bins)
    if (b.HasChamber() && b.samples > 0) use.push_back(&b);
  std::stable_sort(use.begin(), use.end(), [](const Bin* a, const Bin* b) { return a->t_start_s < b->t_start_s; });
  ColumnSeries s;
  for (const Bin* b : use) {
    const double mean = chamber_drives ? b->chamber_mean_C : b->temp_mean_C;
    const double slope = chamber_drives ? b->chamber_dTdt_C_per_min : b->dTdt_C_per_min;
    s.driver.push_back({b->t_start_s, b->duration_s, mean, slope, b->samples});
    s.y.push_back(chamber_drives ? b->temp_mean_C : b->chamber_mean_C);
    s.w.push_back(static_cast<double>(b->samples));
  }
  return s;
}

// The driver's lines lagged by lag_s: the response's prediction, bin by bin.
Eigen::VectorXd PredictedAt(const ColumnSeries& s, double lag_s) {
  std::vector<LagPiece> p(s.driver.size());
  LaggedLines(s.driver.data(), s.driver.size(), lag_s, p.data());
  Eigen::VectorXd out(static_cast<int>(p.size()));
  for (size_t i = 0; i < p.size(); ++i) out(static_cast<int>(i)) = p[i].mean_C;
  return out;
}

// The residuals at a lag: response minus the lagged driver, minus their
// weighted mean (the offset), which *offset_C receives.
Eigen::VectorXd ResidualsAt(const ColumnSeries& s, double lag_s, double* offset_C) {
  const Eigen::VectorXd p = PredictedAt(s, lag_s);
  const int n = static_cast<int>(s.y.size());
  Eigen::VectorXd d(n);
  double sw = 0, swd = 0;
  for (int i = 0; i < n; ++i) {
    d(i) = s.y[i] - p(i);
    sw += s.w[i];
    swd += s.w[i] * d(i);
  }
  const double c = sw > 0 ? swd / sw : 0.0;
  if (offset_C) *offset_C = c;
  return d.array() - c;
}

double WeightedSsr(const ColumnSeries& s, const Eigen::VectorXd& r) {
  double ssr = 0;
  for (int i = 0; i < r.size(); ++i) ssr += s.w[i] * r(i) * r(i);
  return ssr;
}

double SsrAt(const ColumnSeries& s, double lag_s) { return WeightedSsr(s, ResidualsAt(s, lag_s, nullptr)); }

// The lag of least SSR: octaves from 1 s to 36 h (and none), then a golden
// section between the best one's neighbours.
double LeastSsrLag(const ColumnSeries& s) {
  std::vector<double> grid = {0.0};
  for (double x = 1.0; x <= 131072.0; x *= 2) grid.push_back(x);
  size_t best = 0;
  double best_ssr = INFINITY;
  for (size_t i = 0; i < grid.size(); ++i) {
    const double v = SsrAt(s, grid[i]);
    if (v < best_ssr) best_ssr = v, best = i;
  }
  double a = best > 0 ? grid[best - 1] : 0.0, b = best + 1 < grid.size() ? grid[best + 1] : grid[best];
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = SsrAt(s, x1), f2 = SsrAt(s, x2);
  for (int it = 0; it < 80 && b - a > 1e-9 * std::max(1.0, b); ++it) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - g * (b - a), f1 = SsrAt(s, x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + g * (b - a), f2 = SsrAt(s, x2);
    }
  }
  const double x = 0.5 * (a + b);
  return SsrAt(s, x) <= best_ssr ? x : grid[best];
}

// The model's Jacobian at the lag, columns (d prediction / d lag, 1): by
// differences of the filter, one-sided at the boundary 0.
Eigen::MatrixXd DesignAt(const ColumnSeries& s, double lag_s) {
  const double h = std::max(1e-3, 1e-4 * lag_s);
  const double lo = std::max(0.0, lag_s - h), hi = lag_s + h;
  Eigen::MatrixXd X(static_cast<int>(s.y.size()), 2);
  X.col(0) = (PredictedAt(s, hi) - PredictedAt(s, lo)) / (hi - lo);
  X.col(1).setOnes();
  return X;
}

// Andrews' (1991) bandwidth of the Bartlett kernel for residuals of lag-1
// autocorrelation rho (AR(1) plug-in), between 1 and n/2 bins.
int BartlettBandwidth(double rho, int n) {
  const double r = std::clamp(rho, 0.0, 0.98);
  const double alpha = 4 * r * r / ((1 - r) * (1 - r) * (1 + r) * (1 + r));
  const int L = static_cast<int>(std::ceil(1.1447 * std::cbrt(alpha * n)));
  return std::clamp(L, 1, std::max(1, n / 2));
}

// Of the standardised residuals sqrt(w_i) r_i, in time order.
double LagOneAutocorrelation(const ColumnSeries& s, const Eigen::VectorXd& r) {
  Eigen::VectorXd z(r.size());
  for (int i = 0; i < r.size(); ++i) z(i) = std::sqrt(s.w[i]) * r(i);
  const double z0 = z.squaredNorm();
  if (!(z0 > 0) || z.size() < 2) return 0.0;
  return z.head(z.size() - 1).dot(z.tail(z.size() - 1)) / z0;
}

// The Bartlett-weighted sum of the series' autocovariances out to L rows
// (Newey and West 1987).
Eigen::Matrix2d BartlettLongRun(const Eigen::MatrixXd& g, int L) {
  const int n = static_cast<int>(g.rows());
  Eigen::Matrix2d S = g.transpose() * g;
  for (int l = 1; l <= L && l < n; ++l) {
    const Eigen::Matrix2d G = g.topRows(n - l).transpose() * g.bottomRows(n - l);
    S += (1.0 - l / (L + 1.0)) * (G + G.transpose());
  }
  return S;
}

// sum_ij rho^|i-j| v_i v_j' in O(n): h_i = v_i + rho h_{i-1} sums the
// past, and the diagonal is counted once.
Eigen::Matrix2d Ar1Sum(const Eigen::MatrixXd& v, double rho) {
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  Eigen::RowVector2d h = Eigen::RowVector2d::Zero();
  for (int i = 0; i < v.rows(); ++i) {
    h = v.row(i) + rho * h;
    M += v.row(i).transpose() * h + h.transpose() * v.row(i) - v.row(i).transpose() * v.row(i);
  }
  return M;
}

// Three covariances of (lag, offset), each with the small-sample factor
// n / (n - 2): the white one, s^2 A^-1 (A = X'WX); the Newey-West
// sandwich, A^-1 S A^-1 with S the Bartlett sum of the scores w_i x_i r_i
// out to *bandwidth bins; and the sandwich of an AR(1) of the standardised
// residuals z_i = sqrt(w_i) r_i, exact for such residuals (the Bartlett sum
// alone under-covers residuals correlated over ten bins by a fifth).
struct LagCovariances {
  Eigen::Matrix2d white, newey_west, ar1;
};
LagCovariances Covariances(const ColumnSeries& s, const Eigen::MatrixXd& X, const Eigen::VectorXd& r, double rho,
                           int bandwidth) {
  const int n = static_cast<int>(r.size());
  const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(s.w.data(), n);
  const Eigen::Matrix2d Ainv = (X.transpose() * w.asDiagonal() * X).inverse();
  Eigen::MatrixXd g(n, 2), v(n, 2);
  for (int i = 0; i < n; ++i) {
    g.row(i) = w(i) * r(i) * X.row(i);
    v.row(i) = std::sqrt(w(i)) * X.row(i);
  }
  const double small = n > 2 ? n / (n - 2.0) : 1.0;
  const double gamma0 = WeightedSsr(s, r) / n;  // the standardised residuals' variance
  LagCovariances c;
  c.white = WeightedSsr(s, r) / std::max(1, n - 2) * Ainv;
  c.newey_west = small * Ainv * BartlettLongRun(g, bandwidth) * Ainv;
  // The lag-1 estimate is low by (1 + 3 rho) / n (Kendall 1954): put back.
  const double rho_unbiased = rho > 0 ? rho + (1 + 3 * rho) / n : 0.0;
  c.ar1 = small * gamma0 * Ainv * Ar1Sum(v, std::clamp(rho_unbiased, 0.0, 0.98)) * Ainv;
  return c;
}

// Whether the lag shows against none (LagFitOfColumns::shown), and its
// bounds when it does not: the estimate plus one and two sigmas (the
// estimate sits at the boundary 0 about half the time for a lag of none, so
// the bound at k = 2 covers it always, a true lag of one sigma 98% of the time).
void JudgeShown(const ColumnSeries& s, LagFitOfColumns* f) {
  const Eigen::VectorXd at_none = ResidualsAt(s, 0.0, nullptr);
  f->same_readings = std::sqrt(at_none.squaredNorm() / std::max(1, f->bins)) < kSameReadings_C;
  if (!f->determined || f->same_readings) return;
  const double z = f->sigma_s > 0 ? f->lag_s / f->sigma_s : INFINITY;
  f->shown = z * z >= kTermTestChi2;
  if (f->shown) return;
  f->upper_bound_s = f->lag_s + f->sigma_s;
  f->upper_bound_k2_s = f->lag_s + 2 * f->sigma_s;
}

LagFitOfColumns FitColumns(const ColumnSeries& s) {
  LagFitOfColumns f;
  f.bins = static_cast<int>(s.y.size());
  if (f.bins < 4) return f;
  f.lag_s = LeastSsrLag(s);
  const Eigen::VectorXd r = ResidualsAt(s, f.lag_s, &f.offset_C);
  f.ssr = WeightedSsr(s, r);
  f.residual_rms_C = std::sqrt(r.squaredNorm() / f.bins);
  f.residual_rho = LagOneAutocorrelation(s, r);
  f.bandwidth_bins = BartlettBandwidth(f.residual_rho, f.bins);
  const Eigen::MatrixXd X = DesignAt(s, f.lag_s);
  const Eigen::VectorXd x0 = X.col(0).array() - X.col(0).mean();
  // A driver that never moves leaves the lag's column flat: no lag to tell.
  if (!(x0.norm() > 1e-12 * std::max(1.0, X.col(0).norm()))) return f;
  const LagCovariances c = Covariances(s, X, r, f.residual_rho, f.bandwidth_bins);
  f.white_sigma_s = std::sqrt(std::max(0.0, c.white(0, 0)));
  f.newey_west_sigma_s = std::sqrt(std::max(0.0, c.newey_west(0, 0)));
  f.ar1_sigma_s = std::sqrt(std::max(0.0, c.ar1(0, 0)));
  f.sigma_s = std::max({f.white_sigma_s, f.newey_west_sigma_s, f.ar1_sigma_s});
  f.offset_sigma_C = std::sqrt(std::max({0.0, c.white(1, 1), c.newey_west(1, 1), c.ar1(1, 1)}));
  f.determined = std::isfinite(f.sigma_s) && f.sigma_s < kThermalLag.load_max;
  JudgeShown(s, &f);
  return f;
}

}  // namespace

SensorLag MeasureSensorLag(const std::vector<Bin>& bins) {
  SensorLag out;
  out.forward = FitColumns(SeriesOf(bins, true));
  out.reverse = FitColumns(SeriesOf(bins, false));
  const LagFitOfColumns& rev = out.reverse;
  out.chamber_lags_sensor = rev.determined && !rev.same_readings && rev.lag_s > 0 &&
                            rev.lag_s >= kChamberLagsZ * rev.sigma_s && rev.ssr < out.forward.ssr;
  return out;
}

namespace {

// Decimals that show a sigma's two leading digits.
int DecimalsFor(double sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma)) return 3;
  return std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), 0, 12);
}

}  // namespace

std::string SensorLagNote(const SensorLag& lag) {
  const LagFitOfColumns& f = lag.forward;
  char text[900];
  if (!f.determined) {
    std::snprintf(text, sizeof text,
                  "thermal_lag_s from temp_C (the gyro's sensor) and temp_chamber_C: undetermined, the chamber's "
                  "temperature does not move enough over %d bins to tell a lag",
                  f.bins);
    return text;
  }
  if (f.same_readings) {
    std::snprintf(text, sizeof text,
                  "thermal_lag_s from temp_C (the gyro's sensor) and temp_chamber_C: not determined, the two columns "
                  "are the same readings over %d bins (they differ by no more than a constant, within %.0e degC "
                  "rms): one thermometer logged in both? temp_C must be the gyro's own sensor",
                  f.bins, kSameReadings_C);
    return text;
  }
  if (!f.shown) {
    std::snprintf(text, sizeof text,
                  "thermal_lag_s from temp_C (the gyro's sensor) on temp_chamber_C: not determined, the lag does not "
                  "show against none over %d bin means (%.2g +/- %.2g s, z^2 %.2f below %.2f, the optional terms' "
                  "1%% test): lag < %.2g s (95%%, k = 2), < %.2g s at k = 1; residual rms %.3g degC",
                  f.bins, f.lag_s, f.sigma_s, f.sigma_s > 0 ? (f.lag_s / f.sigma_s) * (f.lag_s / f.sigma_s) : 0.0,
                  kTermTestChi2, f.upper_bound_k2_s, f.upper_bound_s, f.residual_rms_C);
    return text;
  }
  std::snprintf(text, sizeof text,
                "thermal_lag_s measured from temp_C (the gyro's sensor) on temp_chamber_C, a first-order lag fit of "
                "%d bin means: %.*f +/- %.2g s, the sensor %+.*f +/- %.2g degC above the lagged chamber, residual "
                "rms %.3g degC; the sigma is the largest of the residuals' white one (%.2g s), their Newey-West "
                "sandwich (Bartlett kernel over %d bins, %.2g s) and an AR(1)'s at their lag-1 autocorrelation "
                "%.2f (%.2g s); independent of the gyro's parameters",
                f.bins, DecimalsFor(f.sigma_s), f.lag_s, f.sigma_s, DecimalsFor(f.offset_sigma_C), f.offset_C,
                f.offset_sigma_C, f.residual_rms_C, f.white_sigma_s, f.bandwidth_bins, f.newey_west_sigma_s,
                f.residual_rho, f.ar1_sigma_s);
  return text;
}

std::string ChamberLagsSensorMessage(const SensorLag& lag) {
  char text[700];
  std::snprintf(text, sizeof text,
                "temp_chamber_C does not lead temp_C: the chamber's column lags the sensor's by %.*f +/- %.2g s "
                "(a first-order fit of temp_chamber_C on temp_C, residual rms %.3g degC; temp_C on temp_chamber_C "
                "fits best at a lag of %.4g s, residual rms %.3g degC): the columns swapped? temp_C must be the "
                "gyro's own sensor and temp_chamber_C the chamber's, which the gyro follows",
                DecimalsFor(lag.reverse.sigma_s), lag.reverse.lag_s, lag.reverse.sigma_s, lag.reverse.residual_rms_C,
                lag.forward.lag_s,
                lag.forward.residual_rms_C);
  return text;
}

}  // namespace gyrocal
