// statistics.h: the fleet's statistics (docs/fleet.md, "Statistics"):
// process capability with Bissell's interval, leave-one-out outliers, and a
// parameter's drift between recalibrations with the date it is due again.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace gyrocal::fleet {

// The two-sided 95% normal quantile.
inline constexpr double kZ95 = 1.959963984540054;

struct Capability {
  int n = 0;
  double mean = 0, sd = 0;  // sd: the sample standard deviation (n - 1)
  // Cp = (USL - LSL) / (6 sd), both limits finite; Cpk = min(USL - mean,
  // mean - LSL) / (3 sd) (one-sided: the finite side). None for sd = 0 or
  // n < 2.
  std::optional<double> cp, cpk;
  // Bissell (1990): Cpk +/- z sqrt(1 / (9 n) + Cpk^2 / (2 (n - 1))).
  std::optional<std::array<double, 2>> cpk_ci95;
};
Capability CapabilityOf(const std::vector<double>& x, double lo, double hi);

// The indices of values more than k sd from the mean and sd of the others
// (leave-one-out: with itself counted, one value of n can lie no further
// than (n - 1) / sqrt(n) sd out, under 4 for n < 18). Needs n >= 4.
std::vector<size_t> Outliers(const std::vector<double>& x, double k = 4.0);

// A variables sampling plan in the manner of ANSI/ASQ Z1.9 (variability
// unknown, the standard-deviation method, single specification limits
// judged each): a quantity is accepted when each finite side's quality index,
// Q_U = (USL - mean) / sd and Q_L = (mean - LSL) / sd, is at least k. k is
// chosen for the lot's n and the AQL (a fraction nonconforming) so that a
// lot at the AQL is accepted with probability 1 - producer_risk, by Wallis's
// normal approximation to mean + k sd:
//   P_accept(p) = Phi((z_p - k) / sqrt(1/n + k^2 / (2n))),  z_p = Phi^-1(1 - p).
// Not Z1.9's tables (those are matched to Z1.4's code letters and
// switching rules). None for n < 3 or an AQL outside (0, 0.5).
std::optional<double> VariablesPlanK(int n, double aql, double producer_risk = 0.05);
double VariablesAcceptanceProbability(int n, double k, double p);

// Control charts of a measurement process (NIST/SEMATECH e-Handbook
// 6.3.2): values in time order, their center the mean and their sigma
// the mean moving range over d2 = 1.128. The Shewhart individuals chart's
// limits are center +/- 3 sigma; the EWMA z_i = lambda x_i + (1 - lambda)
// z_(i-1), z_0 = center, has the limits center +/- L sigma
// sqrt(lambda / (2 - lambda) (1 - (1 - lambda)^(2i))). The tabular CUSUM
// (6.3.2.3) C+_i = max(0, x_i - (center + k sigma) + C+_(i-1)), C-_i =
// max(0, (center - k sigma) - x_i + C-_(i-1)), C_0 = 0, signals past h
// sigma: k = 0.5, h = 5 (an in-control run length near 465, Shewhart's
// 370). Needs n >= 2.
struct ControlChart {
  double center = 0, sigma = 0;
  double lambda = 0.2, L = 3;
  double cusum_k = 0.5, cusum_h = 5;  // in sigmas
  bool constant = false;  // every value equal (sigma 0 to rounding): no point is outside
  std::vector<double> ewma, ewma_lo, ewma_hi;
  std::vector<double> cusum_hi, cusum_lo;  // C+ and C-, in the parameter's unit
  // Indices of the points beyond the limits (a CUSUM: where C+ or C- passes h sigma).
  std::vector<size_t> shewhart_outside, ewma_outside, cusum_outside;
  double ShewhartLo() const { return center - 3 * sigma; }
  double ShewhartHi() const { return center + 3 * sigma; }
};
std::optional<ControlChart> ChartOf(const std::vector<double>& x, double lambda = 0.2, double L = 3);

struct DriftPoint {
  int64_t day = 0;  // days since 1970-01-01
  double value = 0, sigma = 0;
};

// A straight line through a parameter's values over test dates, weighted
// by 1 / sigma^2. rate and value at the last date with their covariance,
// from the sigmas, scaled by sqrt(chi2/dof) when the scatter exceeds them
// (dof >= 1). Needs two distinct dates and positive sigmas.
struct Drift {
  int n = 0;
  int64_t last_day = 0;
  double rate_per_year = 0, rate_sigma_per_year = 0;
  double value_at_last = 0, value_sigma_at_last = 0;
  double cov_value_rate = 0;  // per year
  double chi2 = 0;
  int dof = 0;
  double scale = 1;  // the sqrt(chi2/dof) applied, 1 when none
  double Predicted(int64_t day) const;
  double PredictedSigma(int64_t day) const;
};
std::optional<Drift> FitDrift(const std::vector<DriftPoint>& points);

// The first day from the last calibration on which the line's k-sigma band
// (Predicted +/- k PredictedSigma) reaches a limit: the last date itself
// when it already does, none within `horizon_days`.
std::optional<int64_t> RecalibrationDay(const Drift& d, double lo, double hi, double k, int64_t horizon_days = 36525);

}  // namespace gyrocal::fleet
