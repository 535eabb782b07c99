// noise_model.h: the covariance of the bin means, and its whitening.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"

namespace gyrocal {

// Variance (deg/h)^2 of a T-second mean under the Annex C terms other than
// the Gauss-Markov one: their Allan variance at T,
//   3 Q^2/T^2 + N^2/T + (2 ln2/pi) B^2 + K^2 T/3 + R^2 T^2/2
// (with Q in arcsec, 1 arcsec/s = 1 deg/h; N, K, R converted to seconds).
// For white noise this is exactly the variance of the mean; for the coloured
// terms it is the standard proxy.
double AllanMeanVariance_deg_h2(const NoiseTerms& terms, double T_s);

// Covariance of the means of a first-order Gauss-Markov process (sigma_M,
// T_c) over the intervals [a1, a1 + T1] and [a2, a2 + T2] (exact,
// continuous time).
double MarkovMeanCovariance_deg_h2(double sigma_deg_h, double tau_c_s, double a1_s, double T1_s, double a2_s,
                                   double T2_s);

// The covariance of the bin means:
//  - with nominal noise terms: AllanMeanVariance on the diagonal plus the
//    full Gauss-Markov covariance between every pair of bins;
//  - without: the bins' own scatter, sample variance / samples, independent.
struct BinCovariance {
  Eigen::VectorXd diag;   // (deg/h)^2, always
  Eigen::MatrixXd full;   // (deg/h)^2, only when the bins are correlated
  bool diagonal() const { return full.size() == 0; }
  double at(int i, int j) const { return diagonal() ? (i == j ? diag(i) : 0.0) : full(i, j); }
};
// The full Gauss-Markov covariance is dense: past this many bins it would
// not fit in memory or time, and the fit says so.
inline constexpr int kMaxCorrelatedBins = 2000;
// Throws Error naming the station when a bin has no scatter to estimate from.
BinCovariance CovarianceOfBins(const std::vector<Bin>& bins, const std::optional<NoiseTerms>& nominal,
                               const std::vector<std::string>& station_ids);

// W lower triangular with W Sigma W^T = I (W = L^-1, Sigma = L L^T); for
// independent bins just 1/sigma per bin.
struct Whitening {
  Eigen::VectorXd inv_sigma;  // diagonal case
  Eigen::MatrixXd W;          // correlated case
  bool diagonal() const { return W.size() == 0; }
  double at(int i, int j) const { return diagonal() ? (i == j ? inv_sigma(i) : 0.0) : W(i, j); }
};
Whitening WhiteningOf(const BinCovariance& cov);

}  // namespace gyrocal
